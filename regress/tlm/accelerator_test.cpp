// The whole timed accelerator: it returns exactly the golden controller's
// commands (and does exactly the golden number of unit operations) for random
// N-robot states under both policies and three architectures; shared and
// parallel units give the same commands at the latency the configuration
// implies; it neither deadlocks nor hangs; its trace has one event per
// transaction.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

#include "tlm/config/json_fields.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/accelerator_report.hpp"
#include "tlm/system/timed_session.hpp"
#include "tlm/system/trace_recorder.hpp"
#include "regress/common/expect_refused.hpp"
#include "regress/common/expect_step.hpp"
#include "regress/common/random_states.hpp"

using namespace mrca;
using golden::Policy;
using golden::RobotState;
using system::ArchitectureConfig;
using system::Mapping;
using system::TimedSession;

namespace {

using test::expect_same;
using test::random_states;

fixed::Q5_11 m(double metres) { return test::metres(metres); }

ArchitectureConfig arch(const std::string& kind) {
    const golden::CordicParams cp;
    ArchitectureConfig a = system::default_architecture(cp);  // all parallel (the thesis)
    a.name = kind;
    if (kind == "shared") {  // one unit of each kind for everybody
        for (system::UnitConfig* u : {&a.update_unit, &a.collision_unit, &a.velocity_selector, &a.cordic}) {
            u->mapping = Mapping::shared;
            u->count = 1;
            u->count_n_minus_1 = false;
        }
    } else if (kind == "mixed") {
        a.update_unit.mapping = Mapping::shared;
        a.update_unit.count = 1;
        a.update_unit.micro_architecture = "pipelined";
        system::apply_micro_architecture("update_unit", a.update_unit, cp);
        a.collision_unit.count_n_minus_1 = false;
        a.collision_unit.count = 2;
        a.collision_unit.micro_architecture = "pipelined";
        system::apply_micro_architecture("collision_unit", a.collision_unit, cp);
        a.cordic.mapping = Mapping::shared;
        a.cordic.count = 2;
        a.cordic.micro_architecture = "word_serial";
        system::apply_micro_architecture("cordic", a.cordic, cp);
    }
    return a;
}

class TimedEqualsGolden : public ::testing::TestWithParam<std::tuple<int, Policy, int>> {};

}  // namespace

// One process per (N, policy, shard); the three architectures run side by
// side. N = 32 runs in 4 shards of 250 states, in a sparser box (the
// thesis policy's unbounded cone makes crowded 32-robot steps very long).
TEST_P(TimedEqualsGolden, CommandsAndUnitOperationsEqualTheGoldenStepInThreeArchitectures) {
    const std::size_t n = static_cast<std::size_t>(std::get<0>(GetParam()));
    const Policy policy = std::get<1>(GetParam());
    const int shard = std::get<2>(GetParam());
    const golden::ControllerParams p = golden::default_params(policy);
    const int steps = n >= 32 ? 250 : 1000;
    const double spacing = n >= 32 ? 2.5 : 1.2;
    std::vector<std::unique_ptr<TimedSession>> sessions;
    for (const char* kind : {"parallel", "shared", "mixed"})
        sessions.push_back(std::make_unique<TimedSession>(n, p, arch(kind), nullptr, kind));
    const uint64_t seed = 1000 + n * 10 + (policy == Policy::rvo) + 100000 * static_cast<uint64_t>(shard);
    std::mt19937_64 rng(seed);
    for (int k = 0; k < steps; ++k) {
        const std::vector<RobotState> s = random_states(rng, n, spacing);
        const golden::StepResult want = golden::accelerator_step(s, p);
        for (auto& session : sessions) {
            const std::string where = std::string(session->accelerator().architecture().name) + " " +
                                      to_string(policy) + " N=" + std::to_string(n) + " seed " +
                                      std::to_string(seed) + " step " + std::to_string(k);
            expect_same(want, session->step(s), where);
            if (HasFatalFailure()) return;
        }
    }
}

namespace {
std::string param_name(const ::testing::TestParamInfo<std::tuple<int, Policy, int>>& param_info) {
    const auto& [n, policy, shard] = param_info.param;
    return "N" + std::to_string(n) + "_" + golden::to_string(policy) + (n >= 32 ? "_shard" + std::to_string(shard) : "");
}
}  // namespace

