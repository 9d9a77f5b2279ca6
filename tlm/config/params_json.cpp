#include "tlm/config/params_json.hpp"

#include "tlm/fixed/formats.hpp"

namespace mrca::config {

using golden::ControllerParams;
using golden::Policy;
using nlohmann::json;
using nlohmann::ordered_json;
namespace fx = mrca::fixed;

namespace {

// Ranges that are narrower than the raw type, and why (docs/config.md):
constexpr int64_t kMaxTFracBits = 16;       // t is 16 bits: 16 fractional bits = [0, 1) s
constexpr int64_t kMaxCordicIterations = 48;  // size of the golden CORDIC's atan table
constexpr int64_t kMaxGuardBits = 32;       // keeps the 64-bit CORDIC registers exact
constexpr int64_t kOne14 = 16384;           // 1.0 in Fix16_14: the CORDIC's input range
constexpr int64_t kOneQ5_11 = 2048;         // 1.0 m/s: the selector's CORDIC boundary
constexpr int64_t kMaxSpeeds = 64;          // rvo candidate ROM: speeds * headings + 1
constexpr int64_t kMaxHeadings = 256;       //   entries, indexed by a uint16

ordered_json cordic_json(const golden::CordicParams& c) {
    ordered_json j;
    j["iterations"] = c.iterations;
    j["guard_bits"] = c.guard_bits;
    j["coarse_rotation"] = c.coarse_rotation;
    j["gain_compensation"] = c.gain_compensation;
    return j;
}

ordered_json selector_json(const golden::VelocitySelectorParams& vs) {
    ordered_json j;
    j["magnitude_step"] = vs.thesis.magnitude_step.raw();
    j["magnitude_min"] = vs.thesis.magnitude_min.raw();
    j["magnitude_reset"] = vs.thesis.magnitude_reset.raw();
    j["phase_step"] = vs.thesis.phase_step.raw();
    j["speeds"] = vs.rvo.speeds;
    j["headings"] = vs.rvo.headings;
    return j;
}

ordered_json planner_json(const golden::PathPlannerParams& pp) {
    ordered_json j;
    j["v_max"] = pp.v_max.raw();
    j["gain_q8_8"] = pp.gain_q8_8;
    j["bias"] = pp.bias.raw();
    j["detour_bias"] = pp.detour_bias.raw();
    return j;
}

fx::Fix16_14 fix14(const Fields& f, const char* key, fx::Fix16_14 current) {
    return f.has(key) ? fx::Fix16_14::from_raw(static_cast<int16_t>(f.integer(key, 0, kOne14))) : current;
}

fx::Fix16_13 phase(const Fields& f, const char* key, fx::Fix16_13 current) {
    return f.has(key) ? fx::Fix16_13::from_raw(static_cast<int16_t>(f.integer(key, -fx::kPiRaw, fx::kPiRaw)))
                      : current;
}

unsigned unsigned_or(const Fields& f, const char* key, int64_t lo, int64_t hi, unsigned current) {
    return static_cast<unsigned>(f.integer_or(key, lo, hi, current));
}

bool boolean_or(const Fields& f, const char* key, bool current) {
    return f.has(key) ? f.boolean(key) : current;
}

void read_cordic(const json& j, const std::string& path, golden::CordicParams& c) {
    Fields f(j, path);
    f.only({"iterations", "guard_bits", "coarse_rotation", "gain_compensation"});
    c.iterations = unsigned_or(f, "iterations", 1, kMaxCordicIterations, c.iterations);
    c.guard_bits = unsigned_or(f, "guard_bits", 0, kMaxGuardBits, c.guard_bits);
    c.coarse_rotation = boolean_or(f, "coarse_rotation", c.coarse_rotation);
    c.gain_compensation = boolean_or(f, "gain_compensation", c.gain_compensation);
}

void read_selector(const json& j, const std::string& path, golden::VelocitySelectorParams& vs) {
    Fields f(j, path);
    f.only({"magnitude_step", "magnitude_min", "magnitude_reset", "phase_step", "speeds", "headings"});
    vs.thesis.magnitude_step = fix14(f, "magnitude_step", vs.thesis.magnitude_step);
    vs.thesis.magnitude_min = fix14(f, "magnitude_min", vs.thesis.magnitude_min);
    vs.thesis.magnitude_reset = fix14(f, "magnitude_reset", vs.thesis.magnitude_reset);
    vs.thesis.phase_step = phase(f, "phase_step", vs.thesis.phase_step);
    vs.rvo.speeds = unsigned_or(f, "speeds", 1, kMaxSpeeds, vs.rvo.speeds);
    vs.rvo.headings = unsigned_or(f, "headings", 1, kMaxHeadings, vs.rvo.headings);
}

void read_planner(const json& j, const std::string& path, golden::PathPlannerParams& pp) {
    Fields f(j, path);
    f.only({"v_max", "gain_q8_8", "bias", "detour_bias"});
    if (f.has("v_max")) pp.v_max = fx::Q5_11::from_raw(static_cast<int16_t>(f.integer("v_max", 0, kOneQ5_11)));
    pp.gain_q8_8 = static_cast<uint16_t>(f.integer_or("gain_q8_8", 0, UINT16_MAX, pp.gain_q8_8));
    pp.bias = phase(f, "bias", pp.bias);
    pp.detour_bias = phase(f, "detour_bias", pp.detour_bias);
}

ordered_json make_way_json(const golden::MakeWayParams& m) {
    ordered_json j;
    j["enabled"] = m.enabled;
    j["reach_r2"] = m.reach_r2.raw();
    j["line_r2"] = m.line_r2.raw();
    j["offset"] = m.offset.raw();
    return j;
}

// "make_way": {"enabled", "reach_r2", "line_r2", "offset"}, each optional.
// offset is Q5.11 m in [1, 4095]: the planner sees it as a distance in
// Fix16_14, whose range is [-2, 2) m.
void read_make_way(const json& j, const std::string& path, golden::MakeWayParams& m) {
    Fields f(j, path);
    f.only({"enabled", "reach_r2", "line_r2", "offset"});
    if (f.has("enabled")) m.enabled = f.boolean("enabled");
    if (f.has("reach_r2")) m.reach_r2 = fx::Q10_22::from_raw(f.uint32("reach_r2"));
    if (f.has("line_r2")) m.line_r2 = fx::Q10_22::from_raw(f.uint32("line_r2"));
    if (f.has("offset")) m.offset = fx::Q5_11::from_raw(static_cast<int16_t>(f.integer("offset", 1, 4095)));
}

Policy policy_of(const Fields& f, Policy default_policy) {
    return f.has("policy") ? policy_from_text(f.string("policy"), f.path("policy")) : default_policy;
}

uint16_t u16_or(const Fields& f, const char* key, int64_t lo, uint16_t current) {
    return static_cast<uint16_t>(f.integer_or(key, lo, UINT16_MAX, current));
}

fx::Q10_22 q10_22_or(const Fields& f, const char* key, fx::Q10_22 current) {
    return f.has(key) ? fx::Q10_22::from_raw(f.uint32(key)) : current;
}

// "r2_levels": [] or one Q10.22 m^2 per speed level below the full one
// (velocity_selector.speeds entries: the stop first), read after the selector.
std::vector<fx::Q10_22> read_r2_levels(const Fields& f, const std::vector<fx::Q10_22>& current, unsigned speeds) {
    std::vector<fx::Q10_22> levels = current;
    const std::string path = f.path("r2_levels");
    if (f.has("r2_levels")) {
        const json& v = f.member("r2_levels");
        if (!v.is_array()) throw ConfigError(path, "expected an array of integers in [0, 4294967295], got " + describe(v));
        levels.clear();
        for (std::size_t k = 0; k < v.size(); ++k)
            levels.push_back(fx::Q10_22::from_raw(
                static_cast<uint32_t>(integer_value(v[k], path + "[" + std::to_string(k) + "]", 0, UINT32_MAX))));
    }
    if (!levels.empty() && levels.size() != speeds)
        throw ConfigError(path, std::to_string(levels.size()) + " entries for velocity_selector.speeds " +
                                    std::to_string(speeds) + ": give " + std::to_string(speeds) +
                                    " (the stop, then each speed level below the full one) or []");
    return levels;
}

}  // namespace

// "neighbour_radius": "none" (every robot in range) or Q5.11 m in [0, 32767];
// "max_neighbours": "all" (N - 1) or [1, 65535] (more than N - 1 limits nothing).
void read_neighbours(const Fields& f, golden::NeighbourSelectParams& n) {
    if (f.has("neighbour_radius")) {
        const json& v = f.member("neighbour_radius");
        if (v.is_string() && v.get<std::string>() == "none") {
            n.limit_radius = false;
            n.radius = fx::Q5_11{};
        } else if (v.is_string()) {
            throw ConfigError(f.path("neighbour_radius"),
                              "expected \"none\" or an integer in [0, 32767], got " + describe(v));
        } else {
            n.limit_radius = true;
            n.radius = fx::Q5_11::from_raw(
                static_cast<int16_t>(integer_value(v, f.path("neighbour_radius"), 0, INT16_MAX)));
        }
    }
    if (f.has("max_neighbours")) {
        const json& v = f.member("max_neighbours");
        if (v.is_string() && v.get<std::string>() == "all") {
            n.max_neighbours = 0;
        } else if (v.is_string()) {
            throw ConfigError(f.path("max_neighbours"), "expected \"all\" or an integer in [1, 65535], got " + describe(v));
        } else {
            n.max_neighbours = static_cast<uint16_t>(integer_value(v, f.path("max_neighbours"), 1, UINT16_MAX));
        }
    }
}

Policy policy_from_text(const std::string& text, const std::string& field) {
    Policy p;
    if (!golden::parse_policy(text.c_str(), p))
        throw ConfigError(field, "expected \"thesis\" or \"rvo\", got " + describe(json(text)));
    return p;
}

ordered_json to_json(const ControllerParams& p) {
    ordered_json j;
    j["policy"] = golden::to_string(p.policy);
    j["t"] = p.t;
    j["t_frac_bits"] = p.um.t_frac_bits;
    j["r2"] = p.r2.raw();
    j["r2_reached"] = p.r2_reached.raw();
    j["r2_levels"] = ordered_json::array();
    for (const fx::Q10_22& r : p.r2_levels) j["r2_levels"].push_back(r.raw());
    j["tau_q8_8"] = p.cd.tau.raw();
    j["target_tolerance"] = p.target_tolerance.raw();
    j["free_steps_k"] = p.free_steps_k;
    j["max_iterations"] = p.max_iterations;
    j["candidates_per_batch"] = p.candidates_per_batch;
    j["wait_steps"] = p.wait_steps;
    j["detour_steps"] = p.detour_steps;
    j["right_hand_rule"] = p.right_hand_rule;
    j["near_r2"] = p.near_r2.raw();
    // Written only when they select: at the defaults every file (and every
    // run's config.json) stays byte for byte what it was before them.
    if (!golden::selects_all(p.nbr)) {
        if (p.nbr.limit_radius) j["neighbour_radius"] = p.nbr.radius.raw();
        else j["neighbour_radius"] = "none";
        if (p.nbr.max_neighbours == 0) j["max_neighbours"] = "all";
        else j["max_neighbours"] = p.nbr.max_neighbours;
    }
    if (p.make_way.enabled) j["make_way"] = make_way_json(p.make_way);  // like the selection: only when on
    j["cordic"] = cordic_json(p.cordic);
    j["velocity_selector"] = selector_json(p.vs);
    j["path_planner"] = planner_json(p.planner);
    return j;
}

ControllerParams params_from_json(const json& j, Policy default_policy, const std::string& path) {
    Fields f(j, path);
    f.only({"policy", "t", "t_frac_bits", "r2", "r2_reached", "r2_levels", "tau_q8_8", "target_tolerance", "free_steps_k",
            "max_iterations", "candidates_per_batch", "right_hand_rule", "near_r2", "wait_steps", "detour_steps",
            "neighbour_radius",
            "max_neighbours", "make_way", "cordic", "velocity_selector", "path_planner"});
    ControllerParams p = golden::default_params(policy_of(f, default_policy));

    p.t = u16_or(f, "t", 0, p.t);
    p.um.t_frac_bits = unsigned_or(f, "t_frac_bits", 0, kMaxTFracBits, p.um.t_frac_bits);
    p.r2 = q10_22_or(f, "r2", p.r2);
    p.r2_reached = q10_22_or(f, "r2_reached", p.r2_reached);
    if (f.has("tau_q8_8")) p.cd.tau = fx::Seconds_Q8_8::from_raw(f.uint16("tau_q8_8"));
    if (f.has("target_tolerance"))
        p.target_tolerance = fx::Q5_11::from_raw(static_cast<int16_t>(f.integer("target_tolerance", 0, INT16_MAX)));
    p.free_steps_k = u16_or(f, "free_steps_k", 0, p.free_steps_k);
    p.max_iterations = u16_or(f, "max_iterations", 0, p.max_iterations);
    p.candidates_per_batch = u16_or(f, "candidates_per_batch", 1, p.candidates_per_batch);
    p.right_hand_rule = boolean_or(f, "right_hand_rule", p.right_hand_rule);
    p.near_r2 = q10_22_or(f, "near_r2", p.near_r2);
    p.wait_steps = u16_or(f, "wait_steps", 0, p.wait_steps);
    p.detour_steps = u16_or(f, "detour_steps", 1, p.detour_steps);
    read_neighbours(f, p.nbr);
    if (f.has("make_way")) read_make_way(f.member("make_way"), f.path("make_way"), p.make_way);
    if (f.has("cordic")) read_cordic(f.member("cordic"), f.path("cordic"), p.cordic);
    if (f.has("velocity_selector"))
        read_selector(f.member("velocity_selector"), f.path("velocity_selector"), p.vs);
    if (f.has("path_planner")) read_planner(f.member("path_planner"), f.path("path_planner"), p.planner);
    p.r2_levels = read_r2_levels(f, p.r2_levels, p.vs.rvo.speeds);

    p.normalise();
    return p;
}

}  // namespace mrca::config
