// The ODE world (world.hpp) behind the Physics interface: each robot's wheel
// controller turns the commanded velocity into wheel speeds every step, as
// the robot's own motor loop would.
#pragma once

#include <memory>
#include <vector>

#include "env/world/physics.hpp"

namespace mrca::world {

class OdePhysics final : public Physics {
  public:
    OdePhysics(const WorldParams& params, control::WheelControllerKind wheels);

    WorldKind kind() const override { return WorldKind::ode; }
    bool holds_velocity_between_commands() const override { return false; }
    int add_robot(double x, double y, double heading_rad, double forward_speed_m_s) override;
    void add_marker(double x, double y, int robot) override { world_.add_marker(x, y, robot); }
    DriveResult drive(int id, double vx, double vy) override;
    void step() override { world_.step(); }
    RobotPose pose(int id) const override { return world_.pose(id); }
    bool on_floor(int id) const override { return world_.on_floor(id); }
    const ContactLog& contacts() const override { return world_.contacts(); }
    double time() const override { return world_.time(); }
    uint64_t steps() const override { return world_.steps(); }
    const RobotModel& robot() const override { return world_.params().robot; }

    World& ode() { return world_; }

  private:
    World world_;
    control::WheelControllerKind wheel_kind_;
    std::vector<std::unique_ptr<control::WheelController>> wheels_;
};

}  // namespace mrca::world
