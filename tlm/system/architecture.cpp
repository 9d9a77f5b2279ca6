#include "tlm/system/architecture.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "tlm/config/json_fields.hpp"
#include "tlm/golden/neighbour_select.hpp"

namespace mrca::system {

using config::ConfigError;
using config::Fields;

const char* to_string(Mapping m) { return m == Mapping::shared ? "shared" : "per_robot"; }

void apply_micro_architecture(const char* block, UnitConfig& u, const golden::CordicParams& cordic) {
    const std::string& m = u.micro_architecture;
    const std::string b = block;
    if (b == "update_unit") {
        if (m == "iterative") { u.latency = 8; u.ii = 8; return; }
        if (m == "pipelined") { u.latency = 4; u.ii = 1; return; }
    } else if (b == "collision_unit") {
        if (m == "iterative") { u.latency = 10; u.ii = 10; return; }
        if (m == "pipelined") { u.latency = u.cd_stages(); u.ii = 1; return; }
    } else if (b == "cordic") {
        if (m == "parallel") {
            const unsigned r = u.rotations_per_stage == 0 ? 1 : u.rotations_per_stage;
            u.latency = (cordic.iterations + r - 1) / r + 2;
            u.ii = 1;
            return;
        }
        if (m == "word_serial") { u.latency = cordic.iterations + 2; u.ii = cordic.iterations; return; }
    } else if (b == "velocity_selector") {
        if (m == "fsm") { u.latency = 2; u.ii = 2; return; }  // own cycles; CORDIC calls come on top
    }
    throw ConfigError(b + ".micro_architecture", "unknown micro-architecture '" + m + "'");
}

namespace {

UnitConfig unit(const char* block, Mapping mapping, unsigned count, const char* uarch,
                const golden::CordicParams& cordic) {
    UnitConfig u;
    u.mapping = mapping;
    u.count = count;
    u.micro_architecture = uarch;
    apply_micro_architecture(block, u, cordic);
    return u;
}

void read_unit(const Fields& top, const char* block, UnitConfig& u, const golden::CordicParams& cordic) {
    if (!top.has(block)) return;
    const Fields f(top.member(block), top.path(block));
    if (std::strcmp(block, "cordic") == 0)
        f.only({"mapping", "count", "micro_architecture", "rotations_per_stage", "latency", "ii"});
    else if (std::strcmp(block, "collision_unit") == 0)
        f.only({"mapping", "count", "micro_architecture", "stages", "latency", "ii"});
    else
        f.only({"mapping", "count", "micro_architecture", "latency", "ii"});
    if (f.has("mapping")) {
        const std::string m = f.string("mapping");
        if (m == "per_robot") u.mapping = Mapping::per_robot;
        else if (m == "shared") u.mapping = Mapping::shared;
        else throw ConfigError(f.path("mapping"), "expected \"per_robot\" or \"shared\", got \"" + m + "\"");
    }
    if (f.has("count")) {
        const nlohmann::json& c = f.member("count");
        if (c.is_string()) {
            if (c.get<std::string>() != "n-1")
                throw ConfigError(f.path("count"), "expected a positive integer or \"n-1\", got " + config::describe(c));
            u.count_n_minus_1 = true;
        } else {
            u.count = static_cast<unsigned>(f.integer("count", 1, 4096));
            u.count_n_minus_1 = false;
        }
    }
    if (f.has("micro_architecture")) {
        u.micro_architecture = f.string("micro_architecture");
        try {
            apply_micro_architecture(block, u, cordic);
        } catch (const ConfigError&) {
            throw ConfigError(f.path("micro_architecture"), "unknown micro-architecture '" + u.micro_architecture + "'");
        }
    }
    if (f.has("rotations_per_stage")) {
        // More than one micro-rotation between registers: fewer stages, a
        // longer combinational path (the clock is the architect's to choose).
        const int64_t most = std::max<int64_t>(1, cordic.iterations);
        u.rotations_per_stage = static_cast<unsigned>(f.integer("rotations_per_stage", 1, most));
        if (u.micro_architecture != "parallel" && u.rotations_per_stage != 1)
            throw ConfigError(f.path("rotations_per_stage"),
                              "only the parallel CORDIC chains micro-rotations; " + u.micro_architecture +
                                  " takes 1, got " + std::to_string(u.rotations_per_stage));
        apply_micro_architecture(block, u, cordic);
    }
    if (f.has("stages")) {
        // Fewer registers, more work between two of them (docs/rtl_collision_unit.md).
        u.stages = static_cast<unsigned>(f.integer("stages", 3, 6));
        if (u.micro_architecture != "pipelined")
            throw ConfigError(f.path("stages"), "only the pipelined collision unit has register stages; " +
                                                    u.micro_architecture + " has none, got " + std::to_string(u.stages));
        apply_micro_architecture(block, u, cordic);
    }
    if (f.has("latency")) u.latency = static_cast<unsigned>(f.integer("latency", 1, 100000));
    if (f.has("ii")) u.ii = static_cast<unsigned>(f.integer("ii", 1, 100000));
    if (u.mapping == Mapping::shared && u.count_n_minus_1)
        throw ConfigError(f.path("count"), "\"n-1\" is a per_robot count; give a shared pool an integer");
}

nlohmann::ordered_json unit_json(const UnitConfig& u) {
    nlohmann::ordered_json j;
    j["mapping"] = to_string(u.mapping);
    if (u.count_n_minus_1) j["count"] = "n-1";
    else j["count"] = u.count;
    j["micro_architecture"] = u.micro_architecture;
    // Written only when not 1: earlier files and config.json stay as they were.
    if (u.rotations_per_stage != 1) j["rotations_per_stage"] = u.rotations_per_stage;
    if (u.stages != 0) j["stages"] = u.stages;
    j["latency"] = u.latency;
    j["ii"] = u.ii;
    return j;
}

}  // namespace

ArchitectureConfig default_architecture(const golden::CordicParams& cordic) {
    ArchitectureConfig a;
    a.name = "thesis-parallel";
    a.update_unit = unit("update_unit", Mapping::per_robot, 1, "iterative", cordic);
    a.collision_unit = unit("collision_unit", Mapping::per_robot, 1, "iterative", cordic);
    a.collision_unit.count_n_minus_1 = true;
    a.velocity_selector = unit("velocity_selector", Mapping::per_robot, 1, "fsm", cordic);
    a.cordic = unit("cordic", Mapping::per_robot, 1, "parallel", cordic);
    return a;
}

ArchitectureConfig architecture_from_json(const nlohmann::json& j, const golden::CordicParams& cordic) {
    ArchitectureConfig a = default_architecture(cordic);
    const Fields f(j, "");
    f.only({"name", "clock_ns", "update_unit", "collision_unit", "velocity_selector", "cordic",
            "scheduler_cycles", "controller_cycles", "watchdog_cycles", "neighbour_select", "controller_schedule",
            "target_checkers", "controllers", "state_read_cycles", "controller_dispatch"});
    if (f.has("name")) a.name = f.string("name");
    if (f.has("clock_ns")) {
        const nlohmann::json& c = f.member("clock_ns");
        if (!c.is_number() || c.get<double>() <= 0.0 || c.get<double>() > 1e6)
            throw ConfigError(f.path("clock_ns"), "expected a clock period in (0, 1e6] ns, got " + config::describe(c));
        a.clock_ns = c.get<double>();
    }
    read_unit(f, "update_unit", a.update_unit, cordic);
    read_unit(f, "collision_unit", a.collision_unit, cordic);
    read_unit(f, "velocity_selector", a.velocity_selector, cordic);
    read_unit(f, "cordic", a.cordic, cordic);
    if (f.has("scheduler_cycles")) a.scheduler_cycles = static_cast<unsigned>(f.integer("scheduler_cycles", 0, 1000));
    if (f.has("target_checkers")) a.target_checkers = static_cast<unsigned>(f.integer("target_checkers", 0, 1024));
    if (f.has("controllers")) a.controllers = static_cast<unsigned>(f.integer("controllers", 0, 1024));
    if (f.has("state_read_cycles")) {
        if (a.controllers == 0)
            throw ConfigError(f.path("state_read_cycles"),
                              "applies to shared controllers only (set \"controllers\"; with one controller per "
                              "robot the states are wires)");
        a.state_read_cycles = static_cast<unsigned>(f.integer("state_read_cycles", 0, 64));
    }
    if (f.has("controller_dispatch")) {
        const std::string d = f.string("controller_dispatch");
        if (d != "interleaved" && d != "next_free")
            throw ConfigError(f.path("controller_dispatch"), "expected \"interleaved\" or \"next_free\", got \"" + d + "\"");
        if (a.controllers == 0)
            throw ConfigError(f.path("controller_dispatch"),
                              "applies to shared controllers only (set \"controllers\"; one per robot has no choice)");
        a.dispatch_next_free = d == "next_free";
    }
    if (f.has("controller_cycles")) a.controller_cycles = static_cast<unsigned>(f.integer("controller_cycles", 0, 1000));
    if (f.has("watchdog_cycles"))
        a.watchdog_cycles = static_cast<uint64_t>(f.integer("watchdog_cycles", 1, INT64_MAX / 1000));
    if (f.has("neighbour_select")) {
        const Fields n(f.member("neighbour_select"), f.path("neighbour_select"));
        n.only({"micro_architecture", "lanes", "grid_bits"});
        const std::string micro = n.has("micro_architecture") ? n.string("micro_architecture") : "all_pairs";
        if (micro != "all_pairs" && micro != "grid")
            throw ConfigError(n.path("micro_architecture"), "expected \"all_pairs\" or \"grid\", got \"" + micro + "\"");
        if (n.has("lanes")) a.neighbour_lanes = static_cast<unsigned>(n.integer("lanes", 1, 64));
        if (micro == "grid") {
            a.neighbour_grid_bits = 4;  // 16 x 16 cells: 2 m cells at a 2 m radius cover the 32 m plane
            if (n.has("grid_bits"))
                a.neighbour_grid_bits = static_cast<unsigned>(n.integer("grid_bits", 1, golden::kGridBitsMax));
            if (a.neighbour_lanes != 1)
                throw ConfigError(n.path("lanes"), "the grid walks one robot's cells at a time: lanes must be 1 with \"grid\"");
        } else if (n.has("grid_bits")) {
            throw ConfigError(n.path("grid_bits"), "applies to \"micro_architecture\": \"grid\" only");
        }
    }
    if (f.has("controller_schedule")) {
        const std::string c = f.string("controller_schedule");
        if (c == "overlapped") a.overlapped_controller = true;
        else if (c == "sequential") a.overlapped_controller = false;
        else throw ConfigError(f.path("controller_schedule"), "expected \"sequential\" or \"overlapped\", got \"" + c + "\"");
    }
    check_architecture(a);
    return a;
}

void check_architecture(const ArchitectureConfig& a) {
    if (a.controllers != 0 && a.overlapped_controller)
        throw ConfigError("controller_schedule",
                          "\"overlapped\" needs one controller per robot (a shared controller predicts all its "
                          "robots before it plans any; drop \"controllers\" or use \"sequential\")");
    if (a.cordic.mapping == Mapping::per_robot && a.velocity_selector.mapping == Mapping::shared)
        throw ConfigError("cordic.mapping",
                          "per_robot CORDIC needs per_robot velocity selectors (a shared selector has no robot)");
}

nlohmann::ordered_json to_json(const ArchitectureConfig& a) {
    nlohmann::ordered_json j;
    j["name"] = a.name;
    j["clock_ns"] = a.clock_ns;
    j["update_unit"] = unit_json(a.update_unit);
    j["collision_unit"] = unit_json(a.collision_unit);
    j["velocity_selector"] = unit_json(a.velocity_selector);
    j["cordic"] = unit_json(a.cordic);
    j["scheduler_cycles"] = a.scheduler_cycles;
    j["controller_cycles"] = a.controller_cycles;
    j["watchdog_cycles"] = a.watchdog_cycles;
    // Written only when it differs from all pairs in one lane: every earlier file and
    // run's config.json stays byte for byte what it was.
    if (a.neighbour_grid_bits != 0)
        j["neighbour_select"] = {{"micro_architecture", "grid"}, {"grid_bits", a.neighbour_grid_bits}};
    else if (a.neighbour_lanes != 1)
        j["neighbour_select"] = {{"lanes", a.neighbour_lanes}};
    if (a.overlapped_controller) j["controller_schedule"] = "overlapped";
    if (a.target_checkers != 0) j["target_checkers"] = a.target_checkers;
    if (a.controllers != 0) {
        j["controllers"] = a.controllers;
        j["state_read_cycles"] = a.state_read_cycles;
        if (a.dispatch_next_free) j["controller_dispatch"] = "next_free";
    }
    return j;
}

const UnitConfig& unit_config(const ArchitectureConfig& a, axis::Unit unit) {
    switch (unit) {
        case axis::Unit::update_unit: return a.update_unit;
        case axis::Unit::collision_unit: return a.collision_unit;
        case axis::Unit::cordic_translate:
        case axis::Unit::cordic_rotate: return a.cordic;
        case axis::Unit::velocity_selector: break;
        case axis::Unit::neighbour_select:
            throw std::invalid_argument("neighbour_select has no unit entry in an architecture");
    }
    return a.velocity_selector;
}

}  // namespace mrca::system
