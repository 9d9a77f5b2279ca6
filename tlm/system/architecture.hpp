// The accelerator's micro-architecture as configuration (docs/timing.md):
// how many units of each kind, private to each robot's controller or shared
// by all through a round-robin arbiter, and each unit's timing. Changing the
// architecture is editing a JSON file, never the code.
//
// {
//   "name": "thesis-parallel",
//   "clock_ns": 10,
//   "update_unit":       {"mapping": "per_robot", "count": 1,     "micro_architecture": "iterative"},
//   "collision_unit":    {"mapping": "per_robot", "count": "n-1", "micro_architecture": "iterative"},
//   "velocity_selector": {"mapping": "per_robot", "count": 1},
//   "cordic":            {"mapping": "per_robot", "count": 1,     "micro_architecture": "parallel"},
//   "scheduler_cycles": 2, "controller_cycles": 1, "watchdog_cycles": 10000000,
//   "target_checkers": 0,
//   "neighbour_select":  {"micro_architecture": "all_pairs", "lanes": 1}
// }
// "neighbour_select" (optional) is the scheduler's neighbour-selection block,
// used when the parameters select neighbours: "all_pairs" (the default)
// walks every pair through "lanes" distance lanes (the rows, robots, whose
// pairs it walks at once); "grid" bins the robots into 2^"grid_bits" cells
// a side (1..6, default 4) and walks each robot's 3 x 3 cells only, one lane.
// "target_checkers" (optional): 0, one target checker per robot; K >= 1, K
// checkers shared by the robots, K a cycle, which adds ceil(n / K) cycles
// before the controllers start (2 K multipliers instead of 2 per robot).
// "controllers" (optional): 0, the default, one controller per robot, which
// sees every robot's state on wires; C >= 1, C controllers shared by the
// robots (robot r on controller r mod C; at most one per robot), which read
// the states, predictions and neighbour lists from the scheduler's state
// memory: "state_read_cycles" (default 1, a registered block RAM) before a
// controller's prediction batch, before each of its robots, and before each
// of its pair-check batches (the beats then follow one a clock). A shared
// controller predicts all its robots in one batch, waits for the barrier,
// then runs its robots' control steps one after another, in robot order.
// "controller_dispatch" (optional, shared controllers only): "interleaved"
// (the default, the r mod C above) or "next_free": after the barrier each
// free controller is granted the next robot not yet taken at the following
// edge (lowest controller first when several are free at once; a controller
// told that none is left is done), which evens out robots of unequal work.
// Timed model only so far: the RTL scheduler has one controller per robot.
// "stages" (collision_unit, pipelined only; optional): its register stages,
// 3..6 (default 6), which is its latency; fewer chain more of the datapath
// between two registers, the same values.
// Every unit accepts optional "latency" and "ii" (cycles) that override the
// micro-architecture's; the RTL must then be given the same.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "tlm/golden/cordic.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::system {

enum class Mapping { per_robot, shared };

struct UnitConfig {
    Mapping mapping = Mapping::per_robot;
    unsigned count = 1;           // units per robot, or in the shared pool
    bool count_n_minus_1 = false; // "count": "n-1": one per other robot (the thesis' parallel CDs)
    std::string micro_architecture;
    unsigned latency = 1;         // cycles from acceptance to result
    unsigned ii = 1;              // initiation interval, cycles
    unsigned rotations_per_stage = 1;  // cordic parallel: micro-rotations per register stage
    unsigned stages = 0;          // collision_unit pipelined: register stages = latency, 3..6 (0: 6)

    // The pipelined collision unit's register stages (its latency).
    static constexpr unsigned kDefaultCdStages = 6;  // rtl/src/collision_unit.v's Stages
    unsigned cd_stages() const { return stages == 0 ? kDefaultCdStages : stages; }
    // What the RTL is given as Stages (CdStages in the top): the pipelined
    // unit's stages when not the default, else 0 (nothing to set, so the
    // default architectures' syntheses and packages stay as they were).
    unsigned cd_stages_param() const {
        return micro_architecture == "pipelined" && cd_stages() != kDefaultCdStages ? cd_stages() : 0;
    }

    // Units per pool for n robots.
    unsigned units(unsigned n_robots) const {
        const unsigned c = count_n_minus_1 ? (n_robots > 1 ? n_robots - 1 : 1) : count;
        return c == 0 ? 1 : c;
    }
};

