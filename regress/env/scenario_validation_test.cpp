// Scenario files: one test per class of bad input, each checking that the
// message names the offending field (docs/scenario.md lists the rules).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "env/scenario/scenario_json.hpp"
#include "env/scenario/validate.hpp"

using namespace mrca::scenario;
using nlohmann::json;

namespace {

// A valid three-robot scenario to break one field at a time.
json good() {
    return json::parse(R"({
      "name": "three",
      "duration_s": 30,
      "control_period_s": 0.1,
      "robots": [
        {"id": 0, "start": [-2, 0], "target": [2, 0]},
        {"id": 1, "start": [2, 0.5], "target": [-2, 0.5], "heading_deg": 180},
        {"id": 2, "start": [0, -3], "target": [0, 3], "velocity": [0, 0.2], "accel": [0, 0.1]}
      ]
    })");
}

// The error's full message, or "no error".
std::string error_of(const json& doc) {
    try {
        from_json(doc);
    } catch (const ScenarioError& e) {
        return e.what();
    }
    return "no error";
}

std::string error_of_text(const std::string& text) {
    try {
        parse(text);
    } catch (const ScenarioError& e) {
        return e.what();
    }
    return "no error";
}

std::string error_of_struct(const Scenario& s) {
    try {
        validate(s);
    } catch (const ScenarioError& e) {
        return e.what();
    }
    return "no error";
}

std::string temp_path(const char* name) { return ::testing::TempDir() + name; }

}  // namespace

TEST(ScenarioValidation, GoodScenarioIsAccepted) {
    const Scenario s = from_json(good());
    EXPECT_EQ(s.name, "three");
    ASSERT_EQ(s.robots.size(), 3u);
    EXPECT_EQ(s.robots[2].velocity->y(), 0.2);
    EXPECT_EQ(s.wheel_controller, mrca::control::WheelControllerKind::smooth);
    EXPECT_EQ(physics_steps_per_period(s), 100);
    EXPECT_EQ(control_steps(s), 300);
}

TEST(ScenarioValidation, UnknownFieldIsRejectedNamingIt) {
    json d = good();
    d["nmae"] = "typo";
    EXPECT_EQ(error_of(d).rfind("nmae: unknown field (expected one of: name,", 0), 0u) << error_of(d);
    d = good();
    d["robots"][1]["colour"] = "red";
    EXPECT_EQ(error_of(d).rfind("robots[1].colour: unknown field", 0), 0u) << error_of(d);
}

TEST(ScenarioValidation, MissingFieldIsRejectedNamingIt) {
    json d = good();
    d["robots"][0].erase("target");
    EXPECT_EQ(error_of(d), "robots[0].target: missing");
    d = good();
    d.erase("duration_s");
    EXPECT_EQ(error_of(d), "duration_s: missing");
}

TEST(ScenarioValidation, WrongTypeIsRejectedNamingTheField) {
    json d = good();
    d["duration_s"] = "ten";
    EXPECT_EQ(error_of(d), "duration_s: expected a number, got \"ten\"");
    d = good();
    d["robots"][2]["start"][1] = true;  // a boolean is not a number
    EXPECT_EQ(error_of(d), "robots[2].start[1]: expected a number, got true");
    d = good();
    d["robots"][0]["start"] = json::array({1, 2, 3});
    EXPECT_EQ(error_of(d), "robots[0].start: expected [x, y], an array of 2 numbers, got an array of 3 elements");
    d = good();
    d["robots"][1]["id"] = 1.5;
    EXPECT_EQ(error_of(d), "robots[1].id: expected an integer in [0, 65535], got 1.5");
    d = good();
    d["robots"] = json::object();
    EXPECT_EQ(error_of(d), "robots: expected an array of robots, got an object with 0 keys");
    d = good();
    d["accelerator"] = 3;
    EXPECT_EQ(error_of(d), "accelerator: expected a JSON object, got 3");
    d = good();
    d["seed"] = -1;
    EXPECT_EQ(error_of(d).rfind("seed: expected an integer", 0), 0u) << error_of(d);
}

