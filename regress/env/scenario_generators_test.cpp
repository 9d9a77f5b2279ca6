// The built-in scenes: valid, as specified, deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "env/scenario/generators.hpp"
#include "env/scenario/scenario_json.hpp"
#include "env/scenario/validate.hpp"
#include "env/world/robot_model.hpp"

using namespace mrca::scenario;

namespace {

std::string error_of(const std::string& kind, const GeneratorOptions& o) {
    try {
        make_scenario(kind, o);
    } catch (const ScenarioError& e) {
        return e.what();
    }
    return "no error";
}

double longest_trip(const Scenario& s) {
    double m = 0;
    for (const RobotSpec& r : s.robots) m = std::max(m, (r.target - r.start).norm());
    return m;
}

}  // namespace

TEST(ScenarioGenerators, EveryKindProducesAValidScenarioThatSurvivesAFileRoundTrip) {
    for (const std::string& kind : scenario_kinds()) {
        const Scenario s = make_scenario(kind);
        EXPECT_NO_THROW(validate(s)) << kind;
        EXPECT_EQ(to_json(parse(to_text(s))), to_json(s)) << kind;
        std::printf("[scene] %-8s %3zu robots, longest trip %5.2f m, duration %5.1f s\n", kind.c_str(),
                    s.robots.size(), longest_trip(s), s.duration_s);
    }
}

TEST(ScenarioGenerators, CircleRobotsStartOnTheRingAndEndAntipodal) {
    const Scenario s = circle(12, 3.0);
    ASSERT_EQ(s.robots.size(), 12u);
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
        const RobotSpec& r = s.robots[i];
        EXPECT_EQ(r.id, static_cast<int>(i));
        EXPECT_NEAR(r.start.norm(), 3.0, 1e-12);
        EXPECT_EQ(r.target, -r.start);  // exactly antipodal
    }
    EXPECT_EQ(s.name, "circle-12-r3");
}

TEST(ScenarioGenerators, CircleDefaultRadiusKeepsNeighboursHalfAMetreApartAlongTheRing) {
    GeneratorOptions o;
    o.robots = 64;
    const Scenario s = make_scenario("circle", o);
    const double r = s.robots[0].start.norm();
    EXPECT_NEAR(r, 64 * 0.5 / (2 * 3.14159265358979323846), 1e-12);
    EXPECT_GT((s.robots[1].start - s.robots[0].start).norm(), 0.49);
    EXPECT_EQ(make_scenario("circle").robots[0].start.norm(), 2.5);  // 8 robots: the 2.5 m floor of the default
}

TEST(ScenarioGenerators, CircleDefaultRadiusStaysOnTheFloorUpTo256Robots) {
    GeneratorOptions o;
    for (int n : {128, 150, 151, 256, 300}) {
        o.robots = n;
        const Scenario s = make_scenario("circle", o);  // validated: on the floor, no overlap
        EXPECT_LE(s.robots[0].start.norm(), 12.0) << n;
        EXPECT_NEAR(s.robots[0].start.norm(), std::min(12.0, n * 0.5 / (2 * 3.14159265358979323846)), 1e-12) << n;
    }
    o.robots = 256;
    const Scenario s = make_scenario("circle", o);
    EXPECT_GT((s.robots[1].start - s.robots[0].start).norm(), 0.29);  // 75.4 m of ring for 256 robots
}

TEST(ScenarioGenerators, CircleTooSmallForItsRobotsIsRejectedAsOverlap) {
    GeneratorOptions o;
    o.robots = 40;
    o.radius_m = 1.0;
    EXPECT_EQ(error_of("circle", o).rfind("robots[1].start: 0.1569 m from robots[0].start", 0), 0u)
        << error_of("circle", o);
}

TEST(ScenarioGenerators, RandomIsDeterministicForASeedAndKeepsItsSpacing) {
    const Scenario a = random(16, 42);
    const Scenario b = random(16, 42);
    const Scenario c = random(16, 43);
    EXPECT_EQ(to_json(a), to_json(b));
    EXPECT_NE(to_json(a), to_json(c));
    EXPECT_EQ(*a.seed, 42u);
    const double box = std::max(2.0, 0.5 * 4.0);
    for (std::size_t i = 0; i < a.robots.size(); ++i) {
        for (int k = 0; k < 2; ++k) {
            EXPECT_LE(std::abs(a.robots[i].start[k]), box);
            EXPECT_LE(std::abs(a.robots[i].target[k]), box);
        }
        for (std::size_t j = 0; j < i; ++j) {
            EXPECT_GE((a.robots[i].start - a.robots[j].start).norm(), 0.5);
            EXPECT_GE((a.robots[i].target - a.robots[j].target).norm(), 0.5);
        }
    }
}

TEST(ScenarioGenerators, RandomSceneForSeedOneIsPinnedSoEveryPlatformAgrees) {
    // mt19937_64 is specified bit for bit and the mapping to [0, 1) is ours,
    // so these values hold with any standard library.
    const Scenario s = random(3, 1);
    std::printf("[pinned] %a %a -> %a %a\n", s.robots[0].start.x(), s.robots[0].start.y(), s.robots[0].target.x(),
                s.robots[0].target.y());
    EXPECT_EQ(s.robots[0].start.x(), -0x1.7451b6bf739c2p+0);
    EXPECT_EQ(s.robots[0].start.y(), -0x1.76e90a81125e6p+0);
    EXPECT_EQ(s.robots[0].target.x(), -0x1.b3c9ec1b903aep+0);
}

