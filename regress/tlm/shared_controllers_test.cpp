// Shared controllers (the architecture's "controllers" C, states in the
// scheduler's state memory, read in state_read_cycles): C controllers serving
// N robots give the golden commands and unit operations for every C; one per
// robot with an instant memory times exactly as the wired states (same
// cycles, same trace events); each read burst costs exactly
// state_read_cycles, each next_free grant an edge; the architecture file
// refuses what cannot be built.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

#include "regress/common/expect_refused.hpp"
#include "regress/common/expect_step.hpp"
#include "regress/common/random_states.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/accelerator_report.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/timed_session.hpp"
#include "tlm/system/trace_recorder.hpp"

using namespace mrca;
using golden::Policy;
using system::ArchitectureConfig;
using system::TimedSession;

namespace {

ArchitectureConfig arch_file(const std::string& name) {
    std::ifstream f(std::string(MRCA_ARCH_DIR) + "/" + name + ".json");
    EXPECT_TRUE(f.good()) << name;
    return system::architecture_from_json(nlohmann::json::parse(f), golden::CordicParams{});
}

ArchitectureConfig with_controllers(ArchitectureConfig a, unsigned c, unsigned read_cycles, bool next_free = false) {
    a.controllers = c;
    a.state_read_cycles = read_cycles;
    a.dispatch_next_free = next_free;
    return a;
}

// The golden datapath, counting the pair-check batches (each one a read
// burst of the other robots' words for a shared controller).
class CountingDatapath final : public golden::Datapath {
  public:
    explicit CountingDatapath(const golden::ControllerParams& p) : inner_(p) {}
    void update_units(const golden::UpdateUnitIn* in, golden::UpdateUnitOut* out, std::size_t n) override {
        inner_.update_units(in, out, n);
    }
    void collision_units(const golden::CollisionUnitIn* in, golden::CollisionUnitOut* out, std::size_t n) override {
        ++cd_batches;
        inner_.collision_units(in, out, n);
    }
    void velocity_selectors(const golden::VelocitySelectorIn* in, golden::VelocitySelectorOut* out,
                            std::size_t n) override {
        inner_.velocity_selectors(in, out, n);
    }
    golden::CordicTranslateOut translate(fixed::Fix16_14 x, fixed::Fix16_14 y) override {
        return inner_.translate(x, y);
    }
    golden::CordicRotateOut rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase) override {
        return inner_.rotate(x, y, phase);
    }
    uint64_t cd_batches = 0;

  private:
    golden::GoldenDatapath inner_;
};

// The trace's events (pid, tid, start, duration, robot): the instance
// names differ ("r0_" against "c0_"), the events must not.
std::vector<std::tuple<int, int, double, double, int>> events(const system::TraceRecorder& trace) {
    std::vector<std::tuple<int, int, double, double, int>> out;
    for (const auto& e : nlohmann::json::parse(trace.to_json())["traceEvents"]) {
        if (e["ph"] != "X") continue;
        out.emplace_back(e["pid"].get<int>(), e["tid"].get<int>(), e["ts"].get<double>(), e["dur"].get<double>(),
                         e.contains("args") ? e["args"]["robot"].get<int>() : -1);
    }
    return out;
}

// swarm_256 runs with selection (4 nearest within 2 m): the controllers check
// the lists they read from the state memory.
golden::ControllerParams params_for(const std::string& arch, Policy policy) {
    golden::ControllerParams p = golden::default_params(policy);
    if (arch == "swarm_256") {
        p.nbr.max_neighbours = 4;
        p.nbr.limit_radius = true;
        p.nbr.radius = test::metres(2.0);
    }
    return p;
}

class SharedControllers : public ::testing::TestWithParam<std::tuple<std::string, Policy>> {};

}  // namespace

TEST_P(SharedControllers, EveryControllerCountGivesTheGoldenCommandsAndUnitOperations) {
    const auto& [name, policy] = GetParam();
    const golden::ControllerParams p = params_for(name, policy);
    const std::size_t n = 9;
    struct Variant {
        unsigned c, l;
        bool next_free;
    };
    // One controller for all, uneven shares (9 = 3 + 2 + 2 + 2), more than
    // robots; both dispatches.
    const std::vector<Variant> variants = {{1, 1, false}, {2, 0, false}, {4, 3, false}, {9, 1, false},
                                           {20, 2, false}, {1, 0, true},  {4, 1, true}};
    std::vector<std::unique_ptr<TimedSession>> sessions;
    for (const Variant& v : variants)
        sessions.push_back(std::make_unique<TimedSession>(
            n, p, with_controllers(arch_file(name), v.c, v.l, v.next_free), nullptr,
            "c" + std::to_string(v.c) + "l" + std::to_string(v.l) + (v.next_free ? "f" : "")));
    std::mt19937_64 rng(31 + (policy == Policy::rvo));
    for (int k = 0; k < 12; ++k) {
        const std::vector<golden::RobotState> s = test::random_states(rng, n);
        const golden::StepResult want = golden::accelerator_step(s, p);
        for (std::size_t v = 0; v < variants.size(); ++v)
            test::expect_same(want, sessions[v]->step(s),
                          name + " controllers " + std::to_string(variants[v].c) +
                              (variants[v].next_free ? " next_free" : "") + " step " + std::to_string(k));
    }
    // Private pools are the controllers' own: as many as controllers (at most one per robot).
    if (arch_file(name).update_unit.mapping == system::Mapping::per_robot) {
        EXPECT_EQ(sessions[0]->accelerator().control().controllers(), 1u);
        EXPECT_EQ(sessions[2]->accelerator().control().controllers(), 4u);
        EXPECT_EQ(sessions[4]->accelerator().control().controllers(), n);
        EXPECT_EQ(sessions[2]->accelerator().pools().front().kind, std::string("update_unit"));
        std::size_t um_pools = 0;
        for (const system::UnitPool& pool : sessions[2]->accelerator().pools())
            um_pools += std::string(pool.kind) == "update_unit";
        EXPECT_EQ(um_pools, 4u);
    }
}

