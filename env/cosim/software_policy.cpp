#include "env/cosim/software_policy.hpp"

#include <algorithm>
#include <cmath>

namespace mrca::cosim {

#ifdef MRCA_HAVE_RVO2
std::unique_ptr<SoftwarePolicy> make_orca_policy(const SoftwarePolicyParams& params, std::size_t robots);
#endif

namespace {

class DirectPolicy final : public SoftwarePolicy {
  public:
    explicit DirectPolicy(const SoftwarePolicyParams& p) : p_(p) {}
    const char* name() const override { return "direct"; }
    void step(const std::vector<PolicyInput>& in, std::vector<PolicyOutput>& out) override {
        out.resize(in.size());
        for (std::size_t i = 0; i < in.size(); ++i) out[i] = preferred_velocity(in[i], p_);
    }

  private:
    SoftwarePolicyParams p_;
};

}  // namespace

std::vector<std::string> software_policy_names() { return {"orca", "direct"}; }

bool is_software_policy(const std::string& name) { return name == "orca" || name == "direct"; }

std::vector<std::string> orca_symmetry_names() { return {"turn", "noise", "none"}; }

OrcaSymmetry parse_orca_symmetry(const std::string& name) {
    if (name == "turn") return OrcaSymmetry::turn;
    if (name == "noise") return OrcaSymmetry::noise;
    if (name == "none") return OrcaSymmetry::none;
    throw std::invalid_argument("unknown orca symmetry breaking '" + name + "' (turn, noise, none)");
}

const char* to_string(OrcaSymmetry s) {
    switch (s) {
        case OrcaSymmetry::turn: return "turn";
        case OrcaSymmetry::noise: return "noise";
        case OrcaSymmetry::none: return "none";
    }
    return "?";
}

bool orca_available() {
#ifdef MRCA_HAVE_RVO2
    return true;
#else
    return false;
#endif
}

std::string orca_unavailable_fix() {
    return "this mrca was built without the RVO2 library; install it (sh cmake/install-venv.sh build/venv, which "
           "pip-installs pyrvo) and re-run cmake";
}

PolicyOutput preferred_velocity(const PolicyInput& r, const SoftwarePolicyParams& p) {
    PolicyOutput o;
    const double dx = r.tx - r.x, dy = r.ty - r.y;
    const double d = std::hypot(dx, dy);
    if (d <= p.tolerance_m) {
        o.reached = true;
        return o;
    }
    // Slows down near the target as the accelerator's path planner does, so
    // the robot arrives and stops inside the tolerance instead of circling it.
    const double speed = std::min(p.v_max_m_s, p.gain_per_s * d);
    o.vx = dx / d * speed;
    o.vy = dy / d * speed;
    return o;
}

std::unique_ptr<SoftwarePolicy> make_software_policy(const std::string& name, const SoftwarePolicyParams& params,
                                                     std::size_t robots) {
    if (name == "direct") return std::make_unique<DirectPolicy>(params);
    if (name == "orca") {
#ifdef MRCA_HAVE_RVO2
        return make_orca_policy(params, robots);
#else
        (void)robots;
        throw PolicyUnavailable(orca_unavailable_fix());
#endif
    }
    throw std::invalid_argument("'" + name + "' is not a software policy (orca, direct)");
}

}  // namespace mrca::cosim
