// The orca software policy: RVO2's ORCA (the pyrvo wheel's libRVO), fed the
// physics state every control period. Compiled only when CMake found RVO2.
#include <RVO/RVO.h>

#include <cmath>
#include <memory>
#include <random>

#include "env/cosim/software_policy.hpp"

namespace mrca::cosim {

namespace {

// RVO2 computes in float: two agents it keeps exactly a radius sum apart end
// up nanometres closer. 10 um on top of the footprint radius absorbs that
// rounding, so touching-but-not-overlapping stays no contact.
constexpr double kFloatGuard_m = 1e-5;

class OrcaPolicy final : public SoftwarePolicy {
  public:
    OrcaPolicy(const SoftwarePolicyParams& p, std::size_t robots)
        : p_(p),
          rng_(p.noise_seed),
          sim_(static_cast<float>(p.period_s), static_cast<float>(p.neighbor_dist_m), p.max_neighbors,
               static_cast<float>(p.time_horizon_s), static_cast<float>(p.time_horizon_obst_s),
               static_cast<float>(p.radius_m + kFloatGuard_m), static_cast<float>(p.v_max_m_s)) {
        for (std::size_t i = 0; i < robots; ++i) sim_.addAgent(RVO::Vector2(0.0f, 0.0f));
    }

    const char* name() const override { return "orca"; }

    void step(const std::vector<PolicyInput>& in, std::vector<PolicyOutput>& out) override {
        out.resize(in.size());
        // Exactly symmetric encounters (a head-on pair, an antipodal circle)
        // are fixed points of ORCA: the robots slow down face to face and
        // never pass. `turn` rotates every preferred velocity by the same
        // small angle clockwise, which breaks the symmetry towards passing on
        // the right, deterministically, at a path ratio of 1/cos(angle);
        // `noise` perturbs it as RVO2's own examples do; `none` is pure ORCA.
        const double turn = p_.symmetry == OrcaSymmetry::turn ? p_.turn_rad : 0.0;
        const double c = std::cos(turn), s = std::sin(-turn);
        for (std::size_t i = 0; i < in.size(); ++i) {
            const PolicyInput& r = in[i];
            PolicyOutput pref = preferred_velocity(r, p_);
            double px = c * pref.vx - s * pref.vy, py = s * pref.vx + c * pref.vy;
            if (p_.symmetry == OrcaSymmetry::noise && !pref.reached) {
                const double a = 2.0 * kPi * unit(), m = p_.noise_m_s * unit();
                px += m * std::cos(a);
                py += m * std::sin(a);
            }
            out[i] = pref;
            out[i].vx = px;
            out[i].vy = py;
            // The agents are the robots as the physics has them now: ORCA
            // computes each new velocity from positions and current velocities.
            sim_.setAgentPosition(i, RVO::Vector2(static_cast<float>(r.x), static_cast<float>(r.y)));
            sim_.setAgentVelocity(i, RVO::Vector2(static_cast<float>(r.vx), static_cast<float>(r.vy)));
            sim_.setAgentPrefVelocity(i, RVO::Vector2(static_cast<float>(px), static_cast<float>(py)));
        }
        sim_.doStep();  // also moves the agents; their positions are overwritten next step
        for (std::size_t i = 0; i < in.size(); ++i) {
            const RVO::Vector2& v = sim_.getAgentVelocity(i);
            const double vx = v.x(), vy = v.y();
            out[i].avoided = std::hypot(vx - out[i].vx, vy - out[i].vy) > 1e-6;
            out[i].vx = vx;
            out[i].vy = vy;
        }
    }

  private:
    static constexpr double kPi = 3.14159265358979323846;
    // Uniform in [0, 1) from the top 53 bits: the same draws on every
    // standard library (uniform_real_distribution is not specified bit for bit).
    double unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

    SoftwarePolicyParams p_;
    std::mt19937_64 rng_;
    RVO::RVOSimulator sim_;
};

}  // namespace

std::unique_ptr<SoftwarePolicy> make_orca_policy(const SoftwarePolicyParams& params, std::size_t robots) {
    return std::make_unique<OrcaPolicy>(params, robots);
}

}  // namespace mrca::cosim
