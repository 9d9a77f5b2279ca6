// The default wheel controller: track the commanded heading while driving.
//   e = wrap(atan2(vy, vx) - heading)
//   v = min(|v_cmd|, top speed) * max(cos e, 0)   (never backwards; stands and
//                                                  turns when e > 90 degrees)
//   omega = k * e
// then DiffDrive scales both wheels together if one exceeds the limit.
#pragma once

#include "env/control/wheel_controller.hpp"

namespace mrca::control {

struct SmoothParams {
    // k: a heading error decays with 0.17 s. Measured (docs/world.md): no
    // overshoot for k = 2..12; lag behind a 90 degree command change 0.31 m at
    // k = 2, 0.19 at 4, 0.17 at 6, 0.15 at 12: little gain above 6.
    double heading_gain_per_s = 6.0;
    double deadband_m_s = 1e-3;
};

class SmoothController final : public WheelController {
  public:
    explicit SmoothController(const world::RobotModel& model = {}, SmoothParams params = {});
    WheelCommand update(const Eigen::Vector2d& v_world, double heading_rad) override;
    WheelControllerKind kind() const override { return WheelControllerKind::smooth; }

  private:
    DiffDrive drive_;
    SmoothParams p_;
};

}  // namespace mrca::control
