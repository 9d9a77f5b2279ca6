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
    double heading_gain_per_s = 4.0;  // k: a heading error decays with 0.25 s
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
