#include "env/world/ode_physics.hpp"

#include <Eigen/Core>

namespace mrca::world {

OdePhysics::OdePhysics(const WorldParams& params, control::WheelControllerKind wheels)
    : world_(params), wheel_kind_(wheels) {}

int OdePhysics::add_robot(double x, double y, double heading_rad, double forward_speed_m_s) {
    const int id = world_.add_robot(x, y, heading_rad, forward_speed_m_s);
    wheels_.push_back(control::make_wheel_controller(wheel_kind_, world_.params().robot));
    return id;
}

DriveResult OdePhysics::drive(int id, double vx, double vy) {
    const RobotPose p = world_.pose(id);
    const control::WheelCommand w = wheels_.at(static_cast<std::size_t>(id))->update(Eigen::Vector2d(vx, vy), p.heading_rad);
    DriveResult r;
    r.clipped = w.clipped;
    r.motor_clip = world_.set_wheel_speeds(id, w.left_rad_s, w.right_rad_s);
    return r;
}

}  // namespace mrca::world
