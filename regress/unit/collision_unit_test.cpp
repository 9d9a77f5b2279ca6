// Collision unit: thesis Tables 4.2-4.5, properties of the decision, exact widths.
#include <gtest/gtest.h>

#include <random>

#include "tlm/golden/collision_unit.hpp"

using namespace mrca::golden;
using mrca::fixed::Q10_22;
using mrca::fixed::Q5_11;
using mrca::fixed::Wide;

namespace {
Q5_11 q(int v) { return Q5_11::from_raw(static_cast<int16_t>(v)); }
const Q10_22 kThesisR2 = Q10_22::from_raw(0x318FC);
CollisionUnitParams policy(Policy p) {
    CollisionUnitParams c;
    c.policy = p;
    return c;
}
CollisionUnitIn swapped(const CollisionUnitIn& in) {
    return {in.x2, in.y2, in.vx2, in.vy2, in.x1, in.y1, in.vx1, in.vy1, in.r2};
}
}  // namespace

TEST(CollisionUnit, ThesisTables4_2And4_3CollisionCaseReproducesExactly) {
    const CollisionUnitIn in{q(0x1000), q(0x1000), q(-0x199), q(-0x199), q(0), q(0), q(0x199), q(0x199), kThesisR2};
    const CollisionUnitOut o = collision_unit(in, policy(Policy::thesis));
    EXPECT_EQ(o.r_sq, 0x2000000);
    EXPECT_EQ(o.vab_sq, 0x146B88);
    EXPECT_TRUE(o.dot_sq == Wide{0x28D710000000});
    EXPECT_TRUE(o.lhs == 0);
    EXPECT_TRUE(o.rhs == Wide{0x3F40C699E0});
    EXPECT_TRUE(o.in_cone);
    EXPECT_TRUE(o.collision);
}

TEST(CollisionUnit, ThesisTables4_4And4_5NoCollisionCaseReproducesExactly) {
    const CollisionUnitIn in{q(0xCC), q(0x199), q(0xCC), q(0x333), q(0x400), q(0xCC), q(0xCC), q(0x199), kThesisR2};
    const CollisionUnitOut o = collision_unit(in, policy(Policy::thesis));
    EXPECT_EQ(o.r_sq, 0xAE6B9);
    EXPECT_EQ(o.vab_sq, 0x290A4);
    EXPECT_TRUE(o.dot_sq == Wide{0x1A5123A44});
    EXPECT_TRUE(o.lhs == Wide{0x1A5123A440});
    EXPECT_TRUE(o.rhs == Wide{0x7F201C170});
    EXPECT_FALSE(o.in_cone);
    EXPECT_FALSE(o.overlap);
    EXPECT_FALSE(o.collision);
}

TEST(CollisionUnit, DecisionIsTheSameWhenTheRobotsAreSwapped) {
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> pos(-6000, 6000), vel(-900, 900);
    for (Policy p : {Policy::thesis, Policy::rvo}) {
        for (int n = 0; n < 20000; ++n) {
            const CollisionUnitIn in{q(pos(rng)), q(pos(rng)), q(vel(rng)), q(vel(rng)),
                                     q(pos(rng)), q(pos(rng)), q(vel(rng)), q(vel(rng)), kThesisR2};
            const CollisionUnitOut a = collision_unit(in, policy(p)), b = collision_unit(swapped(in), policy(p));
            ASSERT_EQ(a.collision, b.collision) << to_string(p) << " seed 11 sample " << n;
            ASSERT_EQ(a.r_sq, b.r_sq);
            ASSERT_EQ(a.dot, b.dot);
            ASSERT_TRUE(a.lhs == b.lhs);
        }
    }
}

TEST(CollisionUnit, NoRelativeMotionIsNeverInTheCone) {
    std::mt19937 rng(12);
    std::uniform_int_distribution<int> pos(-32768, 32767), vel(-32768, 32767);
    for (int n = 0; n < 20000; ++n) {
        const int vx = vel(rng), vy = vel(rng);
        const CollisionUnitIn in{q(pos(rng)), q(pos(rng)), q(vx), q(vy), q(pos(rng)), q(pos(rng)), q(vx), q(vy),
                                 Q10_22::from_raw(UINT32_MAX)};
        const CollisionUnitOut o = collision_unit(in, policy(Policy::thesis));
        ASSERT_FALSE(o.in_cone) << "seed 12 sample " << n;
        ASSERT_FALSE(o.approaching);
        ASSERT_FALSE(collision_unit(in, policy(Policy::rvo)).collision) << "rvo: no relative motion, no collision";
    }
}

