// Number formats of the accelerator (docs/design.md, Number formats).
//
// Every value that crosses a block boundary has one of these types. They hold
// the raw two's complement integer the hardware carries; converting to or from
// physical units (metres, seconds, radians) is always an explicit call, and
// there is no implicit conversion between two formats. Results that leave
// their format saturate and raise an Overflow flag: nothing wraps silently.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace mrca::fixed {

// Sticky flag: raised by any operation that had to saturate. Blocks OR it into
// the `overflow` bit of their result, and the reports count it.
class Overflow {
  public:
    void raise() { raised_ = true; }
    bool raised() const { return raised_; }
    explicit operator bool() const { return raised_; }

  private:
    bool raised_ = false;
};

// The collision unit's products need up to 68 bits (docs/design.md, Number formats).
using Wide = __int128;

// Arithmetic right shift, rounding towards minus infinity, for any sign.
// (C++17 leaves >> of negative values implementation-defined; this is not.)
constexpr int64_t asr(int64_t v, unsigned n) {
    if (n == 0) return v;
    if (n >= 63) return v < 0 ? -1 : 0;
    return v >= 0 ? (v >> n) : -((-(v + 1)) >> n) - 1;
}
constexpr Wide asr(Wide v, unsigned n) {
    if (n == 0) return v;
    if (n >= 127) return v < 0 ? -1 : 0;
    return v >= 0 ? (v >> n) : -((-(v + 1)) >> n) - 1;
}

// Clamp an exact integer into [lo, hi], raising ovf when it had to clip.
constexpr int64_t clamp_raise(int64_t v, int64_t lo, int64_t hi, Overflow& ovf) {
    if (v < lo) { ovf.raise(); return lo; }
    if (v > hi) { ovf.raise(); return hi; }
    return v;
}

constexpr int16_t saturate_int16(int64_t v, Overflow& ovf) {
    return static_cast<int16_t>(clamp_raise(v, INT16_MIN, INT16_MAX, ovf));
}

// Round a real number to the nearest integer (ties away from zero) and clamp it
// into [lo, hi]; a NaN maps to 0 and raises ovf, like any other unrepresentable input.
inline int64_t real_to_raw(double scaled, int64_t lo, int64_t hi, Overflow& ovf) {
    if (std::isnan(scaled)) { ovf.raise(); return 0; }
    if (scaled < static_cast<double>(lo)) { ovf.raise(); return lo; }
    if (scaled > static_cast<double>(hi)) { ovf.raise(); return hi; }
    return static_cast<int64_t>(std::llround(scaled));
}

// A 16-bit two's complement fixed-point number with FracBits fractional bits.
// Tag keeps formats with equal widths apart (Q5.11 metres are not radians).
template <int FracBits, class Tag>
class Fix16 {
  public:
    static constexpr int frac_bits = FracBits;
    static constexpr int16_t raw_min = INT16_MIN;
    static constexpr int16_t raw_max = INT16_MAX;
    static constexpr double one = static_cast<double>(1 << FracBits);

    constexpr Fix16() = default;
    static constexpr Fix16 from_raw(int16_t raw) { Fix16 f; f.raw_ = raw; return f; }
    // An exact integer result of the datapath, saturated into 16 bits.
    static constexpr Fix16 saturate(int64_t raw, Overflow& ovf) {
        return from_raw(saturate_int16(raw, ovf));
    }
    // A real value in the format's unit, rounded to nearest and saturated.
    static Fix16 from_real(double value, Overflow& ovf) {
        return from_raw(static_cast<int16_t>(real_to_raw(value * one, raw_min, raw_max, ovf)));
    }

    constexpr int16_t raw() const { return raw_; }
    constexpr double to_real() const { return raw_ / one; }

    friend constexpr bool operator==(Fix16 a, Fix16 b) { return a.raw_ == b.raw_; }
    friend constexpr bool operator!=(Fix16 a, Fix16 b) { return a.raw_ != b.raw_; }

  private:
    int16_t raw_ = 0;
};

struct Q5_11Tag {};
struct Fix16_14Tag {};
struct Fix16_13Tag {};

