#include "app/eval_blocks.hpp"

#include "app/json_line.hpp"
#include "tlm/config/json_fields.hpp"
#include "tlm/config/params_json.hpp"
#include "tlm/golden/collision_unit.hpp"
#include "tlm/golden/cordic.hpp"
#include "tlm/golden/neighbour_select.hpp"
#include "tlm/golden/update_unit.hpp"
#include "tlm/golden/velocity_selector.hpp"

namespace mrca::app {

using config::ConfigError;
using config::Fields;
using fixed::Fix16_13;
using fixed::Fix16_14;
using fixed::Q5_11;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

// ---- field readers: one per format of formats.hpp -------------------------

Q5_11 q5_11(const Fields& f, const char* key) { return Q5_11::from_raw(f.int16(key)); }

// CORDIC cartesian input: Fix16_14 restricted to [-1, 1] (PG105).
Fix16_14 cartesian(const Fields& f, const char* key) {
    return Fix16_14::from_raw(static_cast<int16_t>(f.integer(key, -16384, 16384)));
}
// A magnitude or speed: Fix16_14 in [0, 1].
Fix16_14 magnitude(const Fields& f, const char* key) {
    return Fix16_14::from_raw(static_cast<int16_t>(f.integer(key, 0, 16384)));
}
// A phase: Fix16_13 radians in [-pi, pi].
Fix16_13 phase(const Fields& f, const char* key) {
    return Fix16_13::from_raw(static_cast<int16_t>(f.integer(key, -fixed::kPiRaw, fixed::kPiRaw)));
}

// ---- um, cd: input and output, shared with the RTL runner (eval_rtl.cpp) ----

std::string eval_um(const json& j, const golden::ControllerParams& p) {
    return um_output(golden::update_unit(um_input(j), p.um)).str();
}

std::string eval_cd(const json& j, const golden::ControllerParams& p) {
    return cd_output(golden::collision_unit(cd_input(j), p.cd)).str();
}

// ---- cordic ------------------------------------------------------------------

}  // namespace

CordicInput cordic_input(const json& j) {
    Fields f(j, "");
    const std::string mode = f.string("mode");
    CordicInput in;
    if (mode == "translate") {
        f.only({"mode", "x", "y"});
        in.translate.x = cartesian(f, "x");
        in.translate.y = cartesian(f, "y");
        return in;
    }
    if (mode == "rotate") {
        f.only({"mode", "x", "y", "phase"});
        in.rotate = true;
        in.rotation.x = cartesian(f, "x");
        in.rotation.y = cartesian(f, "y");
        in.rotation.phase = phase(f, "phase");
        return in;
    }
    throw ConfigError(f.path("mode"), "expected \"translate\" or \"rotate\", got " + config::describe(json(mode)));
}

JsonLine cordic_output(const golden::CordicTranslateOut& o) {
    return JsonLine().num("magnitude", o.magnitude.raw()).num("phase", o.phase.raw()).flag("overflow", o.overflow);
}

JsonLine cordic_output(const golden::CordicRotateOut& o) {
    return JsonLine().num("x", o.x.raw()).num("y", o.y.raw()).flag("overflow", o.overflow);
}

namespace {

std::string eval_cordic(const json& j, const golden::ControllerParams& p) {
    const CordicInput in = cordic_input(j);
    golden::GoldenCordic cordic(p.cordic);
    if (in.rotate) return cordic_output(cordic.rotate(in.rotation.x, in.rotation.y, in.rotation.phase)).str();
    return cordic_output(cordic.translate(in.translate.x, in.translate.y)).str();
}

// ---- vs ----------------------------------------------------------------------

}  // namespace

golden::VelocitySelectorIn vs_input(const json& j, const golden::ControllerParams& p) {
    Fields f(j, "");
    golden::VelocitySelectorIn in;
    const bool thesis = p.policy == golden::Policy::thesis;
    try {
        // The two policies' selectors take different inputs: say which one
        // is active when a key belongs to the other.
        if (thesis) f.only({"vx", "vy"});
        else f.only({"speed", "phase", "index"});
    } catch (const ConfigError& e) {
        throw ConfigError(e.field(), e.problem() + (thesis ? " under --policy thesis; rvo takes speed, phase, index"
                                                           : " under --policy rvo; thesis takes vx, vy"));
    }
    if (thesis) {
        in.vx = q5_11(f, "vx");  // the candidate that collided, Q5.11
        in.vy = q5_11(f, "vy");
    } else {
        in.speed = magnitude(f, "speed");  // preferred velocity, polar, and the candidate wanted
        in.phase = phase(f, "phase");
        in.index = f.uint16("index");
    }
    return in;
}

