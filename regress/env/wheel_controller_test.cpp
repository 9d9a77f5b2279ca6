// The wheel controllers as functions: limits, flags, directions (no physics).
#include <gtest/gtest.h>

#include <cmath>

#include "env/control/smooth_controller.hpp"
#include "env/control/turn_then_drive.hpp"

using namespace mrca::control;
using Eigen::Vector2d;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLimit = 15.7;

void expect_within_limit(const WheelCommand& c) {
    EXPECT_LE(std::abs(c.left_rad_s), kLimit);
    EXPECT_LE(std::abs(c.right_rad_s), kLimit);
}

}  // namespace

TEST(WrapAngle, MapsIntoMinusPiExclusiveToPiInclusive) {
    EXPECT_DOUBLE_EQ(wrap_angle(3 * kPi), kPi);
    EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
    EXPECT_NEAR(wrap_angle(2 * kPi + 0.25), 0.25, 1e-12);
    EXPECT_NEAR(wrap_angle(-2 * kPi - 0.25), -0.25, 1e-12);
}

TEST(DiffDrive, FastTurnScalesBothWheelsByOneFactorKeepingTheTurnRadius) {
    DiffDrive d{mrca::world::RobotModel{}};
    const WheelCommand c = d.wheels(0.4, 4.0);  // right wheel would need 23.6 rad/s
    EXPECT_TRUE(c.scaled);
    EXPECT_DOUBLE_EQ(c.right_rad_s, kLimit);
    const double unscaled_ratio = (0.4 - 0.0595 * 4.0) / (0.4 + 0.0595 * 4.0);
    EXPECT_NEAR(c.left_rad_s / c.right_rad_s, unscaled_ratio, 1e-12);
}

TEST(SmoothController, ZeroCommandGivesZeroWheelSpeeds) {
    SmoothController s;
    const WheelCommand c = s.update(Vector2d::Zero(), 1.0);
    EXPECT_EQ(c.left_rad_s, 0.0);
    EXPECT_EQ(c.right_rad_s, 0.0);
    EXPECT_FALSE(c.clipped);
    // Below the 1 mm/s dead band too (a Q5.11 LSB is 0.49 mm/s), and NaN.
    EXPECT_EQ(s.update(Vector2d(0.0009, 0.0), 2.0).right_rad_s, 0.0);
    EXPECT_EQ(s.update(Vector2d(std::nan(""), 0.0), 0.0).left_rad_s, 0.0);
}

TEST(SmoothController, AlignedCommandDrivesBothWheelsAtSpeedOverRadius) {
    SmoothController s;
    const WheelCommand c = s.update(Vector2d(0.0, 0.2), kPi / 2);
    EXPECT_NEAR(c.left_rad_s, 0.2 / 0.027, 1e-9);
    EXPECT_NEAR(c.right_rad_s, 0.2 / 0.027, 1e-9);
    EXPECT_FALSE(c.clipped);
}

TEST(SmoothController, CommandAboveTopSpeedIsClippedAndReported) {
    SmoothController s;
    const WheelCommand c = s.update(Vector2d(1.0, 0.0), 0.0);
    EXPECT_TRUE(c.clipped);
    EXPECT_DOUBLE_EQ(c.left_rad_s, kLimit);
    EXPECT_DOUBLE_EQ(c.right_rad_s, kLimit);
}

TEST(SmoothController, CommandBehindTurnsInPlaceNeverReverses) {
    SmoothController s;
    const WheelCommand c = s.update(Vector2d(-0.3, 0.01), 0.0);  // behind, slightly left
    EXPECT_NEAR(c.left_rad_s, -c.right_rad_s, 1e-12);            // no forward component
    EXPECT_GT(c.right_rad_s, 0.0);                               // turning left (shorter way)
    expect_within_limit(c);
}

TEST(SmoothController, WheelSpeedsStayWithinTheLimitForAnyCommand) {
    SmoothController s;
    for (int i = 0; i < 72; ++i) {
        for (double v : {0.05, 0.42, 1.0, 5.0}) {
            const double a = i * kPi / 36;
            expect_within_limit(s.update(Vector2d(v * std::cos(a), v * std::sin(a)), 0.3));
        }
    }
}

TEST(TurnThenDrive, LargeErrorPivotsAboutTheInnerWheelAtFullSpeed) {
    TurnThenDrive t;
    const WheelCommand left = t.update(Vector2d(0.0, 0.3), 0.0);  // 90 degrees to the left
    EXPECT_TRUE(t.turning());
    EXPECT_EQ(left.left_rad_s, 0.0);
    EXPECT_DOUBLE_EQ(left.right_rad_s, kLimit);
    t.reset();
    const WheelCommand right = t.update(Vector2d(0.0, -0.3), 0.0);
    EXPECT_DOUBLE_EQ(right.left_rad_s, kLimit);
    EXPECT_EQ(right.right_rad_s, 0.0);
}

TEST(TurnThenDrive, SmallErrorDrivesStraightAtSpeedOverRadius) {
    TurnThenDrive t;
    const WheelCommand c = t.update(Vector2d(std::cos(0.05), std::sin(0.05)) * 0.3, 0.0);  // 2.9 degrees
    EXPECT_FALSE(t.turning());
    EXPECT_NEAR(c.left_rad_s, 0.3 / 0.027, 1e-9);
    EXPECT_EQ(c.left_rad_s, c.right_rad_s);
}

TEST(TurnThenDrive, TurnContinuesUntilAlignedWithinHalfADegree) {
    TurnThenDrive t;
    t.update(Vector2d(0.0, 0.3), 0.0);
    t.update(Vector2d(0.0, 0.3), kPi / 2 - 0.05);  // 2.9 degrees left: still turning
    EXPECT_TRUE(t.turning());
    const WheelCommand c = t.update(Vector2d(0.0, 0.3), kPi / 2 - 0.005);
    EXPECT_FALSE(t.turning());
    EXPECT_EQ(c.left_rad_s, c.right_rad_s);
}

TEST(TurnThenDrive, OuterWheelSlowsSoOneUpdatePeriodDoesNotOvershoot) {
    TurnThenDriveParams p;
    p.update_period_s = 0.1;  // called only once per control period
    TurnThenDrive t({}, p);
    const double error = 0.2;  // rad, to the left
    const WheelCommand c = t.update(Vector2d(std::cos(error), std::sin(error)) * 0.3, 0.0);
    // Chassis turns at w r / track: w = error * track / (r * period).
    EXPECT_NEAR(c.right_rad_s, error * 0.119 / (0.027 * 0.1), 1e-9);
}

TEST(WheelControllerFactory, NamesRoundTripAndUnknownNameIsAnError) {
    for (const std::string& n : wheel_controller_names()) EXPECT_EQ(to_string(parse_wheel_controller(n)), n);
    EXPECT_THROW(parse_wheel_controller("fast"), std::invalid_argument);
    EXPECT_EQ(make_wheel_controller(WheelControllerKind::turn_then_drive)->kind(), WheelControllerKind::turn_then_drive);
}
