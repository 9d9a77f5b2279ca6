// The orca software policy: RVO2's ORCA (the pyrvo wheel's libRVO), fed the
// physics state every control period. Compiled only when CMake found RVO2.
#include <RVO/RVO.h>

#include <cmath>
#include <memory>

#include "env/cosim/software_policy.hpp"

namespace mrca::cosim {

namespace {

// Exactly symmetric encounters (a head-on pair, an antipodal circle) are
// fixed points of ORCA: the robots slow down face to face and never pass.
// Turning every preferred velocity by the same small angle clockwise breaks
// the symmetry towards passing on the right, deterministically (RVO2's own
// examples add random noise instead). Costs a path ratio of 1/cos(angle).
constexpr double kSymmetryBreak_rad = 0.05;
// RVO2 computes in float: two agents it keeps exactly a radius sum apart end
// up nanometres closer. 10 um on top of the footprint radius absorbs that
// rounding, so touching-but-not-overlapping stays no contact.
constexpr double kFloatGuard_m = 1e-5;

class OrcaPolicy final : public SoftwarePolicy {
  public:
    OrcaPolicy(const SoftwarePolicyParams& p, std::size_t robots)
        : p_(p),
          sim_(static_cast<float>(p.period_s), static_cast<float>(p.neighbor_dist_m), p.max_neighbors,
               static_cast<float>(p.time_horizon_s), static_cast<float>(p.time_horizon_obst_s),
               static_cast<float>(p.radius_m + kFloatGuard_m), static_cast<float>(p.v_max_m_s)) {
        for (std::size_t i = 0; i < robots; ++i) sim_.addAgent(RVO::Vector2(0.0f, 0.0f));
    }

    const char* name() const override { return "orca"; }

    void step(const std::vector<PolicyInput>& in, std::vector<PolicyOutput>& out) override {
        out.resize(in.size());
        const double c = std::cos(kSymmetryBreak_rad), s = std::sin(-kSymmetryBreak_rad);
        for (std::size_t i = 0; i < in.size(); ++i) {
            const PolicyInput& r = in[i];
            PolicyOutput pref = preferred_velocity(r, p_);
            const double px = c * pref.vx - s * pref.vy, py = s * pref.vx + c * pref.vy;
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
    SoftwarePolicyParams p_;
    RVO::RVOSimulator sim_;
};

}  // namespace

std::unique_ptr<SoftwarePolicy> make_orca_policy(const SoftwarePolicyParams& params, std::size_t robots) {
    return std::make_unique<OrcaPolicy>(params, robots);
}

}  // namespace mrca::cosim
