// Wheel controllers (docs/world.md): a commanded world-
// frame velocity (vx, vy) plus the robot's heading become left/right wheel
// speeds within the motor limit. This is the robot's own low-level loop, in
// double precision (Eigen), outside the accelerator.
//
// Call update() every physics step (1 ms) with the latest command, which the
// accelerator changes once per control period: that is how an onboard motor
// loop runs, and how the tests and docs/world.md measured the controllers.
// One controller object per robot (turn-then-drive remembers its phase).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "env/control/diff_drive.hpp"
#include "env/world/robot_model.hpp"

namespace mrca::control {

enum class WheelControllerKind { smooth, turn_then_drive };

// "smooth" | "turn_then_drive"; throws std::invalid_argument naming the choices.
WheelControllerKind parse_wheel_controller(const std::string& name);
const char* to_string(WheelControllerKind kind);
std::vector<std::string> wheel_controller_names();

class WheelController {
  public:
    virtual ~WheelController() = default;
    // v_world: commanded velocity, m/s, world frame. heading_rad: the robot's
    // heading (counter-clockwise from +x). A command below the dead band
    // (1 mm/s, two Q5.11 LSBs) stops both wheels.
    virtual WheelCommand update(const Eigen::Vector2d& v_world, double heading_rad) = 0;
    // Forget any internal phase (a new run, a teleported robot).
    virtual void reset() {}
    virtual WheelControllerKind kind() const = 0;
};

std::unique_ptr<WheelController> make_wheel_controller(WheelControllerKind kind,
                                                       const world::RobotModel& model = {});

}  // namespace mrca::control
