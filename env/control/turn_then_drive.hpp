// The thesis' wheel controller (section 3.3.1, Appendix A.7): turn towards
// the commanded direction by stopping the inner wheel and running the outer
// one at full speed (a pivot about the stopped wheel), then drive straight
// with both wheels at |v| / r.
//
// The thesis turns open loop for t = axle * psi / (r * 15.7) and assumes the
// turn was exact; here the turn is closed on the measured heading: pivot while
// the error exceeds `start_turn_rad` (entered) until it is below
// `aligned_rad` (left), drive straight otherwise.
//
// The outer wheel runs at full speed (the thesis' 15.7 rad/s) until the error
// is inside `slow_zone_rad`, then proportionally slower. Why: the motors have
// finite torque, so when the pivot ends the stopped inner wheel needs ~0.15 s
// to reach driving speed while the outer one keeps turning the robot. From a
// full-speed pivot that overshoots by ~10 degrees, more than the 5 degrees that
// start the next turn, and the robot wobbles from turn to turn (measured: a
// 20 degree command change took five turns and 1.3 s to settle). Ending the
// pivot slowly leaves nothing to overshoot. The speed is also capped so that
// one `update_period_s` cannot turn past the target when update() is called
// slowly (the thesis' t formula solved for the speed).
#pragma once

#include "env/control/wheel_controller.hpp"

namespace mrca::control {

struct TurnThenDriveParams {
    double start_turn_rad = 0.0872664626;  // 5 degrees
    double aligned_rad = 0.0087266463;     // 0.5 degrees
    double slow_zone_rad = 0.3490658504;   // 20 degrees
    double update_period_s = 0.001;        // how often update() is called
    double deadband_m_s = 1e-3;
};

class TurnThenDrive final : public WheelController {
  public:
    explicit TurnThenDrive(const world::RobotModel& model = {}, TurnThenDriveParams params = {});
    WheelCommand update(const Eigen::Vector2d& v_world, double heading_rad) override;
    void reset() override { turning_ = false; }
    WheelControllerKind kind() const override { return WheelControllerKind::turn_then_drive; }
    bool turning() const { return turning_; }

  private:
    DiffDrive drive_;
    TurnThenDriveParams p_;
    bool turning_ = false;
};

}  // namespace mrca::control
