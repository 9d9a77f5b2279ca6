// One robot in the physics world driven towards a target by the simplest
// outer loop (every 100 ms: velocity = min(0.4 m/s, distance / 1 s) towards
// the target) through each wheel controller, which runs every 1 ms physics
// step. Checks that the pair gets home along a short path; prints the
// numbers docs/world.md quotes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "env/control/smooth_controller.hpp"
#include "env/control/turn_then_drive.hpp"
#include "env/world/world.hpp"

using namespace mrca;
using Eigen::Vector2d;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct DriveResult {
    bool arrived = false;
    double arrival_s = 0.0;
    double path_m = 0.0;
    double straight_m = 0.0;
    uint64_t clipped_commands = 0;
    double ratio() const { return path_m / straight_m; }
};

DriveResult drive(control::WheelController& controller, Vector2d start, double heading, Vector2d target,
                  double max_speed = 0.4) {
    world::World w;
    const int id = w.add_robot(start.x(), start.y(), heading);
    DriveResult r;
    r.straight_m = (target - start).norm();
    Vector2d command = Vector2d::Zero();
    Vector2d last = start;
    for (int k = 0; k < 60000; ++k) {
        world::RobotPose p = w.pose(id);
        const Vector2d here(p.x, p.y);
        if (k % 100 == 0) {  // the 100 ms control period
            const Vector2d to_target = target - here;
            const double d = to_target.norm();
            if (d < 0.05) {
                r.arrived = true;
                r.arrival_s = w.time();
                break;
            }
            command = to_target / d * std::min(max_speed, d);
        }
        const control::WheelCommand c = controller.update(command, p.heading_rad);
        r.clipped_commands += c.clipped;
        w.set_wheel_speeds(id, c.left_rad_s, c.right_rad_s);
        w.step();
        p = w.pose(id);
        r.path_m += (Vector2d(p.x, p.y) - last).norm();
        last = Vector2d(p.x, p.y);
    }
    return r;
}

void report(const char* what, const DriveResult& r, double max_speed = 0.4) {
    // Straight-line time at the cruise speed c plus the slow-down: v = d / 1 s
    // inside c metres takes ln(c / 0.05) s instead of 1 s.
    const double c = std::min(max_speed, world::RobotModel{}.top_speed_m_s());
    const double ideal = (r.straight_m - c) / c + std::log(c / 0.05);
    std::printf("[measured] %s: arrived %d after %.2f s (ideal %.2f s), path %.3f m / %.3f m = %.4f\n", what,
                r.arrived, r.arrival_s, ideal, r.path_m, r.straight_m, r.ratio());
}

}  // namespace

TEST(ClosedLoopDrive, RobotDrivenTowardsTargetWithSmoothControllerArrivesWithPathRatioBelow1_2) {
    control::SmoothController c;
    // Target 5 m away, the robot starting at right angles to it.
    const DriveResult r = drive(c, {-2.0, -1.0}, 0.0, {1.0, 3.0});
    report("smooth, start 53 deg off", r);
    ASSERT_TRUE(r.arrived);
    EXPECT_LT(r.ratio(), 1.2);
    EXPECT_LT(r.arrival_s, 16.0);
}

TEST(ClosedLoopDrive, RobotDrivenTowardsTargetWithTurnThenDriveArrivesWithPathRatioBelow1_2) {
    control::TurnThenDrive c;
    const DriveResult r = drive(c, {-2.0, -1.0}, 0.0, {1.0, 3.0});
    report("turn_then_drive, start 53 deg off", r);
    ASSERT_TRUE(r.arrived);
    EXPECT_LT(r.ratio(), 1.2);
    EXPECT_LT(r.arrival_s, 16.0);
}