INSTANTIATE_TEST_SUITE_P(Robots, TimedEqualsGolden,
                         ::testing::Combine(::testing::Values(2, 3, 8), ::testing::Values(Policy::thesis, Policy::rvo),
                                            ::testing::Values(0)),
                         param_name);
INSTANTIATE_TEST_SUITE_P(ManyRobots, TimedEqualsGolden,
                         ::testing::Combine(::testing::Values(32), ::testing::Values(Policy::thesis, Policy::rvo),
                                            ::testing::Values(0, 1, 2, 3)),
                         param_name);

// rvo make way: a parked robot's sensing batch, side call, translate,
// rotate and candidate search run through the same timed datapath in every
// controller schedule (wired, overlapped, shared interleaved, shared
// next-free), with the golden commands; enough of them step aside that the
// check is not vacuous.
TEST(TimedEqualsGolden, MakeWayCommandsEqualTheGoldenStepInEveryControllerSchedule) {
    golden::ControllerParams p = golden::default_params(Policy::rvo);
    p.make_way.enabled = true;
    std::vector<ArchitectureConfig> archs;
    for (const char* kind : {"parallel", "shared", "mixed"}) archs.push_back(arch(kind));
    ArchitectureConfig a = arch("parallel");
    a.overlapped_controller = true;
    a.name = "overlapped";
    archs.push_back(a);
    a = arch("shared");
    a.controllers = 3;
    a.state_read_cycles = 2;
    a.name = "controllers_3";
    archs.push_back(a);
    a.dispatch_next_free = true;
    a.name = "controllers_3_next_free";
    archs.push_back(a);
    const std::size_t ns[] = {3, 8};
    std::vector<std::unique_ptr<TimedSession>> by_n[2];  // every module before the simulation starts
    for (int k = 0; k < 2; ++k)
        for (const ArchitectureConfig& c : archs)
            by_n[k].push_back(std::make_unique<TimedSession>(ns[k], p, c, nullptr, c.name + "_n" + std::to_string(ns[k])));
    for (int nk = 0; nk < 2; ++nk) {
        const std::size_t n = ns[nk];
        std::vector<std::unique_ptr<TimedSession>>& sessions = by_n[nk];
        std::mt19937_64 rng(4242 + n);
        uint64_t made_way = 0, parked = 0;
        for (int k = 0; k < 400; ++k) {
            const std::vector<RobotState> s = test::make_way_states(rng, n);
            const golden::StepResult want = golden::accelerator_step(s, p);
            for (const golden::RobotCommand& c : want.commands) made_way += c.made_way;
            parked += n / 2;
            for (auto& session : sessions) {
                expect_same(want, session->step(s), session->accelerator().architecture().name + " N=" +
                                                         std::to_string(n) + " step " + std::to_string(k));
                if (HasFatalFailure()) return;
            }
        }
        EXPECT_GT(made_way * 10, parked) << "N=" << n;  // over a tenth of the parked robots step aside
    }
}

namespace {

// Robots far apart, all moving the same way: no pair can collide, so every
// controller does one UM and N-1 CD checks (thesis policy, no planner yet).
std::vector<RobotState> parallel_movers(std::size_t n) {
    std::vector<RobotState> s(n);
    for (std::size_t i = 0; i < n; ++i) {
        s[i].x = m(-10.0 + 2.5 * static_cast<double>(i));
        s[i].y = m(0);
        s[i].vx = m(0);
        s[i].vy = m(0.3);
        s[i].tx = s[i].x;
        s[i].ty = m(10);
    }
    return s;
}

}  // namespace