TEST(ScenarioGenerators, RandomBoxTooSmallIsAnErrorNotAHang) {
    GeneratorOptions o;
    o.robots = 50;
    o.box_m = 1.0;
    EXPECT_EQ(error_of("random", o),
              "robots: cannot place 50 robot starts 0.5 m apart in a 2 m square (give a larger box_m)");
}

TEST(ScenarioGenerators, Thesis1MatchesTables4_6And4_7) {
    const Scenario s = thesis1();
    ASSERT_EQ(s.robots.size(), 3u);
    const double start[3][2] = {{1, 1}, {0, 0}, {0.5, 0.5}};
    const double target[3][2] = {{0, 0}, {0.5, 0.5}, {1, 1}};
    const double vel[3] = {-0.04, 0.02, 0.02};
    const double acc[3] = {-0.3, 0.5, 0.3};
    for (int i = 0; i < 3; ++i) {
        const RobotSpec& r = s.robots[static_cast<std::size_t>(i)];
        EXPECT_EQ(r.id, i + 1);  // the thesis' bots 1-3
        EXPECT_EQ(r.start, Eigen::Vector2d(start[i][0], start[i][1]));
        EXPECT_EQ(r.target, Eigen::Vector2d(target[i][0], target[i][1]));
        EXPECT_EQ(*r.velocity, Eigen::Vector2d(vel[i], vel[i]));
        EXPECT_EQ(*r.accel, Eigen::Vector2d(acc[i], acc[i]));
    }
}

TEST(ScenarioGenerators, Thesis2UsesTheDecimalValuesOfTables4_8And4_9) {
    const Scenario s = thesis2();
    EXPECT_EQ(s.robots[1].start, Eigen::Vector2d(9, 8));  // hex column says 0, 0
    EXPECT_EQ(*s.robots[0].velocity, Eigen::Vector2d(0, 0.36));  // hex column says -0.04
    EXPECT_EQ(*s.robots[1].velocity, Eigen::Vector2d(-0.76, -0.72));
    EXPECT_EQ(*s.robots[2].accel, Eigen::Vector2d(3, 2));
    EXPECT_EQ(s.robots[1].target, Eigen::Vector2d(-10, -10));
    EXPECT_EQ(s.robots[2].target, Eigen::Vector2d(0, 0));
    // 26.2 m at 0.42 m/s is 62 s: the default duration leaves room for detours.
    EXPECT_GT(s.duration_s, 1.5 * longest_trip(s) / mrca::world::RobotModel{}.top_speed_m_s());
}

TEST(ScenarioGenerators, HeadOnAndCrossingHaveTheirShapes) {
    const Scenario h = head_on();
    ASSERT_EQ(h.robots.size(), 2u);
    EXPECT_EQ(h.robots[0].target, h.robots[1].start);
    EXPECT_EQ(h.robots[0].start.y(), 0.0);
    const Scenario c = crossing();
    ASSERT_EQ(c.robots.size(), 4u);
    for (int i = 0; i < 2; ++i) {
        EXPECT_GT(c.robots[static_cast<std::size_t>(i)].target.x(), c.robots[static_cast<std::size_t>(i)].start.x());  // east
        EXPECT_GT(c.robots[static_cast<std::size_t>(i) + 2].target.y(), c.robots[static_cast<std::size_t>(i) + 2].start.y());  // north
    }
}

TEST(ScenarioGenerators, DefaultSceneIsSixRobotsOnAnIrregularRingThatFitsInSixtySeconds) {
    const Scenario s = default_scene();
    ASSERT_EQ(s.robots.size(), 6u);
    EXPECT_EQ(s.duration_s, 60.0);
    EXPECT_LT(longest_trip(s) / mrca::world::RobotModel{}.top_speed_m_s(), 15.0);
    for (const RobotSpec& r : s.robots) EXPECT_EQ(r.target, -r.start);
    // Not a regular hexagon: some neighbour distances differ.
    const double d01 = (s.robots[1].start - s.robots[0].start).norm();
    const double d12 = (s.robots[2].start - s.robots[1].start).norm();
    EXPECT_GT(std::abs(d01 - d12), 0.05);
}

TEST(ScenarioGenerators, CommonOptionsApplyToEveryKind) {
    GeneratorOptions o;
    o.duration_s = 25.0;
    o.control_period_s = 0.05;
    o.wheel_controller = mrca::control::WheelControllerKind::turn_then_drive;
    o.name = "mine";
    const Scenario s = make_scenario("thesis1", o);
    EXPECT_EQ(s.duration_s, 25.0);
    EXPECT_EQ(s.control_period_s, 0.05);
    EXPECT_EQ(s.wheel_controller, mrca::control::WheelControllerKind::turn_then_drive);
    EXPECT_EQ(s.name, "mine");
}

TEST(ScenarioGenerators, UnknownKindOrInapplicableOptionIsAnError) {
    EXPECT_EQ(error_of("spiral", {}),
              "kind: unknown scenario \"spiral\" (expected one of: circle, random, thesis1, thesis2, head_on, "
              "crossing, default)");
    GeneratorOptions o;
    o.robots = 5;
    EXPECT_EQ(error_of("thesis1", o), "robots: does not apply to thesis1 (it is the thesis' fixed scene)");
    GeneratorOptions r;
    r.radius_m = 2;
    EXPECT_EQ(error_of("random", r), "radius_m: does not apply to random (use box_m)");
    GeneratorOptions z;
    z.robots = 0;
    EXPECT_EQ(error_of("circle", z), "robots: 0 is outside [1, 1024]");
}
