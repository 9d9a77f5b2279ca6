// The rules a scenario must satisfy (docs/scenario.md lists them). The JSON
// reader checks types and names; these are the checks on the values, applied
// to scenarios from files and from the generators alike.
#pragma once

#include "env/scenario/scenario.hpp"
#include "env/world/robot_model.hpp"

namespace mrca::scenario {

// Limits that are ours, not the file's.
constexpr double kMaxDuration_s = 3600.0;  // a run is robot time; keep it bounded
constexpr double kMaxControlPeriod_s = 10.0;
constexpr std::size_t kMaxRobots = 1024;
constexpr double kMaxAbsHeading_deg = 360.0;

// Throws ScenarioError naming the first offending field, in file order
// (top-level fields, then robots in order, then pairwise checks).
void validate(const Scenario& s, const world::RobotModel& robot = {});

// Shortest text that reads back to the same double ("13.1", "-0.25", "nan").
std::string number_text(double v);

}  // namespace mrca::scenario
