// Internal to mrca_world: the ODE bodies, joints and geoms of one robot, and
// the tags that tell the near callback what a geom is. Includes ODE.
#pragma once

#include <ode/ode.h>

#include <cstdint>

#include "env/world/robot_model.hpp"

namespace mrca::world::detail {

// What a geom is, for the near callback (stored through dGeomSetData).
struct GeomTag {
    // wheel: the cylinder other robots hit; tread: the same wheel as the floor
    // sees it (ode_robot.cpp says why they differ).
    enum class Kind { floor, chassis, wheel, tread, caster };
    Kind kind = Kind::floor;
    int robot = -1;
};

// The three tags a robot's geoms point to; owned by the world, stable addresses.
struct RobotTags {
    GeomTag chassis, wheel, tread, caster;
};

struct OdeRobot {
    dBodyID chassis = nullptr;
    dBodyID wheel[2] = {nullptr, nullptr};  // [0] left (+y), [1] right (-y)
    dJointID hinge[2] = {nullptr, nullptr};
    dSpaceID space = nullptr;               // this robot's geoms only: never collided with itself
    double commanded[2] = {0.0, 0.0};
    uint64_t clips = 0;
};

// Builds a robot standing on the floor (z = 0) at (x, y) facing heading_rad,
// rolling forward at speed_m_s (already clipped by the caller). Its geoms go
// into a new simple space inside `parent` and point at `tags`.
OdeRobot build_robot(dWorldID world, dSpaceID parent, const RobotModel& model, RobotTags& tags,
                     double x, double y, double heading_rad, double speed_m_s);

// Sets wheel `side`'s motor target, rad/s, positive rolling the robot forward.
void set_motor(OdeRobot& robot, int side, double rad_s);
// Measured rate of wheel `side` relative to the chassis, positive forward.
double wheel_rate(const OdeRobot& robot, int side);

}  // namespace mrca::world::detail
