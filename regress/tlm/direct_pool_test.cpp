// The closed form of a private pool (tlm/protocol/direct_pool.hpp) against
// the beat-level 4-phase path it replaces: in every shipped architecture and
// a few made to stress it (units fewer than a batch's beats, an initiation
// interval longer than the latency, no registered decision), both policies,
// the two give the same commands, the same cycles per step, the same unit,
// arbiter and latency report, and the same transaction trace. Each variant
// runs in its own session of one process; the beat-level one steps a fixed
// time later, so its trace is the closed form's shifted by that time.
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

ArchitectureConfig arch_named(const std::string& name) {
    const golden::CordicParams cp;
    if (name == "stress") {
        // Two pipelined collision units for batches of up to N - 1 beats (a
        // unit takes a second beat while its first is in flight), an update
        // unit whose II (5) outlasts its latency (2), no decision register.
        ArchitectureConfig a = system::default_architecture(cp);
        a.name = "stress";
        a.collision_unit.count_n_minus_1 = false;
        a.collision_unit.count = 2;
        a.collision_unit.micro_architecture = "pipelined";
        system::apply_micro_architecture("collision_unit", a.collision_unit, cp);
        a.update_unit.latency = 2;
        a.update_unit.ii = 5;
        a.controller_cycles = 0;
        return a;
    }
    std::ifstream f(std::string(MRCA_ARCH_DIR) + "/" + name + ".json");
    EXPECT_TRUE(f.good()) << name;
    return system::architecture_from_json(nlohmann::json::parse(f), cp);
}

// The report and the trace name instances after their session: drop it.
std::string without(std::string text, const std::string& prefix) {
    for (std::size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at))
        text.erase(at, prefix.size());
    return text;
}

struct TraceEvent {
    int pid, tid;
    int64_t ts_ps, dur_ps;
    int robot;
    bool operator==(const TraceEvent& o) const {
        return std::tie(pid, tid, ts_ps, dur_ps, robot) == std::tie(o.pid, o.tid, o.ts_ps, o.dur_ps, o.robot);
    }
};

// The trace's metadata (names, sort indices) and its events, the events'
// start moved back by `offset_ps`.
std::pair<std::string, std::vector<TraceEvent>> split_trace(const system::TraceRecorder& trace,
                                                            const std::string& session, int64_t offset_ps) {
    const nlohmann::json t = nlohmann::json::parse(without(trace.to_json(), session + "."));
    nlohmann::json meta = nlohmann::json::array();
    std::vector<TraceEvent> events;
    for (const auto& e : t["traceEvents"]) {
        if (e["ph"] != "X") {
            meta.push_back(e);
            continue;
        }
        const auto ps = [](double us) { return static_cast<int64_t>(std::llround(us * 1e6)); };
        events.push_back({e["pid"].get<int>(), e["tid"].get<int>(), ps(e["ts"].get<double>()) - offset_ps,
                          ps(e["dur"].get<double>()), e.contains("args") ? e["args"]["robot"].get<int>() : -1});
    }
    return {meta.dump(), events};
}

class ClosedForm : public ::testing::TestWithParam<std::tuple<std::string, Policy>> {};

}  // namespace

