#include "env/control/diff_drive.hpp"

#include <algorithm>
#include <cmath>

namespace mrca::control {

double wrap_angle(double rad) {
    constexpr double kPi = 3.14159265358979323846;
    double a = std::remainder(rad, 2.0 * kPi);  // [-pi, pi]
    return a <= -kPi ? a + 2.0 * kPi : a;
}

DiffDrive::DiffDrive(const world::RobotModel& model)
    : radius_(model.wheel_radius_m),
      track_(model.track_m),
      max_wheel_(model.max_wheel_speed_rad_s),
      top_speed_(model.top_speed_m_s()) {}

WheelCommand DiffDrive::wheels(double v_m_s, double omega_rad_s) const {
    WheelCommand c;
    const double half = 0.5 * track_ * omega_rad_s;
    c.left_rad_s = (v_m_s - half) / radius_;
    c.right_rad_s = (v_m_s + half) / radius_;
    const double biggest = std::max(std::abs(c.left_rad_s), std::abs(c.right_rad_s));
    if (biggest > max_wheel_) {
        const double k = max_wheel_ / biggest;
        c.left_rad_s *= k;
        c.right_rad_s *= k;
        // Rounding must never leave a wheel a hair above the limit.
        c.left_rad_s = std::clamp(c.left_rad_s, -max_wheel_, max_wheel_);
        c.right_rad_s = std::clamp(c.right_rad_s, -max_wheel_, max_wheel_);
        c.scaled = true;
    }
    return c;
}

}  // namespace mrca::control