TEST_P(SharedControllers, OnePerRobotWithAnInstantMemoryTimesAsTheWiredStates) {
    const auto& [name, policy] = GetParam();
    const golden::ControllerParams p = params_for(name, policy);
    const std::size_t n = 7;
    system::TraceRecorder wired_trace, memory_trace;
    TimedSession wired(n, p, arch_file(name), &wired_trace, "wired");
    TimedSession memory(n, p, with_controllers(arch_file(name), static_cast<unsigned>(n), 0), &memory_trace, "memory");
    std::mt19937_64 rng(5 + (policy == Policy::rvo));
    const sc_core::sc_time period(10, sc_core::SC_MS);
    for (int k = 0; k < 15; ++k) {
        const std::vector<golden::RobotState> s = test::random_states(rng, n);
        const system::StepOutcome a = wired.step_at(s, period * (k + 1));
        const system::StepOutcome b = memory.step_at(s, period * (k + 1));
        ASSERT_TRUE(a.ok && b.ok);
        EXPECT_EQ(a.latency_cycles, b.latency_cycles) << name << " step " << k;
    }
    EXPECT_EQ(events(wired_trace), events(memory_trace));
}

// With one controller and private units nothing overlaps, so each read
// burst adds state_read_cycles: one for the prediction batch, one per
// robot, one per pair-check batch (counted on the golden datapath).
TEST_P(SharedControllers, EachReadBurstCostsStateReadCyclesOnOneController) {
    const auto& [name, policy] = GetParam();
    const golden::ControllerParams p = params_for(name, policy);
    const std::size_t n = 6;
    const unsigned reads[] = {0, 1, 4};
    std::vector<std::unique_ptr<TimedSession>> sessions;
    for (unsigned l : reads)
        sessions.push_back(
            std::make_unique<TimedSession>(n, p, with_controllers(arch_file(name), 1, l), nullptr, "l" + std::to_string(l)));
    std::mt19937_64 rng(11 + (policy == Policy::rvo));
    for (int k = 0; k < 10; ++k) {
        const std::vector<golden::RobotState> s = test::random_states(rng, n);
        CountingDatapath dp(p);
        golden::accelerator_step(s, p, dp);
        const uint64_t bursts = 1 + n + dp.cd_batches;
        std::vector<uint64_t> cycles;
        for (auto& session : sessions) cycles.push_back(session->step(s).latency_cycles);
        for (std::size_t v = 1; v < sessions.size(); ++v)
            EXPECT_EQ(cycles[v], cycles[0] + reads[v] * bursts) << name << " step " << k << " read " << reads[v];
    }
}

// next_free dispatch on one controller: each robot, and the final "none
// left", is granted an edge after the controller asks, so the step takes
// n + 1 cycles more than the interleaved one (the same robots, in order).
TEST_P(SharedControllers, NextFreeGrantsCostAnEdgeEachOnOneController) {
    const auto& [name, policy] = GetParam();
    const golden::ControllerParams p = params_for(name, policy);
    const std::size_t n = 6;
    TimedSession interleaved(n, p, with_controllers(arch_file(name), 1, 1), nullptr, "interleaved");
    TimedSession next_free(n, p, with_controllers(arch_file(name), 1, 1, true), nullptr, "next_free");
    std::mt19937_64 rng(13 + (policy == Policy::rvo));
    for (int k = 0; k < 10; ++k) {
        const std::vector<golden::RobotState> s = test::random_states(rng, n);
        const system::StepOutcome a = interleaved.step(s), b = next_free.step(s);
        ASSERT_TRUE(a.ok && b.ok);
        EXPECT_EQ(b.latency_cycles, a.latency_cycles + n + 1) << name << " step " << k;
    }
}

namespace {
std::string param_name(const ::testing::TestParamInfo<std::tuple<std::string, Policy>>& info) {
    return std::get<0>(info.param) + "_" + golden::to_string(std::get<1>(info.param));
}
}  // namespace

