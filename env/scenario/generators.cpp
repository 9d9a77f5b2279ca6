#include "env/scenario/generators.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "env/scenario/validate.hpp"
#include "env/world/robot_model.hpp"

namespace mrca::scenario {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDefaultRingSpacing_m = 0.5;  // along the ring, between neighbours

// Fills in the options every scene shares and validates the result.
Scenario finish(std::string default_name, std::vector<RobotSpec> robots, const GeneratorOptions& o) {
    Scenario s;
    s.name = o.name.value_or(std::move(default_name));
    s.robots = std::move(robots);
    s.duration_s = o.duration_s.value_or(auto_duration_s(s.robots));
    s.control_period_s = o.control_period_s.value_or(0.1);
    s.wheel_controller = o.wheel_controller.value_or(control::WheelControllerKind::smooth);
    validate(s);
    return s;
}

RobotSpec robot(int id, double sx, double sy, double tx, double ty) {
    RobotSpec r;
    r.id = id;
    r.start = {sx, sy};
    r.target = {tx, ty};
    return r;
}

// Options a scene does not take are errors, not silently ignored.
void reject(bool given, const char* option, const std::string& kind, const std::string& why) {
    if (given) throw ScenarioError(option, "does not apply to " + kind + " (" + why + ")");
}

void reject_all_but_common(const GeneratorOptions& o, const std::string& kind, const std::string& why) {
    reject(o.robots.has_value(), "robots", kind, why);
    reject(o.radius_m.has_value(), "radius_m", kind, why);
    reject(o.seed.has_value(), "seed", kind, why);
    reject(o.box_m.has_value(), "box_m", kind, why);
    reject(o.spacing_m.has_value(), "spacing_m", kind, why);
}

void require_count(int n) {
    if (n < 1 || n > static_cast<int>(kMaxRobots))
        throw ScenarioError("robots", std::to_string(n) + " is outside [1, " + std::to_string(kMaxRobots) + "]");
}

void require_length(double v, const char* option) {
    if (!std::isfinite(v) || !(v > 0.0))
        throw ScenarioError(option, number_text(v) + " must be a positive number of metres");
}

// At most 12 m, so that the ring stays on the 25 m floor (from 151 robots
// the neighbours come closer than 0.5 m; beyond ~340 they overlap, an error).
constexpr double kMaxDefaultRing_m = 12.0;
double default_ring_radius(int n) {
    return std::min(kMaxDefaultRing_m, std::max(2.5, n * kDefaultRingSpacing_m / (2.0 * kPi)));
}

std::string short_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// Uniform in [0, 1) from the top 53 bits: the same on every standard library
// (std::uniform_real_distribution is not specified bit for bit).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<std::string> scenario_kinds() {
    return {"circle", "random", "thesis1", "thesis2", "head_on", "crossing", "default"};
}

double auto_duration_s(const std::vector<RobotSpec>& robots) {
    double longest = 0.0;
    for (const RobotSpec& r : robots) longest = std::max(longest, (r.target - r.start).norm());
    return std::ceil(1.5 * longest / world::RobotModel{}.top_speed_m_s() + 10.0);
}

Scenario circle(int n, double radius_m, const GeneratorOptions& options) {
    require_count(n);
    require_length(radius_m, "radius_m");
    std::vector<RobotSpec> robots;
    for (int i = 0; i < n; ++i) {
        const double a = 2.0 * kPi * i / n;
        const double x = radius_m * std::cos(a), y = radius_m * std::sin(a);
        robots.push_back(robot(i, x, y, -x, -y));
    }
    return finish("circle-" + std::to_string(n) + "-r" + short_number(radius_m), std::move(robots), options);
}

Scenario random(int n, uint64_t seed, const GeneratorOptions& options) {
    require_count(n);
    const double spacing = options.spacing_m.value_or(0.5);
    require_length(spacing, "spacing_m");
    const double box = options.box_m.value_or(std::max(2.0, spacing * std::sqrt(static_cast<double>(n))));
    require_length(box, "box_m");
    if (box > kFloorHalf_m)
        throw ScenarioError("box_m", number_text(box) + " is larger than the floor (<= 12.5)");
    std::mt19937_64 rng(seed);
    // Rejection sampling with a bound: a box too small for n robots is an
    // error, not a hang.
    constexpr int kAttempts = 10000;
    auto place = [&](const std::vector<Eigen::Vector2d>& taken, const char* what) {
        for (int attempt = 0; attempt < kAttempts; ++attempt) {
            const Eigen::Vector2d p(-box + 2.0 * box * unit(rng), -box + 2.0 * box * unit(rng));
            bool free = true;
            for (const Eigen::Vector2d& q : taken) free = free && (p - q).norm() >= spacing;
            if (free) return p;
        }
        throw ScenarioError("robots", "cannot place " + std::to_string(n) + " robot " + what + "s " +
                                          short_number(spacing) + " m apart in a " + short_number(2 * box) +
                                          " m square (give a larger box_m)");
    };
    std::vector<Eigen::Vector2d> starts, targets;
    for (int i = 0; i < n; ++i) starts.push_back(place(starts, "start"));
    for (int i = 0; i < n; ++i) targets.push_back(place(targets, "target"));
    std::vector<RobotSpec> robots;
    for (int i = 0; i < n; ++i) robots.push_back(robot(i, starts[i].x(), starts[i].y(), targets[i].x(), targets[i].y()));
    Scenario s = finish("random-" + std::to_string(n) + "-s" + std::to_string(seed), std::move(robots), options);
    s.seed = seed;
    return s;
}

