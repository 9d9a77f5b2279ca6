// Built-in scenes (docs/scenario.md). Each returns a validated scenario.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "env/scenario/scenario.hpp"

namespace mrca::scenario {

// Options of the generators; unset means the scene's default. An option that
// does not apply to a scene is an error (ScenarioError naming the option),
// never silently ignored.
struct GeneratorOptions {
    std::optional<int> robots;                 // circle, random
    std::optional<double> radius_m;            // circle: ring radius; head_on, crossing: half the trip
    std::optional<uint64_t> seed;              // random
    std::optional<double> box_m;               // random: half side of the square starts/targets lie in
    std::optional<double> spacing_m;           // random: minimum distance between starts, and between targets
    std::optional<double> duration_s;          // all: default from the longest trip (auto_duration_s)
    std::optional<double> control_period_s;    // all: default 0.1 s
    std::optional<control::WheelControllerKind> wheel_controller;  // all: default smooth
    std::optional<std::string> name;           // all
};

// "circle", "random", "thesis1", "thesis2", "head_on", "crossing", "default".
std::vector<std::string> scenario_kinds();
// Throws ScenarioError for an unknown kind (field "kind", listing the kinds).
Scenario make_scenario(const std::string& kind, const GeneratorOptions& options = {});

// n robots evenly on a ring of `radius_m` about the origin, each going to the
// antipodal point (RVO2's Circle). Defaults: 8 robots, radius max(2.5 m,
// n * 0.5 m / 2 pi) so neighbours start at least 0.5 m apart along the ring.
Scenario circle(int n, double radius_m, const GeneratorOptions& options = {});
// n robots with starts and targets uniform in [-box, box]^2, starts at least
// `spacing` apart and targets too. Deterministic for a seed on every platform
// (std::mt19937_64 and our own mapping to [0, 1)). Defaults: 8 robots, seed 1,
// spacing 0.5 m, box max(2 m, spacing * sqrt(n)).
Scenario random(int n, uint64_t seed, const GeneratorOptions& options = {});
// The thesis' test case 1 (Tables 4.6/4.7) and 2 (Tables 4.8/4.9), ids 1-3.
Scenario thesis1(const GeneratorOptions& options = {});
Scenario thesis2(const GeneratorOptions& options = {});
// Two robots swapping along the x axis from (-r, 0) and (r, 0); default r = 2 m.
Scenario head_on(const GeneratorOptions& options = {});
// Two pairs side by side (0.6 m apart) crossing at right angles: two drive
// east, two drive north, all through the centre at once; default half trip 2.5 m.
Scenario crossing(const GeneratorOptions& options = {});
// The demo scene: 6 robots swapping across a 2.5 m ring, the ring slightly
// irregular so it is not a perfectly symmetric deadlock; 60 s.
Scenario default_scene(const GeneratorOptions& options = {});

// The default duration: 1.5 x (longest straight trip / top speed) + 10 s,
// rounded up to whole seconds.
double auto_duration_s(const std::vector<RobotSpec>& robots);

}  // namespace mrca::scenario
