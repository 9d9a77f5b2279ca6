// Differential-drive kinematics with the wheel limit: a body velocity
// (forward speed, yaw rate) to left/right wheel speeds. Shared by both wheel
// controllers.
#pragma once

#include "env/world/robot_model.hpp"

namespace mrca::control {

// Wheel speeds for the world's motors, rad/s, positive rolling forward.
struct WheelCommand {
    double left_rad_s = 0.0;
    double right_rad_s = 0.0;
    // The commanded speed |v| was above what the wheels can do (the top speed):
    // the robot drives slower than it was told.
    bool clipped = false;
    // The wheel limit scaled both wheels down together (a fast turn): speed and
    // turn rate dropped by the same factor, so the turn radius is kept.
    bool scaled = false;
};

// Wraps an angle into (-pi, pi].
double wrap_angle(double rad);

class DiffDrive {
  public:
    explicit DiffDrive(const world::RobotModel& model);

    // Wheel speeds for forward speed v (m/s) and yaw rate omega (rad/s, counter-
    // clockwise). If a wheel would exceed the limit both are scaled by the
    // same factor (sets `scaled`), keeping the ratio and so the turn radius.
    WheelCommand wheels(double v_m_s, double omega_rad_s) const;

    double top_speed_m_s() const { return top_speed_; }
    double wheel_radius_m() const { return radius_; }
    double track_m() const { return track_; }
    double max_wheel_rad_s() const { return max_wheel_; }

  private:
    double radius_;
    double track_;
    double max_wheel_;
    double top_speed_;
};

}  // namespace mrca::control
