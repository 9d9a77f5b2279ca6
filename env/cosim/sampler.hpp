// What the world sends the accelerator (docs/closed_loop.md): a robot's
// physical state at a control-period boundary, quantised to the Q5.11 words
// of the world port (tlm/system/step_payload.hpp). No SystemC, no ODE.
#pragma once

#include <cstdint>

#include "tlm/golden/robot_controller.hpp"

namespace mrca::cosim {

// A robot's state in physical units: metres, m/s, m/s^2.
struct PhysicalState {
    double x = 0, y = 0;    // pose point (axle midpoint)
    double vx = 0, vy = 0;  // velocity of the pose point
    double ax = 0, ay = 0;  // measured (velocity change over the last period) or the scenario's constant
    double tx = 0, ty = 0;  // target
};

// Rounds every field to the nearest Q5.11 value (ties away from zero) and
// saturates to [-16, 16 - 1/2048]. Adds one to *saturations for every field
// (x, y, vx, vy, ax, ay, tx, ty) that had to saturate (NaN counts: it becomes 0).
// free_steps is carried from the robot's previous command.
golden::RobotState quantise(const PhysicalState& s, uint16_t free_steps, uint64_t* saturations);

// The acceleration estimate of one axis: (v_now - v_before) / period.
inline double finite_difference(double v_now, double v_before, double period_s) {
    return (v_now - v_before) / period_s;
}

}  // namespace mrca::cosim
