#include "env/control/turn_then_drive.hpp"

#include <algorithm>
#include <cmath>

namespace mrca::control {

TurnThenDrive::TurnThenDrive(const world::RobotModel& model, TurnThenDriveParams params)
    : drive_(model), p_(params) {}

WheelCommand TurnThenDrive::update(const Eigen::Vector2d& v_world, double heading_rad) {
    const double speed = v_world.norm();
    if (!(speed >= p_.deadband_m_s)) {  // also catches NaN
        turning_ = false;
        return {};
    }
    const double error = wrap_angle(std::atan2(v_world.y(), v_world.x()) - heading_rad);
    const double abs_error = std::abs(error);
    if (turning_ && abs_error < p_.aligned_rad) turning_ = false;
    if (!turning_ && abs_error > p_.start_turn_rad) turning_ = true;

    WheelCommand c;
    c.clipped = speed > drive_.top_speed_m_s();
    if (turning_) {
        // Pivot about the inner wheel: the outer wheel's centre moves on a
        // circle of radius `track`, so the chassis turns at w r / track.
        const double full = drive_.max_wheel_rad_s();
        const double slowing = full * abs_error / p_.slow_zone_rad;
        const double closing = abs_error * drive_.track_m() / (drive_.wheel_radius_m() * p_.update_period_s);
        const double outer = std::min({full, slowing, closing});
        if (error > 0) c.right_rad_s = outer;  // left turn: left wheel stopped
        else c.left_rad_s = outer;
        return c;
    }
    const double wheel = std::min(speed, drive_.top_speed_m_s()) / drive_.wheel_radius_m();
    c.left_rad_s = wheel;
    c.right_rad_s = wheel;
    return c;
}

}  // namespace mrca::control