TEST(ClosedLoopDrive, TargetBehindTheRobotIsReachedByBothControllers) {
    control::SmoothController smooth;
    control::TurnThenDrive turn;
    const DriveResult a = drive(smooth, {0.0, 0.0}, 0.0, {-3.0, 0.2});
    const DriveResult b = drive(turn, {0.0, 0.0}, 0.0, {-3.0, 0.2});
    report("smooth, target behind", a);
    report("turn_then_drive, target behind", b);
    EXPECT_TRUE(a.arrived);
    EXPECT_TRUE(b.arrived);
    EXPECT_LT(a.ratio(), 1.2);
    EXPECT_LT(b.ratio(), 1.2);
}

TEST(ClosedLoopDrive, OneMetrePerSecondCommandIsClippedAndTheRobotStillArrives) {
    control::SmoothController c;
    const DriveResult r = drive(c, {0.0, 0.0}, kPi / 2, {0.0, 3.0}, 1.0);
    report("smooth, 1 m/s commanded", r, 1.0);
    EXPECT_TRUE(r.arrived);
    EXPECT_GT(r.clipped_commands, 0u);
    // The top speed of 0.42 m/s bounds the arrival time from below.
    EXPECT_GT(r.arrival_s, (3.0 - 0.05) / 0.4239);
}

namespace {

struct TurnResponse {
    int turns_started = 0;      // turn-then-drive: pivots begun after the change
    double overshoot_deg = 0;   // heading beyond the new direction
    double final_error_deg = 0;
    double aligned_s = -1;      // first time within 5 degrees
};

// Cruising at 0.4 m/s along +x, the command turns by `deg` at t = 0 (and stays).
TurnResponse respond(control::WheelController& c, double deg) {
    world::World w;
    const int id = w.add_robot(0, 0, 0, 0.4);
    const double a = deg * kPi / 180;
    const Vector2d v(0.4 * std::cos(a), 0.4 * std::sin(a));
    TurnResponse r;
    auto* ttd = dynamic_cast<control::TurnThenDrive*>(&c);
    bool was_turning = false;
    for (int k = 1; k <= 3000; ++k) {
        world::RobotPose p = w.pose(id);
        const control::WheelCommand wc = c.update(v, p.heading_rad);
        if (ttd && ttd->turning() && !was_turning) ++r.turns_started;
        if (ttd) was_turning = ttd->turning();
        w.set_wheel_speeds(id, wc.left_rad_s, wc.right_rad_s);
        w.step();
        p = w.pose(id);
        const double e = control::wrap_angle(p.heading_rad - a) * 180 / kPi;
        r.overshoot_deg = std::max(r.overshoot_deg, e);
        r.final_error_deg = e;
        if (r.aligned_s < 0 && std::abs(e) < 5) r.aligned_s = w.time();
    }
    return r;
}

}  // namespace

TEST(ClosedLoopDrive, TurnThenDriveSettlesAfterOneTurnWithoutWobbling) {
    for (double deg : {20.0, 90.0, -135.0}) {
        control::TurnThenDrive c;
        const TurnResponse r = respond(c, deg);
        std::printf("[measured] turn_then_drive, %g deg change: %d turn(s), aligned after %.3f s, final error %.2f deg\n",
                    deg, r.turns_started, r.aligned_s, r.final_error_deg);
        EXPECT_EQ(r.turns_started, 1) << deg;
        EXPECT_LT(std::abs(r.final_error_deg), 1.0) << deg;
    }
}

TEST(ClosedLoopDrive, SmoothControllerFollowsACommandChangeWithoutOvershoot) {
    for (double deg : {20.0, 90.0}) {
        control::SmoothController c;
        const TurnResponse r = respond(c, deg);
        std::printf("[measured] smooth, %g deg change: aligned after %.3f s, overshoot %.2f deg\n", deg, r.aligned_s,
                    r.overshoot_deg);
        EXPECT_LT(r.overshoot_deg, 0.5) << deg;
        EXPECT_LT(r.aligned_s, 1.0) << deg;
        EXPECT_LT(std::abs(r.final_error_deg), 0.5) << deg;
    }
}