TEST(SharedVsParallel, OneSharedCollisionUnitSerialisesTheNTimesNMinus1PairChecks) {
    const std::size_t n = 6;
    const golden::ControllerParams p = golden::default_params(Policy::thesis);
    ArchitectureConfig par = arch("parallel"), one = arch("parallel");
    one.name = "one-cd";
    one.collision_unit.mapping = Mapping::shared;
    one.collision_unit.count = 1;
    one.collision_unit.count_n_minus_1 = false;
    TimedSession a(n, p, par, nullptr, "par"), b(n, p, one, nullptr, "one");
    const std::vector<RobotState> s = parallel_movers(n);
    const system::StepOutcome x = a.step(s), y = b.step(s);
    expect_same(golden::accelerator_step(s, p), x, "parallel");
    expect_same(golden::accelerator_step(s, p), y, "one shared collision unit");
    // The thesis' cycles (docs/timing.md), typed in rather than read from the
    // configuration under test, so that a wrong default fails here.
    const uint64_t sched = 2, um = 8, cd = 10, ii = 10, issue = 1;
    // A result is taken and registered one edge after it is shown (3 of
    // them: prediction, candidate UM, last CD); the prediction barrier is
    // sampled one edge later; each of the 3 batches is issued `issue` after
    // the decision edge (docs/rtl_robot_controller.md).
    const uint64_t chain = sched + 3 * issue + um + um + 3 + 1;
    // Parallel: the N-1 CD requests go out one beat per clock to N-1 units.
    EXPECT_EQ(x.latency_cycles, chain + (n - 2) + cd);
    // One unit: the N(N-1) checks go through it one II apart.
    EXPECT_EQ(y.latency_cycles, chain + (n * (n - 1) - 1) * ii + cd);
    EXPECT_EQ(x.latency_cycles, 39u);
    EXPECT_EQ(y.latency_cycles, 325u);
}

// Every micro-architecture's latency and II, typed in from docs/timing.md
// (the numbers the RTL implements; the equivalence benches in regress/equiv
// type the same ones).
TEST(Architecture, EveryMicroArchitectureHasTheDocumentedLatencyAndII) {
    struct Case {
        const char* block;
        const char* uarch;
        unsigned iterations, latency, ii;
    };
    const Case cases[] = {
        {"update_unit", "iterative", 16, 8, 8},    {"update_unit", "pipelined", 16, 4, 1},
        {"collision_unit", "iterative", 16, 10, 10}, {"collision_unit", "pipelined", 16, 6, 1},
        {"cordic", "parallel", 16, 18, 1},           {"cordic", "word_serial", 16, 18, 16},
        {"cordic", "parallel", 8, 10, 1},            {"cordic", "word_serial", 8, 10, 8},
        {"velocity_selector", "fsm", 16, 2, 2},
    };
    for (const Case& c : cases) {
        golden::CordicParams cp;
        cp.iterations = c.iterations;
        system::UnitConfig u;
        u.micro_architecture = c.uarch;
        system::apply_micro_architecture(c.block, u, cp);
        EXPECT_EQ(u.latency, c.latency) << c.block << " " << c.uarch << " at " << c.iterations << " CORDIC iterations";
        EXPECT_EQ(u.ii, c.ii) << c.block << " " << c.uarch << " at " << c.iterations << " CORDIC iterations";
    }
}

// Several micro-rotations per register stage (cordic.rotations_per_stage R):
// S = ceil(iterations / R) stages, latency S + 2, II 1 (the RTL equivalence
// bench's cordic_timing_model.hpp types the same); only the parallel CORDIC
// takes R != 1, and a file that leaves it at 1 writes what it always wrote.
TEST(Architecture, RotationsPerStageShortensTheParallelCordicToCeilOfIterationsOverRPlus2) {
    struct Case {
        unsigned iterations, per_stage, latency;
    };
    for (const Case c : {Case{16, 1, 18}, Case{16, 2, 10}, Case{16, 3, 8}, Case{16, 4, 6}, Case{16, 16, 3},
                         Case{10, 3, 6}, Case{24, 5, 7}}) {
        golden::CordicParams cp;
        cp.iterations = c.iterations;
        const ArchitectureConfig a = system::architecture_from_json(
            nlohmann::json::parse(R"({"cordic": {"rotations_per_stage": )" + std::to_string(c.per_stage) + "}}"), cp);
        EXPECT_EQ(a.cordic.latency, c.latency) << c.iterations << " iterations, R " << c.per_stage;
        EXPECT_EQ(a.cordic.ii, 1u);
        EXPECT_EQ(system::to_json(a)["cordic"].contains("rotations_per_stage"), c.per_stage != 1);
    }
    const golden::CordicParams d;
    // An explicit latency still overrides, read after the stages.
    EXPECT_EQ(system::architecture_from_json(
                  nlohmann::json::parse(R"({"cordic": {"rotations_per_stage": 4, "latency": 9}})"), d)
                  .cordic.latency,
              9u);
    for (const char* bad : {R"({"cordic": {"rotations_per_stage": 0}})", R"({"cordic": {"rotations_per_stage": 17}})",
                            R"({"cordic": {"micro_architecture": "word_serial", "rotations_per_stage": 2}})"})
        test::expect_architecture_refused(bad, "cordic.rotations_per_stage");
    EXPECT_THROW(system::architecture_from_json(nlohmann::json::parse(R"({"update_unit": {"rotations_per_stage": 2}})"), d),
                 config::ConfigError);
}

