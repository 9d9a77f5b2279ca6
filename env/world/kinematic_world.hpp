// The kinematic world (docs/world.md "The kinematic world"): every robot is a
// holonomic disc of the robot's footprint radius (RobotModel::circumradius_m,
// the circle the ODE robot fits in) that moves at exactly its commanded
// velocity, clipped to the robot's top speed, from the physics step after the
// command to the next one. No inertia, no wheels, no pushing: discs pass
// through each other, and every overlap is a contact (centre distance below
// the footprint). An episode opens on the first step a pair overlaps and
// closes on the first step it does not, so a pair counts once per encounter.
// Orders of magnitude cheaper than ODE; deterministic.
#pragma once

#include <vector>

#include "env/world/contact_log.hpp"
#include "env/world/pair_list.hpp"
#include "env/world/physics.hpp"

namespace mrca::world {

class KinematicWorld final : public Physics {
  public:
    explicit KinematicWorld(double step_s, const RobotModel& robot = {}, double floor_half_m = 12.5);

    WorldKind kind() const override { return WorldKind::kinematic; }
    bool holds_velocity_between_commands() const override { return true; }
    int add_robot(double x, double y, double heading_rad, double forward_speed_m_s) override;
    void add_marker(double x, double y, int robot) override { markers_.push_back({robot, x, y}); }
    DriveResult drive(int id, double vx, double vy) override;
    void step() override;
    RobotPose pose(int id) const override;
    bool on_floor(int id) const override;
    const ContactLog& contacts() const override { return monitor_.log(); }
    double time() const override { return static_cast<double>(steps_) * step_s_; }
    uint64_t steps() const override { return steps_; }
    const RobotModel& robot() const override { return robot_; }

    double radius_m() const { return 0.5 * footprint_; }
    const std::vector<TargetMarker>& markers() const { return markers_; }

  private:
    struct Disc {
        double x = 0, y = 0, vx = 0, vy = 0, heading = 0;
        double cmd_vx = 0, cmd_vy = 0;  // the last drive() command, before clipping
        bool have_cmd = false, cmd_clipped = false;
    };
    const Disc& disc(int id) const;
    void detect_overlaps();

    double step_s_;
    RobotModel robot_;
    double floor_half_;
    double footprint_, top_speed_;
    std::vector<Disc> discs_;
    std::vector<TargetMarker> markers_;
    ContactMonitor monitor_{0.0};  // no debounce: separated discs end their episode
    PairList near_;
    std::vector<double> xs_, ys_, reach_;
    uint64_t steps_ = 0;
};

}  // namespace mrca::world
