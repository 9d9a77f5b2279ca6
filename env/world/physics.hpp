// The robot world as the closed loop sees it (docs/world.md "Worlds"): N
// robots that take a commanded world-frame velocity every physics step and
// report their poses and robot-robot contacts. Two implementations: the ODE
// world with its wheel controllers (OdePhysics, the default) and holonomic
// discs (KinematicWorld). The closed loop, the summary and the trajectories
// only ever see this interface, so they cannot depend on which world ran.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "env/control/wheel_controller.hpp"
#include "env/world/contact_log.hpp"
#include "env/world/robot_model.hpp"
#include "env/world/world.hpp"

namespace mrca::world {

enum class WorldKind { ode, kinematic };

// "ode" | "kinematic"; throws std::invalid_argument naming the choices.
WorldKind parse_world_kind(const std::string& name);
const char* to_string(WorldKind kind);
std::vector<std::string> world_kind_names();

// What one drive() call had to clip.
struct DriveResult {
    bool clipped = false;     // the command was faster than the robot (wheel controller or disc limit)
    bool motor_clip = false;  // the world itself clipped a wheel speed (ODE motors; never for discs)
};

class Physics {
  public:
    virtual ~Physics() = default;
    virtual WorldKind kind() const = 0;
    // Whether a robot keeps its velocity exactly between two commands (the
    // discs): then its acceleration at a sample is zero, and the velocity
    // change over the last period is the last command's step, not an
    // acceleration that goes on (docs/closed_loop.md "Sampling").
    virtual bool holds_velocity_between_commands() const = 0;

    // A robot on the floor at (x, y), facing heading_rad, moving forward at
    // forward_speed_m_s (clipped to the top speed). Returns its index.
    virtual int add_robot(double x, double y, double heading_rad, double forward_speed_m_s) = 0;
    virtual void add_marker(double x, double y, int robot) = 0;
    // The commanded world-frame velocity of robot `id` for the next step().
    // Called once per robot per physics step, before step().
    virtual DriveResult drive(int id, double vx, double vy) = 0;
    // One physics step (params step_s).
    virtual void step() = 0;

    virtual RobotPose pose(int id) const = 0;
    virtual bool on_floor(int id) const = 0;
    // Robot-robot contact episodes: ODE contact joints, or disc overlaps.
    virtual const ContactLog& contacts() const = 0;
    virtual double time() const = 0;  // steps() * step_s
    virtual uint64_t steps() const = 0;
    virtual const RobotModel& robot() const = 0;
};

// The world of `kind` with a physics step of step_s; `wheels` is the wheel
// controller of every robot in the ODE world (the discs have no wheels).
std::unique_ptr<Physics> make_physics(WorldKind kind, double step_s, control::WheelControllerKind wheels);

}  // namespace mrca::world
