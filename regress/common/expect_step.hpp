// The timed accelerator's step against the golden one, for gtest: every
// command field and every operation counter (shared by the TLM tests).
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/timed_session.hpp"

namespace mrca::test {

inline void expect_same(const golden::StepResult& want, const system::StepOutcome& got, const std::string& where) {
    ASSERT_TRUE(got.ok) << where;
    ASSERT_EQ(got.result.commands.size(), want.commands.size()) << where;
    for (std::size_t i = 0; i < want.commands.size(); ++i) {
        const golden::RobotCommand &a = want.commands[i], &b = got.result.commands[i];
        ASSERT_EQ(a.vx.raw(), b.vx.raw()) << where << " robot " << i;
        ASSERT_EQ(a.vy.raw(), b.vy.raw()) << where << " robot " << i;
        ASSERT_EQ(a.iterations, b.iterations) << where << " robot " << i;
        ASSERT_EQ(a.free_steps, b.free_steps) << where << " robot " << i;
        ASSERT_EQ(a.reached, b.reached) << where << " robot " << i;
        ASSERT_EQ(a.fallback, b.fallback) << where << " robot " << i;
        ASSERT_EQ(a.avoided, b.avoided) << where << " robot " << i;
        ASSERT_EQ(a.biased, b.biased) << where << " robot " << i;
        ASSERT_EQ(a.overflow, b.overflow) << where << " robot " << i;
        ASSERT_EQ(a.made_way, b.made_way) << where << " robot " << i;
    }
    const golden::StepCounters &x = want.counters, &y = got.result.counters;
    ASSERT_EQ(x.um_ops, y.um_ops) << where;
    ASSERT_EQ(x.cd_ops, y.cd_ops) << where;
    ASSERT_EQ(x.vs_ops, y.vs_ops) << where;
    ASSERT_EQ(x.cordic_ops, y.cordic_ops) << where;
    ASSERT_EQ(x.iterations, y.iterations) << where;
    ASSERT_EQ(x.fallbacks, y.fallbacks) << where;
    ASSERT_EQ(x.overflows, y.overflows) << where;
}

}  // namespace mrca::test
