// Velocity selector: the thesis rule and the rvo candidate table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tlm/golden/velocity_selector.hpp"

using namespace mrca::golden;
using mrca::fixed::Fix16_13;
using mrca::fixed::Fix16_14;
using mrca::fixed::Q5_11;

namespace {
Q5_11 q(int v) { return Q5_11::from_raw(static_cast<int16_t>(v)); }
double speed_of(const VelocitySelectorOut& o) { return std::hypot(o.vx.raw(), o.vy.raw()) / 2048.0; }
double degrees_of(const VelocitySelectorOut& o) { return std::atan2(o.vy.raw(), o.vx.raw()) * 180.0 / M_PI; }
}  // namespace

TEST(VelocitySelector, ThesisRuleSlowsByTenthsThenTurnsFortyFiveDegreesAtFullSpeed) {
    // 0.5 m/s at 30 degrees -> 0.4, 0.3, 0.2, then 1.0 at -15 degrees.
    GoldenCordic cordic;
    const VsThesisParams p;
    VelocitySelectorOut v{q(887), q(512), false, true};
    const double want_speed[] = {0.4, 0.3, 0.2, 1.0};
    const double want_deg[] = {30.0, 30.0, 30.0, -15.0};
    for (int k = 0; k < 4; ++k) {
        v = velocity_selector_thesis(v.vx, v.vy, p, cordic);
        EXPECT_NEAR(speed_of(v), want_speed[k], 0.003) << "call " << k + 1;
        EXPECT_NEAR(degrees_of(v), want_deg[k], 0.5) << "call " << k + 1;
        EXPECT_FALSE(v.overflow);
    }
}

TEST(VelocitySelector, ThesisRuleWrapsThePhaseAcrossMinusPi) {
    GoldenCordic cordic;
    // 0.15 m/s at -170 degrees: below the minimum, so reset to 1.0 at -215 = +145 degrees.
    const double a = -170.0 * M_PI / 180.0;
    const VelocitySelectorOut v = velocity_selector_thesis(q(static_cast<int>(std::lround(0.15 * std::cos(a) * 2048))),
                                                           q(static_cast<int>(std::lround(0.15 * std::sin(a) * 2048))),
                                                           VsThesisParams{}, cordic);
    EXPECT_NEAR(speed_of(v), 1.0, 0.003);
    EXPECT_NEAR(degrees_of(v), 145.0, 0.5);
}

TEST(VelocitySelector, InputFasterThanOneMetrePerSecondSaturatesAndRaisesOverflow) {
    GoldenCordic cordic;
    const VelocitySelectorOut v = velocity_selector_thesis(q(4096), q(0), VsThesisParams{}, cordic);
    EXPECT_TRUE(v.overflow);
    EXPECT_NEAR(speed_of(v), 0.9, 0.003) << "saturated to 1.0 m/s, then slowed by 0.1";
}

TEST(VelocitySelector, RvoTableStartsWithThePreferredVelocityAndIsOrderedNearestFirst) {
    const RvoCandidateParams p;  // 4 speeds x 16 headings + stop
    const std::vector<RvoCandidate> t = rvo_candidate_table(p);
    ASSERT_EQ(t.size(), 4u * 16u + 1u);
    EXPECT_EQ(t[0].speed_num, 4);
    EXPECT_EQ(t[0].heading_offset, 0);
    double last = -1.0;
    int stops = 0;
    for (const RvoCandidate& c : t) {
        const double f = c.speed_num / 4.0;
        const double d = f * f + 1.0 - 2.0 * f * std::cos(c.heading_offset / 8192.0);
        EXPECT_GE(d, last - 1e-9) << "table not ordered by distance to the preferred velocity";
        last = d;
        stops += c.speed_num == 0;
    }
    EXPECT_EQ(stops, 1);
}

TEST(VelocitySelector, RvoMirrorCandidatesTryTheRightHandTurnFirst) {
    const std::vector<RvoCandidate> t = rvo_candidate_table(RvoCandidateParams{});
    for (std::size_t k = 1; k + 1 < t.size(); ++k) {
        if (t[k].speed_num == t[k + 1].speed_num && t[k].heading_offset == -t[k + 1].heading_offset &&
            t[k].heading_offset != 0) {
            EXPECT_LT(t[k].heading_offset, 0) << "entry " << k << ": right (clockwise) turn must come first";
        }
    }
    const auto first_turn = std::find_if(t.begin(), t.end(), [](const RvoCandidate& c) { return c.heading_offset != 0; });
    ASSERT_NE(first_turn, t.end());
    EXPECT_LT(first_turn->heading_offset, 0) << "the nearest turning candidate turns right";
}

TEST(VelocitySelector, RvoCandidateScalesSpeedAndTurnsHeading) {
    GoldenCordic cordic;
    VelocitySelectorParams p;
    p.policy = Policy::rvo;
    const std::vector<RvoCandidate>& t = rvo_candidate_rom(p.rvo);
    VelocitySelectorIn in;
    in.speed = Fix16_14::from_raw(6554);              // 0.4 m/s
    in.phase = Fix16_13::from_raw(0);
    for (uint16_t k = 0; k < t.size(); ++k) {
        in.index = k;
        const VelocitySelectorOut o = velocity_selector(in, p, cordic);
        ASSERT_TRUE(o.valid);
        EXPECT_NEAR(speed_of(o), 0.4 * t[k].speed_num / 4.0, 0.002) << "index " << k;
        if (t[k].speed_num > 0) {
            EXPECT_NEAR(std::remainder(degrees_of(o) - t[k].heading_offset / 8192.0 * 180.0 / M_PI, 360.0), 0.0, 0.5);
        }
    }
    in.index = static_cast<uint16_t>(t.size());
    EXPECT_FALSE(velocity_selector(in, p, cordic).valid) << "an index past the table has no candidate";
}

TEST(VelocitySelector, WrapPhaseKeepsResultsWithinPlusMinusPi) {
    EXPECT_EQ(wrap_phase(25736).raw(), 25736);
    EXPECT_EQ(wrap_phase(25737).raw(), 25737 - 51472);
    EXPECT_EQ(wrap_phase(-25737).raw(), -25737 + 51472);
    EXPECT_EQ(wrap_phase(-25736 - 6434).raw(), 25736 - 6434 + 0);
}
