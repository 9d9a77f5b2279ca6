// Update unit (UM, thesis 3.2.1): predicts a robot's state t ahead under
// constant acceleration.
//   at  = (a * t) >> f
//   v'  = v + at
//   r'  = r + ((v * t) >> f) + (((at >> 1) * t) >> f)
// where f = t_frac_bits and every >> is arithmetic (floor). With f = 0 this is
// the thesis' v' = v + a t, r' = r + v t + (a t >> 1) t. Intermediates are
// exact (at most 48 bits); only the four results saturate to Q5.11.
#pragma once

#include <cstdint>

#include "tlm/fixed/formats.hpp"

namespace mrca::golden {

struct UpdateUnitIn {
    fixed::Q5_11 x, y;    // position, m
    fixed::Q5_11 vx, vy;  // velocity, m/s
    fixed::Q5_11 ax, ay;  // acceleration, m/s^2
    uint16_t t = 1;       // prediction time, unsigned with t_frac_bits fractional bits, s
};

struct UpdateUnitOut {
    fixed::Q5_11 xnew, ynew, vxnew, vynew;
    bool overflow = false;  // a result saturated
};

struct UpdateUnitParams {
    unsigned t_frac_bits = 0;  // thesis: raw t = 1 means 1 s
};

UpdateUnitOut update_unit(const UpdateUnitIn& in, const UpdateUnitParams& p = {});

}  // namespace mrca::golden