// neighbour_select's micro-architecture: "grid" with grid_bits (default 4,
// 16 x 16 cells) and one lane; all pairs writes what it always wrote, the
// grid its two keys; a bad value names its field.
TEST(Architecture, NeighbourGridTakesGridBitsOneToSixAndOneLane) {
    const golden::CordicParams d;
    auto read = [&d](const char* text) { return system::architecture_from_json(nlohmann::json::parse(text), d); };
    EXPECT_EQ(read(R"({"neighbour_select": {"micro_architecture": "grid"}})").neighbour_grid_bits, 4u);
    EXPECT_EQ(read(R"({"neighbour_select": {"micro_architecture": "grid", "grid_bits": 6}})").neighbour_grid_bits, 6u);
    EXPECT_EQ(read(R"({"neighbour_select": {"micro_architecture": "all_pairs", "lanes": 3}})").neighbour_grid_bits, 0u);
    EXPECT_FALSE(system::to_json(read("{}")).contains("neighbour_select"));
    EXPECT_EQ(system::to_json(read(R"({"neighbour_select": {"micro_architecture": "grid", "grid_bits": 2}})"))["neighbour_select"],
              nlohmann::ordered_json::parse(R"({"micro_architecture": "grid", "grid_bits": 2})"));
    EXPECT_EQ(system::to_json(read(R"({"neighbour_select": {"lanes": 8}})"))["neighbour_select"],
              nlohmann::ordered_json::parse(R"({"lanes": 8})"));
    const std::pair<const char*, const char*> bad[] = {
        {R"({"neighbour_select": {"micro_architecture": "binning"}})", "neighbour_select.micro_architecture"},
        {R"({"neighbour_select": {"micro_architecture": "grid", "grid_bits": 0}})", "neighbour_select.grid_bits"},
        {R"({"neighbour_select": {"micro_architecture": "grid", "grid_bits": 7}})", "neighbour_select.grid_bits"},
        {R"({"neighbour_select": {"grid_bits": 4}})", "neighbour_select.grid_bits"},
        {R"({"neighbour_select": {"micro_architecture": "grid", "lanes": 2}})", "neighbour_select.lanes"}};
    for (const auto& [text, field] : bad) test::expect_architecture_refused(text, field);
}

namespace {

ArchitectureConfig arch_file(const std::string& name) {
    std::ifstream f(std::string(MRCA_ARCH_DIR) + "/" + name + ".json");
    EXPECT_TRUE(f.good()) << name;
    return system::architecture_from_json(nlohmann::json::parse(f), golden::CordicParams{});
}

void expect_unit(const system::UnitConfig& u, Mapping mapping, const char* uarch, unsigned latency, unsigned ii,
                 const std::string& where) {
    EXPECT_EQ(u.mapping, mapping) << where;
    EXPECT_EQ(u.micro_architecture, uarch) << where;
    EXPECT_EQ(u.latency, latency) << where;
    EXPECT_EQ(u.ii, ii) << where;
}

}  // namespace