TEST(ScenarioValidation, NanOrInfinityIsRejectedNamingTheField) {
    Scenario s = from_json(good());
    s.robots[1].start.x() = std::nan("");
    EXPECT_EQ(error_of_struct(s), "robots[1].start[0]: nan is not a finite number");
    s = from_json(good());
    s.robots[2].accel->y() = -INFINITY;
    EXPECT_EQ(error_of_struct(s), "robots[2].accel[1]: -inf is not a finite number");
    s = from_json(good());
    s.duration_s = std::nan("");
    EXPECT_EQ(error_of_struct(s), "duration_s: nan is not a finite number");
    // JSON cannot spell NaN; a number too large for a double is a parse error.
    EXPECT_EQ(error_of_text(R"({"name": "x", "duration_s": 1e400})").rfind("not valid JSON", 0), 0u);
}

TEST(ScenarioValidation, StartOrTargetOffTheFloorIsRejectedNamingTheCoordinate) {
    json d = good();
    d["robots"][2]["start"][0] = 13.1;
    EXPECT_EQ(error_of(d), "robots[2].start[0]: 13.1 is off the 25 m floor (|x| <= 12.5)");
    d = good();
    d["robots"][0]["target"][1] = -12.6;
    EXPECT_EQ(error_of(d), "robots[0].target[1]: -12.6 is off the 25 m floor (|y| <= 12.5)");
    d = good();
    d["robots"][0]["target"][1] = 12.5;  // the edge is on the floor
    EXPECT_EQ(error_of(d), "no error");
}

TEST(ScenarioValidation, VelocityOrAccelOutsideQ5_11IsRejectedNamingTheComponent) {
    json d = good();
    d["robots"][2]["velocity"][0] = 17;
    EXPECT_EQ(error_of(d), "robots[2].velocity[0]: 17 is outside the Q5.11 range [-16, 16)");
    d = good();
    d["robots"][2]["accel"][1] = 15.9999;  // rounds to raw 32768
    EXPECT_EQ(error_of(d), "robots[2].accel[1]: 15.9999 is outside the Q5.11 range [-16, 16)");
    d = good();
    d["robots"][2]["accel"][1] = -16;
    EXPECT_EQ(error_of(d), "no error");
}

TEST(ScenarioValidation, RobotsOverlappingAtStartAreRejectedNamingTheSecond) {
    json d = good();
    d["robots"][2]["start"] = json::array({1.9, 0.6});  // 0.141 m from robots[1]
    EXPECT_EQ(error_of(d), "robots[2].start: 0.1414 m from robots[1].start, closer than the robot footprint "
                           "(0.2195 m): the robots overlap at the start");
    d = good();
    d["robots"][2]["start"] = json::array({1.9, 0.28});  // 0.2223 m away: allowed
    EXPECT_EQ(error_of(d), "no error");
}

TEST(ScenarioValidation, TargetsCloserThanTheFootprintAreRejected) {
    json d = good();
    d["robots"][1]["target"] = json::array({2.1, 0});
    EXPECT_EQ(error_of(d).rfind("robots[1].target: 0.1 m from robots[0].target", 0), 0u) << error_of(d);
}

TEST(ScenarioValidation, DuplicateIdIsRejectedNamingBothRobots) {
    json d = good();
    d["robots"][2]["id"] = 0;
    EXPECT_EQ(error_of(d), "robots[2].id: 0 is also the id of robots[0]");
}

TEST(ScenarioValidation, NoRobotsIsRejected) {
    json d = good();
    d["robots"] = json::array();
    EXPECT_EQ(error_of(d), "robots: no robots (expected at least one)");
}

TEST(ScenarioValidation, DurationOrPeriodNotPositiveIsRejected) {
    json d = good();
    d["duration_s"] = 0;
    EXPECT_EQ(error_of(d), "duration_s: 0 must be > 0 s");
    d = good();
    d["control_period_s"] = -0.1;
    EXPECT_EQ(error_of(d), "control_period_s: -0.1 must be > 0 s");
    d = good();
    d["duration_s"] = 7200;
    EXPECT_EQ(error_of(d), "duration_s: 7200 is longer than the limit of 3600 s");
}

