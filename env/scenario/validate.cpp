#include "env/scenario/validate.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

namespace mrca::scenario {

namespace {

std::string idx(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

// Distances are derived values: four significant digits read better than 17.
std::string metres_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

void require_finite(double v, const std::string& field) {
    if (!std::isfinite(v)) throw ScenarioError(field, number_text(v) + " is not a finite number");
}

// Q5.11 holds [-16, 16) in steps of 1/2048 (docs/design.md, Number formats): a value is
// representable when it rounds to a raw int16.
void require_q5_11(double v, const std::string& field) {
    const double raw = std::round(v * 2048.0);
    if (raw < -32768.0 || raw > 32767.0)
        throw ScenarioError(field, number_text(v) + " is outside the Q5.11 range [-16, 16)");
}

void require_on_floor(const Eigen::Vector2d& p, const std::string& field) {
    const char* axis[2] = {"x", "y"};
    for (int i = 0; i < 2; ++i) {
        const std::string f = idx(field, static_cast<std::size_t>(i));
        require_finite(p[i], f);
        if (std::abs(p[i]) > kFloorHalf_m)
            throw ScenarioError(f, number_text(p[i]) + " is off the 25 m floor (|" + axis[i] + "| <= " +
                                       number_text(kFloorHalf_m) + ")");
        require_q5_11(p[i], f);
    }
}

void require_q5_11_vector(const Eigen::Vector2d& v, const std::string& field) {
    for (int i = 0; i < 2; ++i) {
        const std::string f = idx(field, static_cast<std::size_t>(i));
        require_finite(v[i], f);
        require_q5_11(v[i], f);
    }
}

void require_positive_time(double v, double max, const std::string& field) {
    require_finite(v, field);
    if (!(v > 0.0)) throw ScenarioError(field, number_text(v) + " must be > 0 s");
    if (v > max) throw ScenarioError(field, number_text(v) + " is longer than the limit of " + number_text(max) + " s");
}

void validate_robot(const RobotSpec& r, const std::string& path) {
    if (r.id < 0 || r.id > 65535)
        throw ScenarioError(path + ".id", std::to_string(r.id) + " is outside [0, 65535]");
    require_on_floor(r.start, path + ".start");
    require_on_floor(r.target, path + ".target");
    if (r.heading_deg) {
        require_finite(*r.heading_deg, path + ".heading_deg");
        if (std::abs(*r.heading_deg) > kMaxAbsHeading_deg)
            throw ScenarioError(path + ".heading_deg",
                                number_text(*r.heading_deg) + " is outside [-360, 360] degrees");
    }
    if (r.velocity) require_q5_11_vector(*r.velocity, path + ".velocity");
    if (r.accel) require_q5_11_vector(*r.accel, path + ".accel");
}

// Pairs closer than the footprint: robots that overlap at the start, or two
// targets no two robots can occupy at once. O(n^2), n <= kMaxRobots.
void require_apart(const std::vector<RobotSpec>& robots, bool targets, double footprint) {
    const char* what = targets ? "target" : "start";
    for (std::size_t j = 1; j < robots.size(); ++j) {
        for (std::size_t i = 0; i < j; ++i) {
            const Eigen::Vector2d& a = targets ? robots[i].target : robots[i].start;
            const Eigen::Vector2d& b = targets ? robots[j].target : robots[j].start;
            const double d = (a - b).norm();
            if (d >= footprint) continue;
            std::string problem = metres_text(d) + " m from " + idx("robots", i) + "." + what +
                                  ", closer than the robot footprint (" + metres_text(footprint) + " m)";
            problem += targets ? ": both robots cannot stand there" : ": the robots overlap at the start";
            throw ScenarioError(idx("robots", j) + "." + what, problem);
        }
    }
}

}  // namespace

std::string number_text(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::string s = nlohmann::json(v).dump();  // shortest round-trip form
    if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
    return s;
}

void validate(const Scenario& s, const world::RobotModel& robot) {
    if (s.name.empty()) throw ScenarioError("name", "must not be empty");
    require_positive_time(s.duration_s, kMaxDuration_s, "duration_s");
    require_positive_time(s.control_period_s, kMaxControlPeriod_s, "control_period_s");
    // The world advances in whole 1 ms physics steps: a period between two
    // steps would drift against the accelerator's clock.
    const double steps = s.control_period_s / kPhysicsStep_s;
    if (std::abs(steps - std::round(steps)) > 1e-6 * std::max(1.0, steps))
        throw ScenarioError("control_period_s", number_text(s.control_period_s) + " is not a multiple of the " +
                                                    number_text(kPhysicsStep_s) + " s physics step");
    if (s.control_period_s > s.duration_s)
        throw ScenarioError("control_period_s", number_text(s.control_period_s) + " is longer than duration_s (" +
                                                    number_text(s.duration_s) + ")");
    if (!s.accelerator.is_null() && !s.accelerator.is_object())
        throw ScenarioError("accelerator", "expected a JSON object");

    if (s.robots.empty()) throw ScenarioError("robots", "no robots (expected at least one)");
    if (s.robots.size() > kMaxRobots)
        throw ScenarioError("robots", std::to_string(s.robots.size()) + " robots, more than the limit of " +
                                          std::to_string(kMaxRobots));
    std::map<int, std::size_t> ids;
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
        const std::string path = idx("robots", i);
        validate_robot(s.robots[i], path);
        auto [it, fresh] = ids.emplace(s.robots[i].id, i);
        if (!fresh)
            throw ScenarioError(path + ".id", std::to_string(s.robots[i].id) + " is also the id of " +
                                                  idx("robots", it->second));
    }
    require_apart(s.robots, false, robot.footprint_m());
    require_apart(s.robots, true, robot.footprint_m());
}

}  // namespace mrca::scenario