// The default architecture and the shipped arch/ files, unit by unit, with
// the cycles typed in (docs/timing.md).
TEST(Architecture, DefaultAndArchFilesGiveTheDocumentedCyclesPerUnit) {
    const ArchitectureConfig d = system::default_architecture(golden::CordicParams{});
    for (const ArchitectureConfig& a : {d, arch_file("thesis_parallel")}) {
        const std::string w = a.name + " ";
        EXPECT_EQ(a.name, "thesis-parallel");
        expect_unit(a.update_unit, Mapping::per_robot, "iterative", 8, 8, w + "update_unit");
        expect_unit(a.collision_unit, Mapping::per_robot, "iterative", 10, 10, w + "collision_unit");
        EXPECT_TRUE(a.collision_unit.count_n_minus_1) << w;
        expect_unit(a.velocity_selector, Mapping::per_robot, "fsm", 2, 2, w + "velocity_selector");
        expect_unit(a.cordic, Mapping::per_robot, "parallel", 18, 1, w + "cordic");
    }
    EXPECT_EQ(d.clock_ns, 10.0);
    EXPECT_EQ(d.scheduler_cycles, 2u);
    EXPECT_EQ(d.controller_cycles, 1u);
    EXPECT_EQ(d.watchdog_cycles, 10000000u);
    EXPECT_EQ(d.neighbour_lanes, 1u);
    // swarm_256: eight distance lanes in its neighbour selection.
    EXPECT_EQ(arch_file("swarm_256").neighbour_lanes, 8u);
    EXPECT_EQ(arch_file("thesis_parallel").neighbour_lanes, 1u);
    // swarm_256_grid: the same pools, the selection as the 16 x 16 grid.
    const ArchitectureConfig g = arch_file("swarm_256_grid");
    EXPECT_EQ(g.neighbour_grid_bits, 4u);
    EXPECT_EQ(g.neighbour_lanes, 1u);
    EXPECT_EQ(g.clock_ns, 5.0);
    EXPECT_EQ(g.collision_unit.count, arch_file("swarm_256").collision_unit.count);
    const ArchitectureConfig s = arch_file("all_shared");
    expect_unit(s.update_unit, Mapping::shared, "iterative", 8, 8, "all-shared update_unit");
    expect_unit(s.collision_unit, Mapping::shared, "iterative", 10, 10, "all-shared collision_unit");
    expect_unit(s.velocity_selector, Mapping::shared, "fsm", 2, 2, "all-shared velocity_selector");
    expect_unit(s.cordic, Mapping::shared, "parallel", 18, 1, "all-shared cordic");
    const ArchitectureConfig p = arch_file("pipelined_shared");
    expect_unit(p.update_unit, Mapping::shared, "pipelined", 4, 1, "pipelined-shared update_unit");
    expect_unit(p.collision_unit, Mapping::shared, "pipelined", 6, 1, "pipelined-shared collision_unit");
    EXPECT_EQ(p.collision_unit.count, 2u);
    expect_unit(p.velocity_selector, Mapping::per_robot, "fsm", 2, 2, "pipelined-shared velocity_selector");
    expect_unit(p.cordic, Mapping::shared, "parallel", 18, 1, "pipelined-shared cordic");
    const ArchitectureConfig w = arch_file("serial_cordic");
    expect_unit(w.update_unit, Mapping::per_robot, "pipelined", 4, 1, "serial-cordic update_unit");
    expect_unit(w.collision_unit, Mapping::per_robot, "pipelined", 6, 1, "serial-cordic collision_unit");
    expect_unit(w.velocity_selector, Mapping::per_robot, "fsm", 2, 2, "serial-cordic velocity_selector");
    expect_unit(w.cordic, Mapping::per_robot, "word_serial", 18, 16, "serial-cordic cordic");
    EXPECT_FALSE(w.overlapped_controller);
    // fast_3: a 3-stage collision unit, four micro-rotations per CORDIC
    // stage (16 / 4 + 2), the overlapped controller schedule.
    const ArchitectureConfig f = arch_file("fast_3");
    expect_unit(f.update_unit, Mapping::per_robot, "pipelined", 4, 1, "fast-3 update_unit");
    expect_unit(f.collision_unit, Mapping::per_robot, "pipelined", 3, 1, "fast-3 collision_unit");
    EXPECT_EQ(f.collision_unit.stages, 3u);
    EXPECT_EQ(system::to_json(f)["collision_unit"]["stages"], 3);
    EXPECT_FALSE(system::to_json(w)["collision_unit"].contains("stages"));
    expect_unit(f.cordic, Mapping::per_robot, "parallel", 6, 1, "fast-3 cordic");
    EXPECT_EQ(f.cordic.rotations_per_stage, 4u);
    EXPECT_TRUE(f.overlapped_controller);
    EXPECT_EQ(system::to_json(f)["controller_schedule"], "overlapped");
    EXPECT_FALSE(system::to_json(d).contains("controller_schedule"));
}