TEST(ScenarioValidation, PeriodNotAMultipleOfThePhysicsStepIsRejected) {
    json d = good();
    d["control_period_s"] = 0.0105;
    EXPECT_EQ(error_of(d), "control_period_s: 0.0105 is not a multiple of the 0.001 s physics step");
    d = good();
    d["control_period_s"] = 0.003;  // 3 steps, despite 0.003 / 0.001 = 2.9999999999999996
    EXPECT_EQ(error_of(d), "no error");
    d = good();
    d["control_period_s"] = 40;
    EXPECT_EQ(error_of(d), "control_period_s: 40 is longer than the limit of 10 s");
    d = good();
    d["duration_s"] = 0.05;
    EXPECT_EQ(error_of(d), "control_period_s: 0.1 is longer than duration_s (0.05)");
}

TEST(ScenarioValidation, UnknownWheelControllerIsRejectedListingTheChoices) {
    json d = good();
    d["wheel_controller"] = "fast";
    EXPECT_EQ(error_of(d),
              "wheel_controller: unknown wheel controller \"fast\" (expected smooth or turn_then_drive)");
    d["wheel_controller"] = "turn_then_drive";
    EXPECT_EQ(from_json(d).wheel_controller, mrca::control::WheelControllerKind::turn_then_drive);
}

TEST(ScenarioValidation, HeadingOutsideOneTurnIsRejected) {
    json d = good();
    d["robots"][1]["heading_deg"] = 400;
    EXPECT_EQ(error_of(d), "robots[1].heading_deg: 400 is outside [-360, 360] degrees");
}

TEST(ScenarioValidation, BadJsonAndRepeatedKeysAreRejected) {
    EXPECT_EQ(error_of_text("{\"name\": ").rfind("not valid JSON: ", 0), 0u) << error_of_text("{\"name\": ");
    EXPECT_EQ(error_of_text(R"({"name": "a", "name": "b"})"), "name: duplicate key");
    EXPECT_EQ(error_of_text("[1, 2]"), "expected a JSON object, got an array of 2 elements");
}

TEST(ScenarioValidation, UnreadableFileIsRejectedNamingThePath) {
    const std::string missing = temp_path("no-such-scenario.json");
    try {
        load(missing);
        FAIL() << "no error";
    } catch (const ScenarioError& e) {
        EXPECT_EQ(std::string(e.what()), missing + ": cannot read: No such file or directory");
    }
    EXPECT_THROW(load(::testing::TempDir()), ScenarioError);  // a directory
}

TEST(ScenarioFile, WrittenScenarioReadsBackEqualIncludingTheAcceleratorObject) {
    json d = good();
    d["seed"] = 18446744073709551615ull;
    d["accelerator"] = json::parse(R"({"policy": "rvo", "units": {"cd": 4}})");
    d["robots"][0]["start"][0] = 0.1 + 0.2;  // not a short decimal: must survive bit for bit
    const Scenario s = from_json(d);
    const std::string path = temp_path("roundtrip.json");
    save(s, path);
    const Scenario back = load(path);
    EXPECT_EQ(to_json(back), to_json(s));
    EXPECT_EQ(back.robots[0].start.x(), 0.1 + 0.2);
    EXPECT_EQ(back.accelerator["units"]["cd"], 4);
    EXPECT_EQ(*back.seed, 18446744073709551615ull);
    // Fields in reading order, name first.
    EXPECT_EQ(to_text(s).rfind("{\n  \"name\": \"three\",\n  \"duration_s\"", 0), 0u) << to_text(s);
}

TEST(ScenarioFile, DefaultHeadingFacesAlongTheVelocityElseTheTarget) {
    const Scenario s = from_json(good());
    EXPECT_DOUBLE_EQ(initial_heading_rad(s.robots[0]), 0.0);                       // towards (2, 0)
    EXPECT_DOUBLE_EQ(initial_heading_rad(s.robots[1]), 3.14159265358979323846);   // heading_deg 180
    EXPECT_DOUBLE_EQ(initial_heading_rad(s.robots[2]), 3.14159265358979323846 / 2);  // velocity (0, 0.2)
}