// Positions (m), velocities (m/s), accelerations (m/s^2): Q5.11, 1.0 = 2048,
// range [-16, 16).
using Q5_11 = Fix16<11, Q5_11Tag>;
// CORDIC cartesian X/Y and magnitude (PG105 Fix16_14, "1QN"): 1.0 = 16384.
// Inputs of the CORDIC must lie in [-1, 1]; a magnitude may reach sqrt(2).
using Fix16_14 = Fix16<14, Fix16_14Tag>;
// CORDIC phase in radians (PG105 Fix16_13, "2QN"): 1.0 rad = 8192, range [-pi, pi].
using Fix16_13 = Fix16<13, Fix16_13Tag>;

inline Q5_11 metres(double m, Overflow& ovf) { return Q5_11::from_real(m, ovf); }
inline Fix16_13 radians(double r, Overflow& ovf) { return Fix16_13::from_real(r, ovf); }

// pi in Fix16_13, rounded to nearest: the phase range is [-kPiRaw, kPiRaw].
constexpr int16_t kPiRaw = 25736;
// pi/2 in Fix16_13 (12868): a quarter turn.
constexpr int16_t kQuarterTurnRaw = kPiRaw / 2;

// Velocity selector boundary (thesis section 3.2.3): Q5.11 -> Fix16_14 is a
// left shift by 3, so only |v| <= 1 m/s fits the CORDIC's [-1, 1]. Larger
// inputs saturate to +-1.0 and raise ovf.
constexpr Fix16_14 to_cordic(Q5_11 v, Overflow& ovf) {
    return Fix16_14::from_raw(static_cast<int16_t>(
        clamp_raise(static_cast<int64_t>(v.raw()) * 8, -16384, 16384, ovf)));
}
// Back from Fix16_14 to Q5.11: drop 3 fractional bits, rounding to nearest
// (half up), as the thesis' real-valued conversion rounds. Always fits.
constexpr Q5_11 from_cordic(Fix16_14 v) {
    return Q5_11::from_raw(static_cast<int16_t>(asr(static_cast<int64_t>(v.raw()) + 4, 3)));
}

// Squared combined radius of the collision unit: unsigned 32-bit Q10.22 in m^2
// (thesis 0x318FC = 0.0484 m^2 for R = 0.22 m).
class Q10_22 {
  public:
    static constexpr int frac_bits = 22;
    static constexpr double one = 4194304.0;

    constexpr Q10_22() = default;
    static constexpr Q10_22 from_raw(uint32_t raw) { Q10_22 q; q.raw_ = raw; return q; }
    // R^2 of a combined radius R in metres, truncated like the thesis' constant
    // (0.22 m -> 0x318FC); saturates and raises ovf beyond the 32-bit range.
    static Q10_22 from_radius(double r_m, Overflow& ovf) {
        double scaled = r_m * r_m * one;
        if (std::isnan(scaled)) { ovf.raise(); return from_raw(0); }
        if (scaled >= 4294967295.0) { ovf.raise(); return from_raw(UINT32_MAX); }
        return from_raw(static_cast<uint32_t>(std::floor(scaled)));
    }
    constexpr uint32_t raw() const { return raw_; }
    constexpr double to_real() const { return raw_ / one; }
    friend constexpr bool operator==(Q10_22 a, Q10_22 b) { return a.raw_ == b.raw_; }

  private:
    uint32_t raw_ = 0;
};

// A duration in seconds as unsigned Q8.8 (1.0 s = 256), for the collision
// horizon tau. Range [0, 256) s.
class Seconds_Q8_8 {
  public:
    static constexpr int frac_bits = 8;
    static constexpr double one = 256.0;
    constexpr Seconds_Q8_8() = default;
    static constexpr Seconds_Q8_8 from_raw(uint16_t raw) { Seconds_Q8_8 s; s.raw_ = raw; return s; }
    static Seconds_Q8_8 from_seconds(double s, Overflow& ovf) {
        return from_raw(static_cast<uint16_t>(real_to_raw(s * one, 0, UINT16_MAX, ovf)));
    }
    constexpr uint16_t raw() const { return raw_; }
    constexpr double to_seconds() const { return raw_ / one; }

  private:
    uint16_t raw_ = 0;
};

// Decimal text of a Wide value (for JSON output and messages).
std::string to_string(Wide v);

}  // namespace mrca::fixed
