// Software reference policies (docs/closed_loop.md "Software policies"): the
// closed loop's alternative to the accelerator, computed on the host in
// floating point from the unquantised physics state, outside the accelerator
// and its timing. Same robots, wheel controllers, control period and command
// latency rule as the accelerator's answers (closed_loop.hpp).
//   orca:   RVO2's ORCA (van den Berg et al.), linked from the pyrvo wheel;
//           only in builds that found it (orca_available()).
//   direct: no avoidance at all, straight at the target: a baseline, and the
//           way the tests drive robots into each other.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mrca::cosim {

struct PolicyInput {
    double x = 0, y = 0, vx = 0, vy = 0;  // physics, m and m/s
    double tx = 0, ty = 0;                // target
};

struct PolicyOutput {
    double vx = 0, vy = 0;  // commanded velocity, m/s, world frame
    bool reached = false;   // within the tolerance of the target: told to stop
    bool avoided = false;   // the command differs from the preferred velocity
};

// How orca breaks the symmetry of exactly symmetric encounters (a head-on
// pair, an antipodal circle), which are fixed points of ORCA where the robots
// stop face to face: turn every preferred velocity by the same small angle
// (deterministic), add RVO2's examples' random perturbation (seeded), or
// nothing (pure ORCA).
enum class OrcaSymmetry { turn, noise, none };
std::vector<std::string> orca_symmetry_names();            // "turn", "noise", "none"
OrcaSymmetry parse_orca_symmetry(const std::string& name);  // std::invalid_argument if unknown
const char* to_string(OrcaSymmetry s);

struct SoftwarePolicyParams {
    double period_s = 0.1;      // ORCA's time step: the control period
    double radius_m = 0.1098;   // the robot's footprint radius
    double v_max_m_s = 0.40;    // the controller parameters' v_max
    double gain_per_s = 1.0;    // preferred speed = min(v_max, gain * distance), as the path planner
    double tolerance_m = 0.05;  // at or inside: reached, commanded to stop
    double neighbor_dist_m = 5.0;
    std::size_t max_neighbors = 10;
    double time_horizon_s = 2.0;
    double time_horizon_obst_s = 2.0;
    OrcaSymmetry symmetry = OrcaSymmetry::turn;
    double turn_rad = 0.05;       // symmetry turn: clockwise, every robot, every step
    double noise_m_s = 1e-4;      // symmetry noise: uniform direction, magnitude uniform in [0, noise_m_s)
    uint64_t noise_seed = 0;      // the run's --seed
};

// A software policy that this build cannot provide (orca without RVO2).
class PolicyUnavailable : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

class SoftwarePolicy {
  public:
    virtual ~SoftwarePolicy() = default;
    virtual const char* name() const = 0;
    // One control step for every robot (scenario order). out has in.size() entries.
    virtual void step(const std::vector<PolicyInput>& in, std::vector<PolicyOutput>& out) = 0;
};

// "orca", "direct"; the names the closed loop knows as software policies.
std::vector<std::string> software_policy_names();
bool is_software_policy(const std::string& name);
// Whether this build linked RVO2 (the orca policy).
bool orca_available();
// The fix, in one phrase, for a build without RVO2.
std::string orca_unavailable_fix();
// Throws PolicyUnavailable for orca in a build without RVO2, and
// std::invalid_argument for an unknown name.
std::unique_ptr<SoftwarePolicy> make_software_policy(const std::string& name, const SoftwarePolicyParams& params,
                                                     std::size_t robots);

// The preferred velocity of robot `r`: towards its target at
// min(v_max, gain * distance); zero (and reached) within the tolerance.
PolicyOutput preferred_velocity(const PolicyInput& r, const SoftwarePolicyParams& p);

}  // namespace mrca::cosim