// Two robots 2 m apart driving at each other: the path planner, a collision,
// the selector and a second check in every controller, so every block's
// latency is on the critical path. The cycles are typed in: the Verilated
// accelerator (mrca eval step --impl rtl, or --rtl um,cd,cordic,controller,
// scheduler where the selectors share a CORDIC pool) takes exactly these.
TEST(StepLatency, HeadOnStepTakesTheRtlCyclesInEveryShippedArchitecture) {
    std::vector<RobotState> s(2);
    s[0].x = m(-1);
    s[0].vx = fixed::Q5_11::from_raw(614);
    s[0].tx = m(1);
    s[1].x = m(1);
    s[1].vx = fixed::Q5_11::from_raw(-614);
    s[1].tx = m(-1);
    struct Case {
        const char* arch;
        Policy policy;
        uint64_t cycles;
    };
    const Case cases[] = {
        {"thesis_parallel", Policy::thesis, 97}, {"all_shared", Policy::thesis, 144},
        {"pipelined_shared", Policy::thesis, 79}, {"serial_cordic", Policy::thesis, 77},
        {"thesis_parallel", Policy::rvo, 175},    {"all_shared", Policy::rvo, 204},
        {"pipelined_shared", Policy::rvo, 145},   {"serial_cordic", Policy::rvo, 143},
        // The Verilated top of regress/equiv/accelerator_top_test.py (fast_3 is
        // not among the bridge's control planes: its schedule is overlapped).
        {"fast_3", Policy::thesis, 47},          {"fast_3", Policy::rvo, 71},
    };
    std::vector<std::unique_ptr<TimedSession>> sessions;  // all built before the first step
    for (const Case& c : cases)
        sessions.push_back(std::make_unique<TimedSession>(s.size(), golden::default_params(c.policy), arch_file(c.arch),
                                                          nullptr, std::string(c.arch) + "_" + to_string(c.policy)));
    for (std::size_t k = 0; k < sessions.size(); ++k) {
        const Case& c = cases[k];
        const std::string where = std::string(c.arch) + " " + to_string(c.policy);
        const system::StepOutcome o = sessions[k]->step(s);
        expect_same(golden::accelerator_step(s, golden::default_params(c.policy)), o, where);
        EXPECT_EQ(o.latency_cycles, c.cycles) << where;
    }
}

// Shared target checkers (target_checkers K): the controllers start
// ceil(n / K) cycles later, as rtl/src/scheduler.v's (its equivalence
// model rvo_tc3 checks the RTL against the same formula); the rest of the
// step, commands included, is unchanged.
TEST(StepLatency, SharedTargetCheckersStartTheControllersCeilNOverKCyclesLater) {
    std::vector<RobotState> s(7);
    for (std::size_t i = 0; i < s.size(); ++i) {
        const double y = -1.5 + 0.5 * static_cast<double>(i);
        s[i].x = m(i % 2 ? 1.5 : -1.5);
        s[i].y = m(y);
        s[i].tx = m(i % 2 ? -1.5 : 1.5);
        s[i].ty = m(-y);
    }
    s[6].tx = s[6].x;  // one robot at its target: its flag comes from a shared checker too
    s[6].ty = s[6].y;
    const golden::ControllerParams p = golden::default_params(Policy::rvo);
    const unsigned ks[] = {0, 1, 3, 7, 20};
    std::vector<std::unique_ptr<TimedSession>> sessions;
    for (unsigned k : ks) {
        ArchitectureConfig a = arch_file("all_shared");
        a.target_checkers = k;
        sessions.push_back(std::make_unique<TimedSession>(s.size(), p, a, nullptr, "tc" + std::to_string(k)));
    }
    const golden::StepResult want = golden::accelerator_step(s, p);
    std::vector<uint64_t> cycles;
    for (std::size_t k = 0; k < sessions.size(); ++k) {
        const system::StepOutcome o = sessions[k]->step(s);
        expect_same(want, o, "target_checkers " + std::to_string(ks[k]));
        cycles.push_back(o.latency_cycles);
    }
    EXPECT_EQ(cycles[1], cycles[0] + 7);  // one checker: a robot a cycle
    EXPECT_EQ(cycles[2], cycles[0] + 3);  // groups of 3, 3 and 1
    EXPECT_EQ(cycles[3], cycles[0] + 1);  // one group
    EXPECT_EQ(cycles[4], cycles[0] + 1);  // more checkers than robots: one group
    const golden::CordicParams d;
    auto read = [&d](const char* text) { return system::architecture_from_json(nlohmann::json::parse(text), d); };
    EXPECT_FALSE(system::to_json(read("{}")).contains("target_checkers"));
    EXPECT_EQ(system::to_json(read(R"({"target_checkers": 4})"))["target_checkers"], 4);
    for (const char* bad : {R"({"target_checkers": -1})", R"({"target_checkers": "n"})", R"({"target_checkers": 1025})"})
        test::expect_architecture_refused(bad, "target_checkers");
}

