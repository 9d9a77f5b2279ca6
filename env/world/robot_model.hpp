// The thesis robot (thesis section 3.3.2, docs/world.md) as numbers.
//
// One definition shared by the physics world (bodies and motors), the wheel
// controllers (kinematics and limits) and the scenario validation (how close
// two robots may start), so the three cannot disagree. Header only, no ODE.
//
// Frame of a robot: x forward (along the 19 cm length), y to the left (along
// the axle), z up. The reference point of the pose is the axle midpoint, which
// is also the centre of the chassis box: a differential drive turns about it.
#pragma once

#include <cmath>

namespace mrca::world {

struct RobotModel {
    // Chassis box (thesis: 11 x 19 cm). The height is ours: a flat 3 cm box
    // whose centre sits at axle height, so the bottom clears the floor by 1.2 cm.
    double chassis_length_m = 0.19;
    double chassis_width_m = 0.11;
    double chassis_height_m = 0.03;
    // Battery, board and motors included (a small 2-wheel robot weighs ~0.4 kg).
    double chassis_mass_kg = 0.40;

    // Driven wheels (thesis: radius 2.7 cm, axle 11.9 cm = distance between the
    // wheel centres). The width is ours; the wheels stick out of the 11 cm chassis
    // by 0.95 cm each side, still inside the chassis' circumscribed circle.
    double wheel_radius_m = 0.027;
    double wheel_width_m = 0.01;
    double wheel_mass_kg = 0.03;
    double track_m = 0.119;

    // Casters: frictionless spheres fixed to the chassis, one in front of and one
    // behind the axle, touching the floor when the chassis is level. Two (the
    // thesis has one, in front) so the chassis cannot pitch under motor torque
    // whatever the mass distribution; mu = 0 so they carry load but never steer.
    double caster_radius_m = 0.012;
    double caster_offset_m = 0.080;  // along x, from the axle midpoint

    // Wheel motor (thesis: 150 rpm = 15.7 rad/s). The torque is ours: 0.02 N m
    // per wheel accelerates the robot at about 3 m/s^2 (0 -> top speed in
    // ~0.15 s) without wheel slip (friction mu = 1 allows ~1.2 N per wheel).
    double max_wheel_speed_rad_s = 15.7;
    double max_wheel_torque_nm = 0.02;

    // Top forward speed, m/s: 15.7 rad/s * 0.027 m = 0.4239 m/s.
    double top_speed_m_s() const { return max_wheel_speed_rad_s * wheel_radius_m; }
    // Fastest turn in place (wheels at +-limit), rad/s: 7.12 rad/s.
    double max_turn_rate_rad_s() const { return 2.0 * top_speed_m_s() / track_m; }
    // Radius of the circle about the pose point that contains the whole robot,
    // m: the chassis corners (0.1098 m); the wheels lie inside it.
    double circumradius_m() const {
        double chassis = std::hypot(0.5 * chassis_length_m, 0.5 * chassis_width_m);
        double wheel = std::hypot(wheel_radius_m, 0.5 * (track_m + wheel_width_m));
        return chassis > wheel ? chassis : wheel;
    }
    // Closest distance between two pose points at which the robots cannot
    // touch whatever their headings, m: 2 x circumradius = 0.2195 m (the
    // thesis' combined radius R = 0.22 m).
    double footprint_m() const { return 2.0 * circumradius_m(); }
    double total_mass_kg() const { return chassis_mass_kg + 2.0 * wheel_mass_kg; }
};

}  // namespace mrca::world
