#include "env/control/smooth_controller.hpp"

#include <algorithm>
#include <cmath>

namespace mrca::control {

SmoothController::SmoothController(const world::RobotModel& model, SmoothParams params)
    : drive_(model), p_(params) {}

WheelCommand SmoothController::update(const Eigen::Vector2d& v_world, double heading_rad) {
    const double speed = v_world.norm();
    if (!(speed >= p_.deadband_m_s)) return {};  // also catches NaN
    const double error = wrap_angle(std::atan2(v_world.y(), v_world.x()) - heading_rad);
    const double reachable = std::min(speed, drive_.top_speed_m_s());
    const double forward = reachable * std::max(std::cos(error), 0.0);
    WheelCommand c = drive_.wheels(forward, p_.heading_gain_per_s * error);
    c.clipped = speed > drive_.top_speed_m_s();
    return c;
}

}  // namespace mrca::control
