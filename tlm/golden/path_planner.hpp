// Target checker (thesis 3.2.7) and path planner (thesis 3.2.6).
//
// The path planner steers a robot towards its target: speed = min(v_max,
// gain * distance), heading = bearing of the target, optionally biased to the
// right (the rvo right-hand rule). It runs in two halves so that the
// controller can decide the bias in between:
//   direction(): target - position, normalised by a right shift so that it
//                fits the CORDIC's [-1, 1], translated to (distance, bearing);
//   velocity():  speed from the distance, heading = bearing - bias, rotated
//                to cartesian.
#pragma once

#include <cstdint>

#include "tlm/fixed/formats.hpp"
#include "tlm/golden/cordic.hpp"

namespace mrca::golden {

// |target - position| <= tolerance (Euclidean, exact integers).
bool target_reached(fixed::Q5_11 x, fixed::Q5_11 y, fixed::Q5_11 tx, fixed::Q5_11 ty,
                    fixed::Q5_11 tolerance);

struct PathPlannerParams {
    fixed::Q5_11 v_max = fixed::Q5_11::from_raw(819);     // 0.40 m/s; wheels top out at 0.42
    uint16_t gain_q8_8 = 256;                              // 1/s: speed = gain * distance near the target
    fixed::Fix16_13 bias = fixed::Fix16_13::from_raw(2860);  // 20 degrees, right-hand rule
    // 90 degrees: the rvo detour (robot_controller.hpp).
    fixed::Fix16_13 detour_bias = fixed::Fix16_13::from_raw(fixed::kQuarterTurnRaw);
};

struct PlannerDirection {
    int16_t dir_x = 0, dir_y = 0;  // (target - position) >> shift, Q5.11 scaled by 2^-shift
    unsigned shift = 0;            // normalisation shift, 0..5
    fixed::Fix16_14 distance;      // |target - position| * 2^-shift, m
    fixed::Fix16_13 bearing;       // atan2 of target - position, rad
    bool overflow = false;
};

// The first half without its CORDIC call: dir_x, dir_y and shift (distance
// and bearing left 0), which the right-hand rule needs before the translate.
PlannerDirection path_planner_offset(fixed::Q5_11 x, fixed::Q5_11 y, fixed::Q5_11 tx, fixed::Q5_11 ty);
// The translate's input for that offset: dir * 8, Fix16_14 in [-1, 1].
fixed::Fix16_14 planner_translate_input(int16_t dir);

PlannerDirection path_planner_direction(fixed::Q5_11 x, fixed::Q5_11 y, fixed::Q5_11 tx,
                                        fixed::Q5_11 ty, CordicPort& cordic);

struct PlannerVelocity {
    fixed::Q5_11 vx, vy;    // commanded velocity towards the target
    fixed::Fix16_14 speed;  // the same in polar form (for the rvo selector)
    fixed::Fix16_13 phase;
    bool overflow = false;
};

// bias: subtracted from the bearing (to the right): 0, `bias` or `detour_bias`.
PlannerVelocity path_planner_velocity(const PlannerDirection& d, fixed::Fix16_13 bias,
                                      const PathPlannerParams& p, CordicPort& cordic);

}  // namespace mrca::golden
