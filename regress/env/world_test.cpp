// The ODE world: wheel sign convention, motor limit, contact counting,
// determinism. Measured numbers are printed for docs/world.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "env/world/world.hpp"

using namespace mrca::world;

namespace {

constexpr double kPi = 3.14159265358979323846;

double speed(const RobotPose& p) { return std::hypot(p.vx, p.vy); }

// Bit pattern of every pose field, for exact comparison.
std::vector<unsigned char> bits(const RobotPose& p) {
    std::vector<unsigned char> b(sizeof p);
    std::memcpy(b.data(), &p, sizeof p);
    return b;
}

}  // namespace

TEST(World, PositiveWheelSpeedDrivesForward) {
    World w;
    const double heading = 30.0 * kPi / 180.0;
    const int id = w.add_robot(1.0, -2.0, heading);
    w.set_wheel_speeds(id, 5.0, 5.0);
    w.step_for(1.0);
    const RobotPose p = w.pose(id);
    const double along = (p.x - 1.0) * std::cos(heading) + (p.y + 2.0) * std::sin(heading);
    const double across = -(p.x - 1.0) * std::sin(heading) + (p.y + 2.0) * std::cos(heading);
    std::printf("[measured] 5 rad/s for 1 s: %.4f m forward, %.2e m sideways, wheel rates %.3f %.3f\n", along,
                across, w.wheels(id).left_rad_s, w.wheels(id).right_rad_s);
    EXPECT_GT(along, 0.12);  // 5 rad/s * 0.027 m = 0.135 m/s, less the start-up
    EXPECT_LT(along, 0.14);
    EXPECT_LT(std::abs(across), 1e-3);
    EXPECT_NEAR(w.wheels(id).left_rad_s, 5.0, 0.05);
    EXPECT_NEAR(p.heading_rad, heading, 1e-3);
}

TEST(World, FasterRightWheelTurnsCounterClockwise) {
    World w;
    const int id = w.add_robot(0, 0, 0);
    w.set_wheel_speeds(id, -5.0, 5.0);
    w.step_for(0.5);
    const RobotPose p = w.pose(id);
    // Turn in place: omega = 2 * 5 * 0.027 / 0.119 = 2.27 rad/s.
    EXPECT_NEAR(p.omega_rad_s, 2.0 * 5.0 * 0.027 / 0.119, 0.05);
    EXPECT_GT(p.heading_rad, 0.9);
    EXPECT_LT(std::hypot(p.x, p.y), 2e-3);
}

TEST(World, TopSpeedIsLimitedTo0_42) {
    World w;
    const int id = w.add_robot(0, 0, 0);
    // A wheel controller asked for 1 m/s would ask 37 rad/s: the motor clips.
    EXPECT_TRUE(w.set_wheel_speeds(id, 1.0 / 0.027, 1.0 / 0.027));
    double t_reach = -1.0, top = 0.0;
    for (int i = 0; i < 2000; ++i) {
        w.step();
        const double v = speed(w.pose(id));
        top = std::max(top, v);
        if (t_reach < 0 && v >= 0.99 * w.params().robot.top_speed_m_s()) t_reach = w.time();
    }
    std::printf("[measured] top speed %.4f m/s (model %.4f), 99%% of it after %.3f s\n", top,
                w.params().robot.top_speed_m_s(), t_reach);
    EXPECT_LE(top, 0.43);
    EXPECT_GT(top, 0.41);
    EXPECT_GT(t_reach, 0.0);
    EXPECT_LT(t_reach, 0.5);
    EXPECT_EQ(w.wheel_clip_count(), 1u);
    EXPECT_DOUBLE_EQ(w.wheels(id).commanded_left_rad_s, 15.7);
}