// More units never make a run slower, and a step at most by a hair: greedy
// round-robin arbitration with data-dependent controller chains is list
// scheduling, which has Graham's anomalies; this suite found one (seed 77
// step 25: 3323 cycles with 10 shared collision units, 3250 with 5; 2784 vs
// 2777 before the controller's decisions were registered), so the per-step
// bound is 5 %, and it must stay that rare.
TEST(SharedVsParallel, MoreCollisionUnitsNeverSlowARunAndAStepByAtMostFivePercent) {
    const std::size_t n = 6;
    const golden::ControllerParams p = golden::default_params(Policy::rvo);
    std::vector<std::unique_ptr<TimedSession>> sessions;
    const unsigned counts[] = {1, 2, 3, 5, 10, 30};
    for (unsigned c : counts) {
        ArchitectureConfig a = arch("parallel");
        a.collision_unit.mapping = Mapping::shared;
        a.collision_unit.count = c;
        a.collision_unit.count_n_minus_1 = false;
        a.name = "cd" + std::to_string(c);
        sessions.push_back(std::make_unique<TimedSession>(n, p, a, nullptr, a.name));
    }
    std::vector<uint64_t> total(sessions.size(), 0);
    int slower_steps = 0;
    std::mt19937_64 rng(77);
    for (int k = 0; k < 100; ++k) {
        const std::vector<RobotState> s = random_states(rng, n);
        const golden::StepResult want = golden::accelerator_step(s, p);
        uint64_t previous = 0, first = 0;
        for (std::size_t c = 0; c < sessions.size(); ++c) {
            const system::StepOutcome o = sessions[c]->step(s);
            expect_same(want, o, "cd count " + std::to_string(counts[c]) + " seed 77 step " + std::to_string(k));
            if (c == 0) first = o.latency_cycles;
            EXPECT_LE(o.latency_cycles, first) << counts[c] << " units slower than 1, seed 77 step " << k;
            if (c > 0) {
                EXPECT_LE(o.latency_cycles * 100, previous * 105) << counts[c] << " shared collision units, seed 77 step " << k;
                slower_steps += o.latency_cycles > previous;
            }
            previous = o.latency_cycles;
            total[c] += o.latency_cycles;
        }
    }
    for (std::size_t c = 1; c < total.size(); ++c)
        EXPECT_LE(total[c], total[c - 1]) << counts[c] << " shared collision units made the run slower";
    EXPECT_LE(slower_steps, 5) << "of 500 comparisons";
}

TEST(Robustness, SixtyFourRobotsOnOneUnitOfEachKindNeitherDeadlockNorStarve) {
    const std::size_t n = 64;
    const golden::ControllerParams p = golden::default_params(Policy::rvo);
    TimedSession s(n, p, arch("shared"));
    std::mt19937_64 rng(64);
    for (int k = 0; k < 3; ++k) {
        const std::vector<RobotState> st = random_states(rng, n);
        const system::StepOutcome o = s.step(st);
        expect_same(golden::accelerator_step(st, p), o, "64 robots shared seed 64 step " + std::to_string(k));
    }
    EXPECT_EQ(s.accelerator().control().watchdog_trips(), 0u);
}

