// The kinematic world (env/world/kinematic_world.hpp) and the pair list the
// closed loop and the discs use (env/world/pair_list.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <random>
#include <utility>
#include <vector>

#include "env/world/kinematic_world.hpp"
#include "env/world/pair_list.hpp"
#include "env/world/physics.hpp"

namespace mrca::world {
namespace {

TEST(KinematicWorld, DiscMovesExactlyAtItsCommandUntilTheNextOne) {
    KinematicWorld w(0.001);
    const int id = w.add_robot(0.0, 0.0, 0.0, 0.0);
    w.drive(id, 0.3, -0.1);
    for (int k = 0; k < 100; ++k) {
        w.step();
        if (k < 99) w.drive(id, 0.3, -0.1);  // the loop repeats the command every step
    }
    EXPECT_NEAR(w.pose(id).x, 0.03, 1e-12);
    EXPECT_NEAR(w.pose(id).y, -0.01, 1e-12);
    // Without a new command the last one holds.
    w.step();
    EXPECT_NEAR(w.pose(id).x, 0.0303, 1e-12);
    EXPECT_DOUBLE_EQ(w.pose(id).vx, 0.3);
    EXPECT_NEAR(w.pose(id).heading_rad, std::atan2(-0.1, 0.3), 1e-15);
    EXPECT_EQ(w.steps(), 101u);
    EXPECT_DOUBLE_EQ(w.time(), 0.101);
}

TEST(KinematicWorld, CommandFasterThanTheRobotIsClippedToTopSpeedKeepingDirection) {
    KinematicWorld w(0.001);
    const int id = w.add_robot(0.0, 0.0, 0.0, 0.0);
    const DriveResult r = w.drive(id, 3.0, 4.0);
    EXPECT_TRUE(r.clipped);
    EXPECT_FALSE(r.motor_clip);
    const RobotPose p = w.pose(id);
    EXPECT_NEAR(std::hypot(p.vx, p.vy), RobotModel{}.top_speed_m_s(), 1e-12);
    EXPECT_NEAR(p.vy / p.vx, 4.0 / 3.0, 1e-12);
    EXPECT_FALSE(w.drive(id, 0.1, 0.0).clipped);
}

TEST(KinematicWorld, DiscRadiusIsTheFootprintRadiusOfTheOdeRobot) {
    KinematicWorld w(0.001);
    EXPECT_DOUBLE_EQ(2.0 * w.radius_m(), RobotModel{}.footprint_m());
}

// Two discs driven at each other and through: one episode while they overlap,
// a second when they meet again.
TEST(KinematicWorld, OverlapIsOneContactEpisodePerEncounter) {
    KinematicWorld w(0.001);
    const int a = w.add_robot(-0.5, 0.0, 0.0, 0.0);
    const int b = w.add_robot(0.5, 0.0, 3.14159, 0.0);
    auto run = [&](double v, int steps) {
        for (int k = 0; k < steps; ++k) {
            w.drive(a, v, 0.0);
            w.drive(b, -v, 0.0);
            w.step();
        }
    };
    run(0.4, 2000);  // 0.8 m each: through each other and apart again (1.1 m)
    ASSERT_EQ(w.contacts().event_count(), 1u);
    const ContactEvent& e = w.contacts().events[0];
    EXPECT_EQ(e.robot_a, 0);
    EXPECT_EQ(e.robot_b, 1);
    EXPECT_FALSE(e.open);
    // Overlapping while |x_a - x_b| < footprint: 2 x 0.2195 m at 0.8 m/s.
    EXPECT_NEAR(e.last_s - e.start_s, 2.0 * RobotModel{}.footprint_m() / 0.8, 0.002);
    EXPECT_NEAR(e.max_depth_m, RobotModel{}.footprint_m(), 0.001);
    EXPECT_EQ(w.contacts().robot_contact_joints, e.joints);
    run(-0.4, 2000);  // back again
    EXPECT_EQ(w.contacts().event_count(), 2u);
}

TEST(KinematicWorld, DiscsJustApartOrTouchingAreNoContact) {
    KinematicWorld w(0.001);
    const double f = RobotModel{}.footprint_m();
    w.add_robot(0.0, 0.0, 0.0, 0.0);
    w.add_robot(f, 0.0, 0.0, 0.0);
    w.add_robot(0.0, 5.0, 0.0, 0.0);
    w.add_robot(0.0, 5.0 + f * 0.999, 0.0, 0.0);
    w.step();
    ASSERT_EQ(w.contacts().event_count(), 1u);
    EXPECT_EQ(w.contacts().events[0].robot_a, 2);
}

TEST(KinematicWorld, MakePhysicsGivesTheWorldOfEachKind) {
    EXPECT_EQ(make_physics(WorldKind::kinematic, 0.001, control::WheelControllerKind::smooth)->kind(),
              WorldKind::kinematic);
    EXPECT_EQ(make_physics(WorldKind::ode, 0.001, control::WheelControllerKind::smooth)->kind(), WorldKind::ode);
    EXPECT_EQ(parse_world_kind("kinematic"), WorldKind::kinematic);
    EXPECT_THROW(parse_world_kind("mujoco"), std::invalid_argument);
}

// The pair list never misses a pair closer than its reach, however the
// robots move between refreshes.
TEST(PairList, NeverMissesAPairCloserThanItsReachWhileRobotsRandomWalk) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> pos(-3.0, 3.0), step(-0.01, 0.01);
    const std::size_t n = 80;
    std::vector<double> xs(n), ys(n), reach(n);
    for (std::size_t i = 0; i < n; ++i) {
        xs[i] = pos(rng);
        ys[i] = pos(rng);
        reach[i] = 0.3 + 0.01 * static_cast<double>(i % 7);
    }
    PairList list(0.2);
    std::size_t listed_close = 0;
    for (int t = 0; t < 3000; ++t) {
        for (std::size_t i = 0; i < n; ++i) {
            xs[i] += step(rng);
            ys[i] += step(rng);
            reach[i] *= 0.9999;  // reaches only shrink, as a running minimum does
        }
        list.refresh(xs, ys, reach);
        std::vector<std::pair<int, int>> close;
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = i + 1; j < n; ++j) {
                const double r = std::max(reach[i], reach[j]);
                if (std::hypot(xs[i] - xs[j], ys[i] - ys[j]) < r) close.emplace_back(int(i), int(j));
            }
        const auto& pairs = list.pairs();
        for (const auto& p : close) {
            ASSERT_TRUE(std::binary_search(pairs.begin(), pairs.end(), p)) << "t " << t << " pair " << p.first << "," << p.second;
        }
        ASSERT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
        listed_close += close.size();
    }
    EXPECT_GT(listed_close, 1000u);
    EXPECT_LT(list.rebuilds(), 1500u);  // it does not rebuild every step
    EXPECT_GT(list.rebuilds(), 10u);
}

}  // namespace
}  // namespace mrca::world
