#include "tlm/golden/cordic_error.hpp"

#include <cmath>
#include <cstdint>

namespace mrca::golden {

namespace {

constexpr double kPhOne = 8192.0;  // Fix16_13
constexpr double kTwoPi = 6.283185307179586476925286766559;

fixed::Fix16_14 xy(int raw) { return fixed::Fix16_14::from_raw(static_cast<int16_t>(raw)); }

}  // namespace

double cordic_phase_error_lsb(int phase_raw, double exact_rad) {
    const double d = std::remainder(phase_raw / kPhOne - exact_rad, kTwoPi);
    return std::fabs(d) * kPhOne;
}

CordicTranslateError cordic_translate_error(int x, int y, const CordicParams& p, CordicTranslateOut* out) {
    const CordicTranslateOut r = cordic_translate(xy(x), xy(y), p);
    if (out) *out = r;
    return {std::fabs(r.magnitude.raw() - std::hypot(double(x), double(y))),
            cordic_phase_error_lsb(r.phase.raw(), std::atan2(double(y), double(x)))};
}

double cordic_rotate_error(int x, int y, int phase, const CordicParams& p, CordicRotateOut* out) {
    const CordicRotateOut r = cordic_rotate(xy(x), xy(y), fixed::Fix16_13::from_raw(static_cast<int16_t>(phase)), p);
    if (out) *out = r;
    const double t = phase / kPhOne;
    const double ex = x * std::cos(t) - y * std::sin(t);
    const double ey = x * std::sin(t) + y * std::cos(t);
    return std::fmax(std::fabs(r.x.raw() - ex), std::fabs(r.y.raw() - ey));
}

}  // namespace mrca::golden