TEST(World, WheelCommandsWithinTheLimitAreNotClipped) {
    World w;
    const int id = w.add_robot(0, 0, 0);
    EXPECT_FALSE(w.set_wheel_speeds(id, 15.7, -15.7));
    EXPECT_TRUE(w.set_wheel_speeds(id, -15.8, 0.0));
    EXPECT_TRUE(w.set_wheel_speeds(id, std::nan(""), 0.0));  // NaN stops the wheel, counted
    EXPECT_DOUBLE_EQ(w.wheels(id).commanded_left_rad_s, 0.0);
    EXPECT_EQ(w.wheels(id).clip_count, 2u);
    EXPECT_THROW(w.set_wheel_speeds(1, 0, 0), std::out_of_range);
}

TEST(World, TurnInPlaceAtFullSpeedStaysUprightAndReachesTheModelRate) {
    World w;
    const int id = w.add_robot(0, 0, 0);
    w.set_wheel_speeds(id, -15.7, 15.7);
    double max_tilt = 0.0;
    for (int i = 0; i < 2000; ++i) {
        w.step();
        max_tilt = std::max(max_tilt, w.pose(id).tilt_rad);
    }
    const RobotPose p = w.pose(id);
    std::printf("[measured] turn in place: %.3f rad/s (model %.3f), drift %.2e m, max tilt %.2e rad\n",
                p.omega_rad_s, w.params().robot.max_turn_rate_rad_s(), std::hypot(p.x, p.y), max_tilt);
    EXPECT_NEAR(p.omega_rad_s, w.params().robot.max_turn_rate_rad_s(), 0.1);
    EXPECT_LT(max_tilt, 0.02);
    EXPECT_LT(std::hypot(p.x, p.y), 5e-3);
}

TEST(World, ThesisPivotAboutTheStoppedLeftWheelTurnsLeftAtRTimesOmegaOverTrack) {
    World w;
    const int id = w.add_robot(0, 0, 0);
    w.set_wheel_speeds(id, 0.0, 15.7);
    w.step_for(0.3);
    const RobotPose p = w.pose(id);
    // The stopped left wheel stays put, so the pose point circles it at track/2.
    const double left_x = p.x - 0.0595 * std::sin(p.heading_rad);
    const double left_y = p.y + 0.0595 * std::cos(p.heading_rad);
    std::printf("[measured] pivot: %.3f rad/s (model %.3f), left wheel moved %.2e m\n", p.omega_rad_s,
                0.027 * 15.7 / 0.119, std::hypot(left_x, left_y - 0.0595));
    EXPECT_NEAR(p.omega_rad_s, 0.027 * 15.7 / 0.119, 0.05);
    EXPECT_LT(std::hypot(left_x, left_y - 0.0595), 3e-3);
}

TEST(World, InitialForwardSpeedIsHeldByTheMotors) {
    World w;
    const int id = w.add_robot(0, 0, kPi / 2, 0.3);
    EXPECT_NEAR(speed(w.pose(id)), 0.3, 1e-12);
    w.step_for(0.5);
    const RobotPose p = w.pose(id);
    EXPECT_NEAR(p.vy, 0.3, 0.01);
    EXPECT_NEAR(p.y, 0.15, 0.01);
}

TEST(World, TwoRobotsDrivenIntoEachOtherAreCountedAsContact) {
    World w;
    const int a = w.add_robot(-0.5, 0.0, 0.0);
    const int b = w.add_robot(0.5, 0.0, kPi);
    w.set_wheel_speeds(a, 10.0, 10.0);
    w.set_wheel_speeds(b, 10.0, 10.0);
    w.step_for(3.0);  // they meet after ~1.5 s and keep pushing
    const ContactLog& log = w.contacts();
    ASSERT_EQ(log.event_count(), 1u);
    const ContactEvent& e = log.events[0];
    std::printf("[measured] head-on contact at %.3f s, max depth %.2e m, %llu joints\n", e.start_s, e.max_depth_m,
                static_cast<unsigned long long>(log.robot_contact_joints));
    EXPECT_EQ(e.robot_a, a);
    EXPECT_EQ(e.robot_b, b);
    // Chassis fronts 0.81 m apart closing at 2 x 0.27 m/s: about 1.5 s.
    EXPECT_GT(e.start_s, 1.3);
    EXPECT_LT(e.start_s, 1.7);
    EXPECT_TRUE(e.open);  // still pushing
    EXPECT_GT(log.robot_contact_joints, 0u);
    EXPECT_LT(log.max_depth_m, 0.01);  // rigid enough: pushed, not merged
}