// Thesis section 4.3, Tables 4.6 (inputs) and 4.7 (targets): three robots on
// one diagonal, each heading for the next one's start.
Scenario thesis1(const GeneratorOptions& options) {
    std::vector<RobotSpec> r = {robot(1, 1.0, 1.0, 0.0, 0.0), robot(2, 0.0, 0.0, 0.5, 0.5), robot(3, 0.5, 0.5, 1.0, 1.0)};
    r[0].velocity = Eigen::Vector2d(-0.04, -0.04);
    r[0].accel = Eigen::Vector2d(-0.3, -0.3);
    r[1].velocity = Eigen::Vector2d(0.02, 0.02);
    r[1].accel = Eigen::Vector2d(0.5, 0.5);
    r[2].velocity = Eigen::Vector2d(0.02, 0.02);
    r[2].accel = Eigen::Vector2d(0.3, 0.3);
    return finish("thesis1", std::move(r), options);
}

// Thesis Tables 4.8 (inputs) and 4.9 (targets). Table 4.8's hex column
// contradicts its decimals for bot 2's x and y (hex 0, decimal 9 and 8) and
// bot 1's vy (hex FFFFFAF = -0.04, copied from Table 4.6; decimal 0.36): the
// decimal values are used.
Scenario thesis2(const GeneratorOptions& options) {
    std::vector<RobotSpec> r = {robot(1, 10.0, 1.0, 10.0, 10.0), robot(2, 9.0, 8.0, -10.0, -10.0),
                                robot(3, -10.0, -10.0, 0.0, 0.0)};
    r[0].velocity = Eigen::Vector2d(0.0, 0.36);
    r[0].accel = Eigen::Vector2d(2.0, 1.0);
    r[1].velocity = Eigen::Vector2d(-0.76, -0.72);
    r[1].accel = Eigen::Vector2d(1.0, -1.0);
    r[2].velocity = Eigen::Vector2d(0.4, 0.4);
    r[2].accel = Eigen::Vector2d(3.0, 2.0);
    return finish("thesis2", std::move(r), options);
}

Scenario head_on(const GeneratorOptions& options) {
    const double h = options.radius_m.value_or(2.0);
    require_length(h, "radius_m");
    return finish("head_on", {robot(0, -h, 0.0, h, 0.0), robot(1, h, 0.0, -h, 0.0)}, options);
}

Scenario crossing(const GeneratorOptions& options) {
    const double h = options.radius_m.value_or(2.5);
    require_length(h, "radius_m");
    constexpr double lane = 0.3;  // half the 0.6 m between the two robots of a pair
    return finish("crossing",
                  {robot(0, -h, -lane, h, -lane), robot(1, -h, lane, h, lane),  // eastbound
                   robot(2, lane, -h, lane, h), robot(3, -lane, -h, -lane, h)},  // northbound
                  options);
}

Scenario default_scene(const GeneratorOptions& options) {
    // A perfectly regular ring is a symmetric deadlock for any deterministic
    // avoidance; a few degrees of irregularity make it look like real robots.
    constexpr double kJitterDeg[6] = {0.0, 4.0, -3.0, 5.0, -2.0, 3.0};
    constexpr double kRadius = 2.5;
    std::vector<RobotSpec> robots;
    for (int i = 0; i < 6; ++i) {
        const double a = (90.0 + 60.0 * i + kJitterDeg[i]) * kPi / 180.0;
        const double x = kRadius * std::cos(a), y = kRadius * std::sin(a);
        robots.push_back(robot(i, x, y, -x, -y));
    }
    GeneratorOptions o = options;
    if (!o.duration_s) o.duration_s = 60.0;
    return finish("default", std::move(robots), o);
}

Scenario make_scenario(const std::string& kind, const GeneratorOptions& o) {
    if (kind == "circle") {
        reject(o.seed.has_value(), "seed", kind, "it is not random");
        reject(o.box_m.has_value(), "box_m", kind, "use radius_m");
        reject(o.spacing_m.has_value(), "spacing_m", kind, "use radius_m");
        const int n = o.robots.value_or(8);
        require_count(n);
        return circle(n, o.radius_m.value_or(default_ring_radius(n)), o);
    }
    if (kind == "random") {
        reject(o.radius_m.has_value(), "radius_m", kind, "use box_m");
        return random(o.robots.value_or(8), o.seed.value_or(1), o);
    }
    if (kind == "head_on" || kind == "crossing") {
        const std::string why = kind == "head_on" ? "it has 2 robots" : "it has 4 robots";
        reject(o.robots.has_value(), "robots", kind, why);
        reject(o.seed.has_value(), "seed", kind, why);
        reject(o.box_m.has_value(), "box_m", kind, why);
        reject(o.spacing_m.has_value(), "spacing_m", kind, why);
        return kind == "head_on" ? head_on(o) : crossing(o);
    }
    if (kind == "thesis1" || kind == "thesis2") {
        reject_all_but_common(o, kind, "it is the thesis' fixed scene");
        return kind == "thesis1" ? thesis1(o) : thesis2(o);
    }
    if (kind == "default") {
        reject_all_but_common(o, kind, "it is a fixed scene");
        return default_scene(o);
    }
    std::string list;
    for (const std::string& k : scenario_kinds()) list += (list.empty() ? "" : ", ") + k;
    throw ScenarioError("kind", "unknown scenario \"" + kind + "\" (expected one of: " + list + ")");
}

}  // namespace mrca::scenario
