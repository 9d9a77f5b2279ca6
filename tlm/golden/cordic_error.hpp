// The error of the golden CORDIC's results against double precision, in LSB
// of their output formats (docs/cordic.md "Measured error"): the CORDIC error
// bench (regress/bench/cordic_error.cpp) and the handoff package's datasheet
// (app/spec.cpp) measure it the same way.
#pragma once

#include "tlm/golden/cordic.hpp"

namespace mrca::golden {

// |phase_raw / 2^13 - exact_rad| in Fix16_13 LSB, modulo 2 pi (+pi and -pi
// are the same angle).
double cordic_phase_error_lsb(int phase_raw, double exact_rad);

// Translate of raw Fix16_14 (x, y): magnitude error (Fix16_14 LSB) against
// hypot and phase error (Fix16_13 LSB) against atan2. `out`, if given, gets
// the result.
struct CordicTranslateError {
    double magnitude_lsb;
    double phase_lsb;
};
CordicTranslateError cordic_translate_error(int x, int y, const CordicParams& p, CordicTranslateOut* out = nullptr);

// Rotate of raw Fix16_14 (x, y) by raw Fix16_13 phase: the larger of the x
// and y errors (Fix16_14 LSB) against cos/sin.
double cordic_rotate_error(int x, int y, int phase, const CordicParams& p, CordicRotateOut* out = nullptr);

}  // namespace mrca::golden
