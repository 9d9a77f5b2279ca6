// CORDIC, translate and rotate, as Xilinx CORDIC v6.0 (PG105) configures it
// for the thesis: cartesian X/Y and magnitude Fix16_14, phase Fix16_13
// radians, coarse rotation over the full circle, gain compensated.
// Bit-exact integer model; the RTL `cordic` is tested against it.
#pragma once

#include "tlm/fixed/formats.hpp"

namespace mrca::golden {

struct CordicParams {
    // Micro-rotations after the coarse (quadrant) rotation.
    unsigned iterations = 16;
    // Extra fractional bits carried by the internal X/Y/Z registers.
    unsigned guard_bits = 13;
    // Fold the input into [-pi/2, pi/2] first, so the whole circle converges.
    bool coarse_rotation = true;
    // Multiply by 1/K (the CORDIC gain) so outputs are true magnitudes.
    bool gain_compensation = true;
};

// Translate (vectoring): (x, y) -> magnitude = |(x, y)|, phase = atan2(y, x).
// Inputs should lie in [-1, 1]; atan2(0, 0) is 0.
struct CordicTranslateOut {
    fixed::Fix16_14 magnitude;
    fixed::Fix16_13 phase;
    bool overflow = false;  // magnitude did not fit Fix16_14 (inputs out of range)
};
CordicTranslateOut cordic_translate(fixed::Fix16_14 x, fixed::Fix16_14 y, const CordicParams& p = {});

// Rotate: (x, y) rotated by phase (radians, [-pi, pi]). Polar to rectangular is
// x = magnitude, y = 0.
struct CordicRotateOut {
    fixed::Fix16_14 x;
    fixed::Fix16_14 y;
    bool overflow = false;  // a result did not fit Fix16_14
};
CordicRotateOut cordic_rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase,
                              const CordicParams& p = {});

// The CORDIC channels a block talks to. Golden blocks call the functions above
// directly; timed blocks send transactions to a cordic unit instead.
class CordicPort {
  public:
    virtual ~CordicPort() = default;
    virtual CordicTranslateOut translate(fixed::Fix16_14 x, fixed::Fix16_14 y) = 0;
    virtual CordicRotateOut rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase) = 0;
};

class GoldenCordic final : public CordicPort {
  public:
    explicit GoldenCordic(CordicParams p = {}) : p_(p) {}
    CordicTranslateOut translate(fixed::Fix16_14 x, fixed::Fix16_14 y) override {
        return cordic_translate(x, y, p_);
    }
    CordicRotateOut rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase) override {
        return cordic_rotate(x, y, phase, p_);
    }

  private:
    CordicParams p_;
};

}  // namespace mrca::golden