TEST_P(ClosedForm, PrivatePoolsGiveTheBeatLevelCommandsCyclesReportAndTrace) {
    const auto& [name, policy] = GetParam();
    const ArchitectureConfig a = arch_named(name);
    const golden::ControllerParams p = golden::default_params(policy);
    const bool any_private = a.update_unit.mapping == system::Mapping::per_robot ||
                             a.collision_unit.mapping == system::Mapping::per_robot;
    const int steps = 40;
    const sc_core::sc_time period(10, sc_core::SC_MS);  // longer than any of these steps
    // Sessions of one process must all exist before the first step.
    struct Pair {
        std::size_t n;
        std::string dn, bn;
        system::TraceRecorder direct_trace, beat_trace;
        std::unique_ptr<TimedSession> direct, beat;
    };
    std::vector<std::unique_ptr<Pair>> pairs;
    system::UnitFactories beat_level;
    beat_level.beat_level = true;
    for (const std::size_t n : {std::size_t{3}, std::size_t{9}}) {
        auto q = std::make_unique<Pair>();
        q->n = n;
        q->dn = "direct" + std::to_string(n);
        q->bn = "beat" + std::to_string(n);
        q->direct = std::make_unique<TimedSession>(n, p, a, &q->direct_trace, q->dn);
        q->beat = std::make_unique<TimedSession>(n, p, a, &q->beat_trace, q->bn, beat_level);
        pairs.push_back(std::move(q));
    }
    for (auto& q : pairs) {
        const std::size_t n = q->n;
        SCOPED_TRACE(name + " " + golden::to_string(policy) + " N=" + std::to_string(n));
        if (any_private) EXPECT_GT(q->direct->accelerator().direct_channels(), 0u) << "nothing timed in closed form";
        else EXPECT_EQ(q->direct->accelerator().direct_channels(), 0u) << "a shared pool is contested: beat by beat";
        EXPECT_EQ(q->beat->accelerator().direct_channels(), 0u);

        std::mt19937_64 rng(77 + n + 1000 * (policy == Policy::rvo));
        std::vector<std::vector<golden::RobotState>> scenes;
        for (int k = 0; k < steps; ++k) scenes.push_back(test::random_states(rng, n));
        const sc_core::sc_time start = sc_core::sc_time_stamp() + period;
        std::vector<system::StepOutcome> want;
        for (int k = 0; k < steps; ++k) want.push_back(q->beat->step_at(scenes[k], start + period * k));
        const sc_core::sc_time offset = period * steps;
        for (int k = 0; k < steps; ++k) {
            const system::StepOutcome got = q->direct->step_at(scenes[k], start + offset + period * k);
            ASSERT_TRUE(want[k].ok && got.ok) << "step " << k;
            ASSERT_EQ(got.latency_cycles, want[k].latency_cycles) << "step " << k;
            ASSERT_EQ(got.result.commands.size(), want[k].result.commands.size());
            for (std::size_t i = 0; i < n; ++i) {
                ASSERT_EQ(got.result.commands[i].vx.raw(), want[k].result.commands[i].vx.raw()) << k << " " << i;
                ASSERT_EQ(got.result.commands[i].vy.raw(), want[k].result.commands[i].vy.raw()) << k << " " << i;
            }
            ASSERT_EQ(got.result.counters.cd_ops, want[k].result.counters.cd_ops) << "step " << k;
        }
        // Both reports are read at one time, so utilisation and idle cycles compare too.
        EXPECT_EQ(without(system::latency_report(q->direct->accelerator()).dump(), q->dn + "."),
                  without(system::latency_report(q->beat->accelerator()).dump(), q->bn + "."));
        const auto [direct_meta, direct_events] =
            split_trace(q->direct_trace, q->dn, static_cast<int64_t>(offset.value()));
        const auto [beat_meta, beat_events] = split_trace(q->beat_trace, q->bn, 0);
        EXPECT_EQ(direct_meta, beat_meta);
        ASSERT_EQ(direct_events.size(), beat_events.size());
        EXPECT_GT(direct_events.size(), static_cast<std::size_t>(steps) * n);
        EXPECT_TRUE(direct_events == beat_events) << "the traces differ";
    }
}

namespace {
std::string param_name(const ::testing::TestParamInfo<std::tuple<std::string, Policy>>& info) {
    return std::get<0>(info.param) + "_" + golden::to_string(std::get<1>(info.param));
}
}  // namespace

INSTANTIATE_TEST_SUITE_P(Architectures, ClosedForm,
                         ::testing::Combine(::testing::Values("thesis_parallel", "fast_3", "serial_cordic",
                                                              "pipelined_shared", "all_shared", "stress"),
                                            ::testing::Values(Policy::thesis, Policy::rvo)),
                         param_name);