TEST(Robustness, StepThatCannotFinishReportsItselfInsteadOfHanging) {
    const golden::ControllerParams p = golden::default_params(Policy::rvo);
    ArchitectureConfig a = arch("shared");
    a.watchdog_cycles = 20;  // far too short for any step
    sc_core::sc_report_handler::set_actions("/mrca", sc_core::SC_WARNING, sc_core::SC_LOG);
    TimedSession s(4, p, a);
    std::mt19937_64 rng(9);
    const system::StepOutcome o = s.step(random_states(rng, 4));
    EXPECT_FALSE(o.ok);
    EXPECT_EQ(s.accelerator().control().watchdog_trips(), 1u);
    EXPECT_FALSE(s.step(random_states(rng, 4)).ok) << "a stuck accelerator refuses later steps";
}

TEST(Trace, PerfettoTraceIsValidJsonWithOneEventPerTransaction) {
    const golden::ControllerParams p = golden::default_params(Policy::rvo);
    system::TraceRecorder trace;
    TimedSession s(5, p, arch("mixed"), &trace);
    std::mt19937_64 rng(3);
    for (int k = 0; k < 20; ++k) ASSERT_TRUE(s.step(random_states(rng, 5)).ok);
    const nlohmann::json t = nlohmann::json::parse(trace.to_json());
    ASSERT_TRUE(t.contains("traceEvents"));
    uint64_t events = 0;
    for (const auto& e : t["traceEvents"]) {
        if (e["ph"] != "X") continue;
        ++events;
        ASSERT_TRUE(e["pid"].is_number_integer());
        ASSERT_TRUE(e["tid"].is_number_integer());
        ASSERT_GE(e["dur"].get<double>(), 0.0);
    }
    const nlohmann::ordered_json r = mrca::system::latency_report(s.accelerator());
    uint64_t transactions = r["steps"].get<uint64_t>();  // the scheduler's
    for (const auto& u : r["units"]) transactions += u["transactions"].get<uint64_t>();
    EXPECT_EQ(events, transactions);
    EXPECT_EQ(events, trace.size());
}

// Perfetto's JSON import draws complete events on one track only when they
// nest; a pipelined, shared unit has several transactions in flight, which
// must therefore sit on separate tracks (one per in-flight slot).
TEST(Trace, EveryTrackNestsSoPerfettoDrawsPipelinedTransactionsRight) {
    const golden::ControllerParams p = golden::default_params(Policy::rvo);
    system::TraceRecorder trace;
    TimedSession s(12, p, arch("mixed"), &trace);
    std::mt19937_64 rng(12);
    for (int k = 0; k < 30; ++k) ASSERT_TRUE(s.step(random_states(rng, 12)).ok);
    const nlohmann::json t = nlohmann::json::parse(trace.to_json());
    std::map<std::pair<int, int>, std::vector<std::pair<int64_t, int64_t>>> tracks;  // (pid, tid) -> [start, end) ps
    std::size_t slot_tracks = 0, events = 0;
    for (const auto& e : t["traceEvents"]) {
        if (e["ph"] == "M" && e["name"] == "thread_name" &&
            e["args"]["name"].get<std::string>().find(" #") != std::string::npos)
            ++slot_tracks;
        if (e["ph"] != "X") continue;
        ++events;
        const int64_t start = std::llround(e["ts"].get<double>() * 1e6);
        const int64_t end = start + std::llround(e["dur"].get<double>() * 1e6);
        tracks[{e["pid"].get<int>(), e["tid"].get<int>()}].emplace_back(start, end);
    }
    EXPECT_EQ(events, trace.size()) << "no transaction lost to the slots";
    EXPECT_GT(slot_tracks, 0u) << "a pipelined shared pool overlaps transactions: slots expected";
    for (auto& [track, spans] : tracks) {
        std::sort(spans.begin(), spans.end(),
                  [](const auto& a, const auto& b) { return a.first != b.first ? a.first < b.first : a.second > b.second; });
        std::vector<int64_t> open;  // ends of the enclosing spans
        for (const auto& [start, end] : spans) {
            while (!open.empty() && open.back() <= start) open.pop_back();
            ASSERT_TRUE(open.empty() || end <= open.back())
                << "track (" << track.first << ", " << track.second << "): [" << start << ", " << end
                << ") overlaps its enclosing span without nesting";
            open.push_back(end);
        }
    }
}