struct ArchitectureConfig {
    std::string name = "default";
    double clock_ns = 10.0;  // 100 MHz
    UnitConfig update_unit;
    UnitConfig collision_unit;
    UnitConfig velocity_selector;
    UnitConfig cordic;
    unsigned scheduler_cycles = 2;     // target checker: subtract, square-sum and compare
    unsigned target_checkers = 0;      // 0: one per robot; K: K shared, robots g K .. g K + K - 1 in cycle g

    // Cycles from the step's acceptance to the controllers' start without
    // neighbour selection: scheduler_cycles, plus ceil(n / K) with K shared
    // target checkers (each group's compare is registered).
    unsigned start_cycles(unsigned n_robots) const {
        return scheduler_cycles + (target_checkers == 0 ? 0 : (n_robots + target_checkers - 1) / target_checkers);
    }
    // The RTL scheduler's TargetCheckers for `slots` robots: at most one per
    // robot (more start no sooner), 0 with a checker per robot.
    unsigned rtl_target_checkers(unsigned slots) const {
        return target_checkers < slots ? target_checkers : slots;
    }
    unsigned controllers = 0;          // 0: one per robot; C: C shared controllers, states in memory
    unsigned state_read_cycles = 1;    // shared controllers: the state memory's read latency, cycles
    bool dispatch_next_free = false;   // shared controllers: "next_free" dispatch (else "interleaved")
    // The controllers built for n robots: one per robot, or C (at most n).
    unsigned controller_count(unsigned n_robots) const {
        return controllers == 0 || controllers > n_robots ? n_robots : controllers;
    }
    unsigned controller_cycles = 1;    // registered decision: from the edge a controller learns an input to its request's handshake
    uint64_t watchdog_cycles = 10'000'000;  // a step longer than this reports itself
    unsigned neighbour_lanes = 1;      // neighbour_select.lanes, 1..64
    unsigned neighbour_grid_bits = 0;  // neighbour_select "grid": its grid_bits, 1..6; 0: "all_pairs"
    // controller_schedule "overlapped": each controller issues its path
    // planner's translate and right-hand-rule batch beside its prediction and
    // waits for the prediction barrier only before its first candidate pair
    // checks ("sequential", the default: after the barrier, as the thesis).
    bool overlapped_controller = false;
};

// Timing of each micro-architecture (cycles). The RTL implements exactly these.
//   update_unit    iterative: latency 8,  II 8 (two shared multipliers, thesis)
//                  pipelined: latency 4,  II 1
//   collision_unit iterative: latency 10, II 10 (thesis)
//                  pipelined: latency S, II 1, S = stages (3..6, default
//                               6; fewer chain more work per stage)
//   cordic         parallel:    latency ceil(iterations / R) + 2, II 1, with
//                               R = rotations_per_stage (1: iterations + 2)
//                  word_serial: latency iterations + 2, II iterations
//   velocity_selector: an FSM around its CORDIC calls: thesis 2 own cycles,
//                  rvo 1 (II = one whole selection).
void apply_micro_architecture(const char* block, UnitConfig& u, const golden::CordicParams& cordic);

// The default: the thesis' parallel architecture (every robot owns its units,
// n-1 collision units each, iterative UM/CD, pipelined CORDIC).
ArchitectureConfig default_architecture(const golden::CordicParams& cordic);

// Parses an architecture document; unknown keys, wrong types and bad values
// throw config::ConfigError naming the field.
// The combinations the accelerator cannot build are refused here, at load.
ArchitectureConfig architecture_from_json(const nlohmann::json& j, const golden::CordicParams& cordic);

// Throws config::ConfigError naming the field when the units cannot be wired:
// a per_robot CORDIC needs per_robot velocity selectors (a shared selector
// serves no one robot, so it has no robot's CORDIC to call).
void check_architecture(const ArchitectureConfig& a);
nlohmann::ordered_json to_json(const ArchitectureConfig& a);

const char* to_string(Mapping m);

// The architecture's entry for a unit kind (both CORDIC channels: cordic).
const UnitConfig& unit_config(const ArchitectureConfig& a, axis::Unit unit);

}  // namespace mrca::system