TEST(CollisionUnit, ApproachingPairCollidesUnderBothPolicies) {
    // Head-on along x, 1 m apart, closing at 0.4 m/s: contact in ~2 s.
    const CollisionUnitIn in{q(0), q(0), q(410), q(0), q(2048), q(0), q(-410), q(0), kThesisR2};
    for (Policy p : {Policy::thesis, Policy::rvo}) {
        const CollisionUnitOut o = collision_unit(in, policy(p));
        EXPECT_TRUE(o.approaching);
        EXPECT_TRUE(o.in_cone);
        EXPECT_TRUE(o.collision) << to_string(p);
    }
}

TEST(CollisionUnit, RecedingPairCollidesOnlyUnderTheThesisPolicy) {
    // Same line, moving apart: the thesis' cone test still fires (its known weakness).
    const CollisionUnitIn in{q(0), q(0), q(-410), q(0), q(2048), q(0), q(410), q(0), kThesisR2};
    const CollisionUnitOut thesis = collision_unit(in, policy(Policy::thesis));
    const CollisionUnitOut rvo = collision_unit(in, policy(Policy::rvo));
    EXPECT_FALSE(thesis.approaching);
    EXPECT_TRUE(thesis.in_cone);
    EXPECT_TRUE(thesis.collision);
    EXPECT_FALSE(rvo.collision);
}

TEST(CollisionUnit, RvoIgnoresApproachBeyondTheHorizon) {
    // 10 m apart, closing at 0.1 m/s: closest approach after 100 s > tau = 4 s.
    const CollisionUnitIn in{q(0), q(0), q(205), q(0), q(20480), q(0), q(0), q(0), kThesisR2};
    CollisionUnitParams p = policy(Policy::rvo);
    const CollisionUnitOut far = collision_unit(in, p);
    EXPECT_TRUE(far.in_cone);
    EXPECT_FALSE(far.within_horizon);
    EXPECT_FALSE(far.collision);
    p.tau = mrca::fixed::Seconds_Q8_8::from_raw(120 * 256);
    EXPECT_TRUE(collision_unit(in, p).collision) << "with a 120 s horizon the same pair collides";
}

TEST(CollisionUnit, OverlappingPairThatSeparatesIsFreeUnderRvo) {
    const CollisionUnitIn in{q(0), q(0), q(-100), q(0), q(300), q(0), q(100), q(0), kThesisR2};
    EXPECT_TRUE(collision_unit(in, policy(Policy::rvo)).overlap);
    EXPECT_FALSE(collision_unit(in, policy(Policy::rvo)).collision);
    EXPECT_TRUE(collision_unit(in, policy(Policy::thesis)).collision);
}

TEST(CollisionUnit, Int16ExtremesCannotOverflowLhsEqualsSquaredCross) {
    // Lagrange's identity: r_sq vab_sq - dot^2 = (a d - b c)^2. Computed another
    // way, it proves the 68-bit datapath exact at every corner of the input space.
    const int corners[] = {-32768, -1, 0, 1, 32767};
    int checked = 0;
    for (int x1 : corners) for (int y1 : corners) for (int vx1 : corners) for (int vy1 : corners)
    for (int x2 : {-32768, 32767}) for (int vy2 : {-32768, 32767}) {
        const CollisionUnitIn in{q(x1), q(y1), q(vx1), q(vy1), q(x2), q(-x2 - 1), q(-vy2 - 1), q(vy2),
                                 Q10_22::from_raw(UINT32_MAX)};
        const CollisionUnitOut o = collision_unit(in);
        const Wide a = Wide{x1} - x2, b = Wide{y1} - (-x2 - 1), c = Wide{vx1} - (-vy2 - 1), d = Wide{vy1} - vy2;
        const Wide cross = a * d - b * c;
        ASSERT_TRUE(o.lhs == cross * cross) << "corner " << checked;
        ASSERT_TRUE(o.lhs >= 0);
        ASSERT_TRUE(o.rhs == Wide{o.vab_sq} * UINT32_MAX);
        ASSERT_EQ(o.r_sq, static_cast<int64_t>(a * a + b * b));
        ++checked;
    }
    EXPECT_EQ(checked, 5 * 5 * 5 * 5 * 2 * 2);
    // The largest possible magnitudes: every difference is +-65535.
    const CollisionUnitOut m = collision_unit({q(32767), q(32767), q(32767), q(-32768), q(-32768), q(-32768),
                                               q(-32768), q(32767), Q10_22::from_raw(UINT32_MAX)});
    EXPECT_EQ(m.r_sq, 2LL * 65535 * 65535);
    EXPECT_EQ(m.dot, 0);
    EXPECT_TRUE(m.lhs == Wide{m.r_sq} * m.vab_sq) << "lhs reaches 2^66 without wrapping";
}
