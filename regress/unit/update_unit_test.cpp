// Update unit: thesis Table 4.1, linearity, saturation.
#include <gtest/gtest.h>

#include <random>

#include "tlm/golden/update_unit.hpp"

using namespace mrca::golden;
using mrca::fixed::Q5_11;

namespace {
Q5_11 q(int v) { return Q5_11::from_raw(static_cast<int16_t>(v)); }
}  // namespace

TEST(UpdateUnit, ThesisTable4_1ReproducesExactly) {
    const UpdateUnitOut o = update_unit({q(0x1000), q(0x1800), q(0x333), q(0x333), q(0x14), q(0x14), 1});
    EXPECT_EQ(o.xnew.raw(), 0x133D);
    EXPECT_EQ(o.ynew.raw(), 0x1B3D);
    EXPECT_EQ(o.vxnew.raw(), 0x347);
    EXPECT_EQ(o.vynew.raw(), 0x347);
    EXPECT_FALSE(o.overflow);
}

TEST(UpdateUnit, ZeroAccelerationIsLinearInT) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> pos(-8000, 8000), vel(-400, 400);
    for (int n = 0; n < 2000; ++n) {
        const int x = pos(rng), y = pos(rng), vx = vel(rng), vy = vel(rng);
        for (uint16_t t = 0; t <= 8; ++t) {
            const UpdateUnitOut o = update_unit({q(x), q(y), q(vx), q(vy), q(0), q(0), t});
            ASSERT_EQ(o.xnew.raw(), x + vx * t) << "seed 7 sample " << n << " t " << t;
            ASSERT_EQ(o.ynew.raw(), y + vy * t);
            ASSERT_EQ(o.vxnew.raw(), vx);
            ASSERT_FALSE(o.overflow);
        }
    }
}

TEST(UpdateUnit, FractionalTimeScalesTheProduct) {
    // t = 0.5 s with one fractional bit: x' = x + v/2 + (a/2 >> 1)/2.
    UpdateUnitParams p;
    p.t_frac_bits = 1;
    const UpdateUnitOut o = update_unit({q(1000), q(0), q(400), q(0), q(80), q(0), 1}, p);
    EXPECT_EQ(o.vxnew.raw(), 400 + 40);
    EXPECT_EQ(o.xnew.raw(), 1000 + 200 + 10);
}

TEST(UpdateUnit, NegativeHalfAccelerationShiftsArithmetically) {
    // a t = -3 -> (a t) >> 1 = -2 (floor), not -1.
    const UpdateUnitOut o = update_unit({q(0), q(0), q(0), q(0), q(-3), q(0), 1});
    EXPECT_EQ(o.xnew.raw(), -2);
    EXPECT_EQ(o.vxnew.raw(), -3);
}

TEST(UpdateUnit, ResultsSaturateAtInt16EdgesAndRaiseOverflow) {
    const UpdateUnitOut hi = update_unit({q(32767), q(-32768), q(32767), q(-32768), q(32767), q(-32768), 1});
    EXPECT_EQ(hi.xnew.raw(), 32767);
    EXPECT_EQ(hi.ynew.raw(), -32768);
    EXPECT_EQ(hi.vxnew.raw(), 32767);
    EXPECT_EQ(hi.vynew.raw(), -32768);
    EXPECT_TRUE(hi.overflow);
    const UpdateUnitOut big_t = update_unit({q(0), q(0), q(100), q(0), q(0), q(0), 65535});
    EXPECT_EQ(big_t.xnew.raw(), 32767) << "v t = 6553500 must saturate, not wrap";
    EXPECT_TRUE(big_t.overflow);
    const UpdateUnitOut edge = update_unit({q(32767), q(-32768), q(0), q(0), q(0), q(0), 1});
    EXPECT_FALSE(edge.overflow) << "the extremes themselves are representable";
}
