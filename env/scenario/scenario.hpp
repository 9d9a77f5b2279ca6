// A scenario (docs/scenario.md): who starts where, goes
// where, for how long, and with what accelerator configuration. Metres,
// seconds, degrees in the file; the struct holds the same units.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "env/control/wheel_controller.hpp"

namespace mrca::scenario {

// The physics step every control period must be a whole multiple of, s.
constexpr double kPhysicsStep_s = 0.001;
// Half the side of the 25 m x 25 m floor, m.
constexpr double kFloorHalf_m = 12.5;

// A bad scenario. what() is one line "FIELD: PROBLEM" (just PROBLEM when it
// concerns the whole document, e.g. a file that cannot be read).
class ScenarioError : public std::runtime_error {
  public:
    ScenarioError(std::string field, std::string problem);
    const std::string& field() const { return field_; }
    const std::string& problem() const { return problem_; }

  private:
    std::string field_;
    std::string problem_;
};

struct RobotSpec {
    int id = 0;  // a label, unique in the scenario; robots are indexed by position
    Eigen::Vector2d start = Eigen::Vector2d::Zero();   // m
    Eigen::Vector2d target = Eigen::Vector2d::Zero();  // m
    std::optional<double> heading_deg;                 // default: see initial_heading_rad
    std::optional<Eigen::Vector2d> velocity;           // m/s, initial
    std::optional<Eigen::Vector2d> accel;              // m/s^2, constant, given to the accelerator
};

struct Scenario {
    std::string name;
    double duration_s = 0.0;
    double control_period_s = 0.1;
    std::vector<RobotSpec> robots;
    std::optional<uint64_t> seed;
    control::WheelControllerKind wheel_controller = control::WheelControllerKind::smooth;
    // Passed through untouched; null when the file has none. Another component
    // parses it (docs/config.md).
    nlohmann::json accelerator;
};

// Heading a robot starts with, rad: heading_deg if given; else along its
// initial velocity if that is non-zero; else facing its target; else 0. (The
// thesis starts every robot moving straight at its target.)
double initial_heading_rad(const RobotSpec& robot);

// Control periods in the run: round(duration / period).
int64_t control_steps(const Scenario& s);
// Physics steps per control period: round(period / 1 ms).
int64_t physics_steps_per_period(const Scenario& s);

}  // namespace mrca::scenario