TEST(World, RobotFloorContactIsNotCounted) {
    World w;
    const int a = w.add_robot(0.0, 0.0, 0.0);
    const int b = w.add_robot(0.0, 0.3, 0.0);  // side by side, 0.3 m apart: never touching
    w.set_wheel_speeds(a, 10.0, 8.0);
    w.set_wheel_speeds(b, 10.0, 10.0);
    w.step_for(1.0);
    EXPECT_EQ(w.contacts().event_count(), 0u);
    EXPECT_EQ(w.contacts().robot_contact_joints, 0u);
    EXPECT_GT(w.contacts().floor_contact_joints, 1000u);  // the floor was there all along
}

TEST(World, TargetMarkersDoNotCollide) {
    World w;
    const int id = w.add_robot(0.0, 0.0, 0.0);
    EXPECT_EQ(w.add_marker(0.2, 0.0, id), 0);
    w.set_wheel_speeds(id, 15.7, 15.7);
    w.step_for(1.0);
    EXPECT_GT(w.pose(id).x, 0.35);  // drove straight through it
    EXPECT_EQ(w.contacts().event_count(), 0u);
    ASSERT_EQ(w.markers().size(), 1u);
    EXPECT_EQ(w.markers()[0].robot, id);
}

TEST(World, RobotOffTheTwentyFiveMetreFloorIsReported) {
    World w;
    const int in = w.add_robot(12.4, -12.4, 0.0);
    const int out = w.add_robot(12.6, 0.0, 0.0);
    EXPECT_TRUE(w.on_floor(in));
    EXPECT_FALSE(w.on_floor(out));
}

TEST(World, TimeIsStepsTimesThePhysicsStep) {
    WorldParams p;
    p.step_s = 0.002;
    World w(p);
    w.step_for(0.5);
    EXPECT_EQ(w.steps(), 250u);
    EXPECT_DOUBLE_EQ(w.time(), 0.5);
}

namespace {

// A scripted run with turns and a collision; returns every pose every 10 ms.
std::vector<std::vector<unsigned char>> scripted_run(World* other) {
    World w;
    const int a = w.add_robot(-0.6, 0.05, 0.0);
    const int b = w.add_robot(0.6, -0.05, kPi);
    const int c = w.add_robot(0.0, 1.0, -kPi / 2);
    std::vector<std::vector<unsigned char>> out;
    for (int k = 0; k < 3000; ++k) {
        const double t = k * 0.001;
        w.set_wheel_speeds(a, 12.0 + 0.5 * std::sin(t), 12.0);
        w.set_wheel_speeds(b, 14.0, 13.5 + 0.5 * std::cos(3 * t));
        w.set_wheel_speeds(c, t < 1.5 ? 15.7 : -4.0, 10.0);
        w.step();
        if (other) other->step();  // another world stepping in between must not matter
        if (k % 10 == 0)
            for (int id : {a, b, c}) out.push_back(bits(w.pose(id)));
    }
    EXPECT_GE(w.contacts().event_count(), 1u);  // the run exercises contacts too
    return out;
}

}  // namespace

TEST(World, TrajectoriesAreBitIdenticalAcrossRuns) {
    const auto first = scripted_run(nullptr);
    World busy;
    busy.add_robot(0, 0, 0);
    busy.set_wheel_speeds(0, 3.0, -2.0);
    const auto second = scripted_run(&busy);
    ASSERT_EQ(first.size(), second.size());
    for (std::size_t i = 0; i < first.size(); ++i) ASSERT_EQ(first[i], second[i]) << "sample " << i;
}