// Private pools (per controller), shared pools (every controller a client)
// and selection of neighbours (swarm_256: the controllers check their lists).
INSTANTIATE_TEST_SUITE_P(Architectures, SharedControllers,
                         ::testing::Combine(::testing::Values("thesis_parallel", "all_shared", "swarm_256"),
                                            ::testing::Values(Policy::thesis, Policy::rvo)),
                         param_name);

// The latency report's "controllers" (shared controllers only): every
// robot-step is run by one controller, interleaved shares are the r mod C
// counts, and a controller is busy for at most the steps' cycles.
TEST(SharedControllersReport, CountsEachControllersRobotsAndBusyCycles) {
    const golden::ControllerParams p = golden::default_params(Policy::rvo);
    const std::size_t n = 8;
    const int steps = 6;
    TimedSession wired(n, p, arch_file("all_shared"), nullptr, "wired");
    TimedSession interleaved(n, p, with_controllers(arch_file("all_shared"), 3, 1), nullptr, "interleaved");
    TimedSession next_free(n, p, with_controllers(arch_file("all_shared"), 3, 1, true), nullptr, "next_free");
    std::mt19937_64 rng(17);
    uint64_t cycles[2] = {0, 0};
    for (int k = 0; k < steps; ++k) {
        const std::vector<golden::RobotState> s = test::random_states(rng, n);
        ASSERT_TRUE(wired.step(s).ok);
        cycles[0] += interleaved.step(s).latency_cycles;
        cycles[1] += next_free.step(s).latency_cycles;
    }
    EXPECT_FALSE(system::latency_report(wired.accelerator()).contains("controllers"));
    const nlohmann::ordered_json a = system::latency_report(interleaved.accelerator())["controllers"];
    ASSERT_EQ(a.size(), 3u);
    const uint64_t shares[] = {3, 3, 2};  // robots 0 3 6 / 1 4 7 / 2 5
    for (std::size_t c = 0; c < 3; ++c) {
        EXPECT_EQ(a[c]["robots"], shares[c] * steps) << c;
        EXPECT_GT(a[c]["busy_cycles"].get<uint64_t>(), 0u) << c;
        EXPECT_LE(a[c]["busy_cycles"].get<uint64_t>(), cycles[0]) << c;
    }
    uint64_t total = 0;
    const nlohmann::ordered_json report = system::latency_report(next_free.accelerator());
    for (const auto& c : report["controllers"]) {
        total += c["robots"].get<uint64_t>();
        EXPECT_LE(c["busy_cycles"].get<uint64_t>(), cycles[1]);
    }
    EXPECT_EQ(total, n * steps);
}

TEST(SharedControllersFile, ReadsWritesAndRefusesWhatCannotBeBuilt) {
    const golden::CordicParams d;
    auto read = [&d](const char* text) { return system::architecture_from_json(nlohmann::json::parse(text), d); };
    EXPECT_FALSE(system::to_json(read("{}")).contains("controllers"));
    const ArchitectureConfig a = read(R"({"controllers": 16})");
    EXPECT_EQ(a.controllers, 16u);
    EXPECT_EQ(a.state_read_cycles, 1u);  // a registered block RAM
    EXPECT_EQ(a.controller_count(256), 16u);
    EXPECT_EQ(a.controller_count(5), 5u);  // at most one per robot
    const ArchitectureConfig b = read(R"({"controllers": 4, "state_read_cycles": 2})");
    EXPECT_EQ(system::to_json(b)["controllers"], 4);
    EXPECT_EQ(system::to_json(b)["state_read_cycles"], 2);
    EXPECT_EQ(system::architecture_from_json(nlohmann::json::parse(system::to_json(b).dump()), d).state_read_cycles, 2u);
    EXPECT_FALSE(system::to_json(b).contains("controller_dispatch"));
    const ArchitectureConfig f = read(R"({"controllers": 4, "controller_dispatch": "next_free"})");
    EXPECT_TRUE(f.dispatch_next_free);
    EXPECT_EQ(system::to_json(f)["controller_dispatch"], "next_free");
    const std::pair<const char*, const char*> bad[] = {
        {R"({"controllers": -1})", "controllers"},
        {R"({"controllers": 1025})", "controllers"},
        {R"({"controllers": "n"})", "controllers"},
        {R"({"state_read_cycles": 1})", "state_read_cycles"},  // no memory without shared controllers
        {R"({"controllers": 2, "state_read_cycles": 65})", "state_read_cycles"},
        {R"({"controllers": 2, "controller_schedule": "overlapped"})", "controller_schedule"},
        {R"({"controller_dispatch": "next_free"})", "controller_dispatch"},
        {R"({"controllers": 2, "controller_dispatch": "greedy"})", "controller_dispatch"},
    };
    for (const auto& [text, field] : bad) test::expect_architecture_refused(text, field);
}
