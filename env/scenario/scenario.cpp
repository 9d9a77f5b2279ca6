#include "env/scenario/scenario.hpp"

#include <cmath>

namespace mrca::scenario {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string compose(const std::string& field, const std::string& problem) {
    return field.empty() ? problem : field + ": " + problem;
}

}  // namespace

ScenarioError::ScenarioError(std::string field, std::string problem)
    : std::runtime_error(compose(field, problem)), field_(std::move(field)), problem_(std::move(problem)) {}

double initial_heading_rad(const RobotSpec& robot) {
    if (robot.heading_deg) return *robot.heading_deg * kPi / 180.0;
    if (robot.velocity && robot.velocity->squaredNorm() > 0.0)
        return std::atan2(robot.velocity->y(), robot.velocity->x());
    const Eigen::Vector2d to_target = robot.target - robot.start;
    if (to_target.squaredNorm() > 0.0) return std::atan2(to_target.y(), to_target.x());
    return 0.0;
}

int64_t control_steps(const Scenario& s) { return std::llround(s.duration_s / s.control_period_s); }

int64_t physics_steps_per_period(const Scenario& s) { return std::llround(s.control_period_s / kPhysicsStep_s); }

}  // namespace mrca::scenario
