// The RTL control plane in the timed accelerator (rtl/bridge/rtl_control_plane,
// docs/bridge.md "The control plane"): side by side in one simulation, an
// all-TLM session and one whose scheduler and controllers are the Verilated
// rtl/src/scheduler.v, stepped on the same seeded random states, answer every
// step with the same commands, counters and cycles; the model is clocked only
// during steps (latency + 2 edges each: A .. A + latency and the commands
// handshake) and its AXI4-Stream monitors see no violation.
// MRCA_BRIDGE_SEED replays a seed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <systemc>

#include "regress/common/random_states.hpp"
#include "rtl/bridge/rtl_control_plane.hpp"
#include "rtl/bridge/rtl_swap.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/timed_session.hpp"

namespace mrca {
namespace {

using golden::Policy;

uint64_t seed_or(uint64_t fallback) {
    const char* s = std::getenv("MRCA_BRIDGE_SEED");
    return s != nullptr ? std::strtoull(s, nullptr, 10) : fallback;
}

void same_steps_as_tlm(Policy policy, std::size_t n, const char* arch_name, uint64_t default_seed) {
    const golden::ControllerParams p = golden::default_params(policy);
    system::ArchitectureConfig arch = system::default_architecture(p.cordic);
    if (std::string(arch_name) != "thesis_parallel") {
        arch.name = arch_name;
        arch.collision_unit.mapping = system::Mapping::shared;
        arch.collision_unit.count = 1;
        arch.collision_unit.count_n_minus_1 = false;
    }
    rtl::ImplChoice control;
    control.control_rtl = true;
    rtl::check_rtl_supported(control, arch, p);
    system::TimedSession tlm(n, p, arch, nullptr, "tlm");
    system::TimedSession rtl(n, p, arch, nullptr, "rtl", rtl::rtl_unit_factories(control));
    const auto* plane = dynamic_cast<const rtl::RtlControlPlane*>(&rtl.accelerator().control());
    ASSERT_NE(plane, nullptr);

    const uint64_t seed = seed_or(default_seed);
    std::mt19937_64 rng(seed);
    const sc_core::sc_time period(100, sc_core::SC_US);  // idle time between steps: no edges
    uint64_t edges = 0;
    for (int k = 0; k < 60; ++k) {
        const std::vector<golden::RobotState> s = test::random_states(rng, n);
        const system::StepOutcome a = tlm.step_at(s, period * k), b = rtl.step_at(s, period * k);
        const std::string where = "seed " + std::to_string(seed) + " step " + std::to_string(k);
        ASSERT_TRUE(a.ok && b.ok) << where;
        EXPECT_EQ(a.latency_cycles, b.latency_cycles) << where;
        EXPECT_EQ(a.answered - a.issued, b.answered - b.issued) << where;  // one simulation: b goes after a
        ASSERT_EQ(a.result.commands.size(), b.result.commands.size()) << where;
        for (std::size_t i = 0; i < n; ++i) {
            const golden::RobotCommand &x = a.result.commands[i], &y = b.result.commands[i];
            EXPECT_TRUE(x.vx == y.vx && x.vy == y.vy && x.iterations == y.iterations &&
                        x.free_steps == y.free_steps && x.reached == y.reached && x.avoided == y.avoided &&
                        x.fallback == y.fallback && x.biased == y.biased && x.overflow == y.overflow)
                << where << " robot " << i;
        }
        const golden::StepCounters &u = a.result.counters, &v = b.result.counters;
        EXPECT_TRUE(u.iterations == v.iterations && u.fallbacks == v.fallbacks && u.overflows == v.overflows &&
                    u.reached == v.reached && u.avoided == v.avoided && u.um_ops == v.um_ops &&
                    u.cd_ops == v.cd_ops && u.vs_ops == v.vs_ops && u.cordic_ops == v.cordic_ops)
            << where << ": counters";
        edges += b.latency_cycles + 2;  // edges A .. A + latency, and the commands handshake
    }
    EXPECT_EQ(plane->model_cycles(), edges) << "the model is clocked from each step's edge to its commands "
                                               "handshake, and not between steps";
    EXPECT_EQ(plane->protocol_violations(), 0u);
}

TEST(ControlPlane, RvoEightRobotsSameCommandsCountersAndCyclesAsTlmAndIdleCostsNoEdges) {
    same_steps_as_tlm(Policy::rvo, 8, "thesis_parallel", 81);
}
TEST(ControlPlane, ThesisThreeRobotsSameCommandsCountersAndCyclesAsTlm) {
    same_steps_as_tlm(Policy::thesis, 3, "thesis_parallel", 31);
}
TEST(ControlPlane, OneSharedCollisionUnitStallsTheControllersRequestsAndCyclesStayTlms) {
    // Eight controllers contend for one iterative collision unit: their
    // request channels stall (TREADY low) for many edges.
    same_steps_as_tlm(Policy::rvo, 8, "one_cd", 82);
}

}  // namespace
}  // namespace mrca
