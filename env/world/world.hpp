// The ODE robot world (docs/world.md): a floor, N
// differential-drive robots with motorised wheels, target markers, and the
// contact monitor. No ODE type appears here, so the SystemC side can include
// it without ODE's headers.
//
// Units: metres, seconds, radians, rad/s; world frame x, y on the floor, z up;
// headings counter-clockwise from +x. Robots are numbered 0, 1, ... in the
// order add_robot() was called (scenario ids are the caller's business).
//
// Deterministic: the same sequence of calls gives bit-identical states (the
// stepper is ODE's exact dWorldStep, nothing depends on the clock, addresses or
// another world in the same process).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "env/world/contact_log.hpp"
#include "env/world/robot_model.hpp"

namespace mrca::world {

// Friction and softness of the contacts (docs/world.md).
struct ContactParams {
    double wheel_mu = 1.0;    // rubber on floor; Coulomb friction scaled by the normal force
    double caster_mu = 0.0;   // casters roll in every direction: no friction
    double chassis_mu = 0.5;  // a tipped chassis on the floor
    double robot_mu = 0.3;    // robot against robot (plastic on plastic)
    double soft_erp = 0.2;
    double soft_cfm = 1e-5;
    int max_points_per_pair = 8;
};

struct WorldParams {
    double step_s = 0.001;  // physics step
    double gravity_m_s2 = 9.81;
    double floor_half_m = 12.5;  // the floor is 25 m x 25 m, centred at the origin
    RobotModel robot;
    ContactParams contact;
    // A robot pair apart for longer than this ends a contact event (contact_log.hpp).
    double contact_debounce_s = 0.02;
};

struct RobotPose {
    double x = 0, y = 0;         // axle midpoint on the floor, m
    double heading_rad = 0;      // chassis +x, counter-clockwise from world +x, in (-pi, pi]
    double vx = 0, vy = 0;       // velocity of the axle midpoint, m/s
    double omega_rad_s = 0;      // yaw rate, counter-clockwise positive
    double tilt_rad = 0;         // angle between chassis z and world z (0 = upright)
};

struct WheelState {
    double commanded_left_rad_s = 0, commanded_right_rad_s = 0;  // after clipping
    double left_rad_s = 0, right_rad_s = 0;  // measured hinge rates; + rolls the robot forward
    uint64_t clip_count = 0;                 // set_wheel_speeds calls that had to clip
};

// A target marker: drawn by the plots, invisible to the physics.
struct TargetMarker {
    int robot = -1;  // the robot it belongs to, or -1
    double x = 0, y = 0;
};

class World {
  public:
    explicit World(const WorldParams& params = {});
    ~World();
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    // Places a robot on the floor at (x, y), facing heading_rad, rolling forward
    // at forward_speed_m_s (clipped to the top speed; the motors are set to
    // hold it). Returns its index. Throws std::invalid_argument for a
    // non-finite argument.
    int add_robot(double x, double y, double heading_rad, double forward_speed_m_s = 0.0);
    int add_marker(double x, double y, int robot = -1);

    // Motor targets of robot `id`'s wheels, rad/s, positive = forward. Each is
    // clipped to +-max_wheel_speed_rad_s (a NaN counts as 0); returns true and
    // counts when it had to clip. Throws std::out_of_range for a bad id.
    bool set_wheel_speeds(int id, double left_rad_s, double right_rad_s);

    // One physics step of params().step_s: collision, contact joints, the
    // contact monitor, integration.
    void step();
    // Steps until time() has advanced by `seconds` (rounded to whole steps).
    void step_for(double seconds);

    RobotPose pose(int id) const;
    WheelState wheels(int id) const;
    // Whether the robot's pose point is on the 25 m floor (the ODE plane is
    // infinite, so a robot that leaves the square keeps driving: callers report it).
    bool on_floor(int id) const;

    const ContactLog& contacts() const;
    double time() const;     // sim time, s: steps() * step_s
    uint64_t steps() const;
    int robot_count() const;
    uint64_t wheel_clip_count() const;  // over all robots
    // ODE solver messages (recoverable notes) so far, in this process.
    static uint64_t solver_messages();
    const std::vector<TargetMarker>& markers() const;
    const WorldParams& params() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mrca::world