JsonLine vs_output(const golden::VelocitySelectorOut& o, const golden::ControllerParams& p) {
    JsonLine line;
    line.num("vx", o.vx.raw()).num("vy", o.vy.raw()).flag("overflow", o.overflow);
    if (p.policy != golden::Policy::thesis) line.flag("valid", o.valid);
    return line;
}

namespace {

std::string eval_vs(const json& j, const golden::ControllerParams& p) {
    golden::GoldenCordic cordic(p.cordic);
    return vs_output(golden::velocity_selector(vs_input(j, p), p.vs, cordic), p).str();
}

// ---- step --------------------------------------------------------------------

golden::RobotState robot_state(const json& j, const std::string& path) {
    Fields f(j, path);
    f.only({"x", "y", "vx", "vy", "ax", "ay", "tx", "ty", "free_steps"});
    golden::RobotState r;
    r.x = q5_11(f, "x");
    r.y = q5_11(f, "y");
    r.vx = q5_11(f, "vx");
    r.vy = q5_11(f, "vy");
    r.ax = q5_11(f, "ax");
    r.ay = q5_11(f, "ay");
    r.tx = q5_11(f, "tx");
    r.ty = q5_11(f, "ty");
    r.free_steps = static_cast<uint16_t>(f.integer_or("free_steps", 0, UINT16_MAX, 0));
    return r;
}

std::vector<golden::RobotState> robot_states(const Fields& f) {
    const json& robots = f.member("robots");
    if (!robots.is_array() || robots.empty() || robots.size() > kMaxRobots) {
        throw ConfigError(f.path("robots"), "expected an array of 1 to " + std::to_string(kMaxRobots) +
                                                " robot objects, got " + config::describe(robots));
    }
    std::vector<golden::RobotState> states;
    states.reserve(robots.size());
    for (std::size_t i = 0; i < robots.size(); ++i) {
        states.push_back(robot_state(robots[i], config::index("robots", i)));
    }
    return states;
}

ordered_json command_json(const golden::RobotCommand& c) {
    ordered_json j;
    j["vx"] = c.vx.raw();
    j["vy"] = c.vy.raw();
    j["reached"] = c.reached;
    j["avoided"] = c.avoided;
    j["fallback"] = c.fallback;
    j["biased"] = c.biased;
    j["overflow"] = c.overflow;
    if (c.made_way) j["made_way"] = true;  // only with make_way on: other outputs stay as they were
    j["iterations"] = c.iterations;
    j["free_steps"] = c.free_steps;
    return j;
}

ordered_json counters_json(const golden::StepCounters& c) {
    ordered_json j;
    j["iterations"] = c.iterations;
    j["fallbacks"] = c.fallbacks;
    j["overflows"] = c.overflows;
    j["reached"] = c.reached;
    j["avoided"] = c.avoided;
    j["um_ops"] = c.um_ops;
    j["cd_ops"] = c.cd_ops;
    j["vs_ops"] = c.vs_ops;
    j["cordic_ops"] = c.cordic_ops;
    return j;
}

std::string eval_step(const json& j, const golden::ControllerParams& p) {
    return step_output(golden::accelerator_step(step_input(j), p)).dump();
}

// ---- nbr -----------------------------------------------------------------------

// A line may carry its own neighbour_radius / max_neighbours (as every
// s_axis_robot beat does), overriding --config's for that line.
std::string eval_nbr(const json& j, const golden::ControllerParams& p) {
    golden::NeighbourSelectParams nbr = p.nbr;
    if (j.is_object()) config::read_neighbours(config::Fields(j, ""), nbr);
    return nbr_output(golden::neighbour_select_all(nbr_input(j), nbr)).dump();
}

}  // namespace

golden::UpdateUnitIn um_input(const json& j) {
    Fields f(j, "");
    f.only({"x", "y", "vx", "vy", "ax", "ay", "t"});
    golden::UpdateUnitIn in;
    in.x = q5_11(f, "x");
    in.y = q5_11(f, "y");
    in.vx = q5_11(f, "vx");
    in.vy = q5_11(f, "vy");
    in.ax = q5_11(f, "ax");
    in.ay = q5_11(f, "ay");
    in.t = f.uint16("t");
    return in;
}

golden::CollisionUnitIn cd_input(const json& j) {
    Fields f(j, "");
    f.only({"x1", "y1", "vx1", "vy1", "x2", "y2", "vx2", "vy2", "r2"});
    golden::CollisionUnitIn in;
    in.x1 = q5_11(f, "x1");
    in.y1 = q5_11(f, "y1");
    in.vx1 = q5_11(f, "vx1");
    in.vy1 = q5_11(f, "vy1");
    in.x2 = q5_11(f, "x2");
    in.y2 = q5_11(f, "y2");
    in.vx2 = q5_11(f, "vx2");
    in.vy2 = q5_11(f, "vy2");
    in.r2 = fixed::Q10_22::from_raw(f.uint32("r2"));
    return in;
}

JsonLine um_output(const golden::UpdateUnitOut& o) {
    return JsonLine()
        .num("xnew", o.xnew.raw())
        .num("ynew", o.ynew.raw())
        .num("vxnew", o.vxnew.raw())
        .num("vynew", o.vynew.raw())
        .flag("overflow", o.overflow);
}

JsonLine cd_output(const golden::CollisionUnitOut& o) {
    return JsonLine()
        .num("r_sq", o.r_sq)
        .num("vab_sq", o.vab_sq)
        .num("dot", o.dot)
        .wide("dot_sq", o.dot_sq)
        .wide("lhs", o.lhs)
        .wide("rhs", o.rhs)
        .flag("in_cone", o.in_cone)
        .flag("overlap", o.overlap)
        .flag("approaching", o.approaching)
        .flag("within_horizon", o.within_horizon)
        .flag("collision", o.collision);
}

std::vector<golden::NeighbourPosition> nbr_input(const json& j) {
    Fields f(j, "");
    f.only({"robots", "neighbour_radius", "max_neighbours"});
    const json& robots = f.member("robots");
    if (!robots.is_array() || robots.empty() || robots.size() > kMaxRobots) {
        throw ConfigError(f.path("robots"), "expected an array of 1 to " + std::to_string(kMaxRobots) +
                                                " robot objects, got " + config::describe(robots));
    }
    std::vector<golden::NeighbourPosition> pos;
    pos.reserve(robots.size());
    for (std::size_t i = 0; i < robots.size(); ++i) {
        Fields r(robots[i], config::index("robots", i));
        r.only({"x", "y"});
        pos.push_back({q5_11(r, "x"), q5_11(r, "y")});
    }
    return pos;
}

ordered_json nbr_output(const std::vector<golden::NeighbourList>& lists) {
    ordered_json out;
    out["neighbours"] = ordered_json::array();
    for (const golden::NeighbourList& l : lists) {
        ordered_json one;
        one["count"] = l.count();
        one["ids"] = l.ids;
        out["neighbours"].push_back(one);
    }
    return out;
}

std::vector<golden::RobotState> step_input(const json& j) {
    Fields f(j, "");
    f.only({"robots"});
    return robot_states(f);
}

ordered_json step_output(const golden::StepResult& r) {
    ordered_json out;
    out["commands"] = ordered_json::array();
    for (const golden::RobotCommand& c : r.commands) out["commands"].push_back(command_json(c));
    out["counters"] = counters_json(r.counters);
    return out;
}

namespace {

const Block kBlocks[] = {
    {"um", "update unit: x y vx vy ax ay t -> xnew ynew vxnew vynew overflow", eval_um},
    {"cd", "collision unit: x1 y1 vx1 vy1 x2 y2 vx2 vy2 r2 -> r_sq vab_sq dot dot_sq lhs rhs\n"
           "          in_cone overlap approaching within_horizon collision",
     eval_cd},
    {"cordic", "CORDIC: mode=translate x y -> magnitude phase overflow; mode=rotate x y phase -> x y overflow",
     eval_cordic},
    {"vs", "velocity selector: thesis vx vy -> vx vy overflow; rvo speed phase index -> vx vy overflow valid",
     eval_vs},
    {"step", "one control step: robots[{x y vx vy ax ay tx ty free_steps?}] -> commands[] counters", eval_step},
    {"nbr", "neighbour selection: robots[{x y}] -> neighbours[{count ids[]}] (neighbour_radius, max_neighbours)",
     eval_nbr},
};

}  // namespace

const Block* find_block(const std::string& name) {
    for (const Block& b : kBlocks) {
        if (name == b.name) return &b;
    }
    return nullptr;
}

std::vector<std::string> block_names() {
    std::vector<std::string> names;
    for (const Block& b : kBlocks) names.emplace_back(b.name);
    return names;
}

std::string blocks_help() {
    std::string s = "Blocks (raw integers, formats in docs/eval.md):\n";
    for (const Block& b : kBlocks) {
        std::string name = b.name;
        name.resize(8, ' ');  // align the summaries
        s += "  " + name + b.summary + "\n";
    }
    return s;
}

}  // namespace mrca::app
