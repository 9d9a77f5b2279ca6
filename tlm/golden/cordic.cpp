// Bit-exact integer CORDIC (translate and rotate), see docs/cordic.md.
//
// Datapath, for F = 14 + guard_bits fractional bits in every internal register:
//   X, Y : Fix16_14 inputs shifted left by guard_bits (exact).
//   Z    : radians with F fractional bits (one bit finer than the Fix16_13
//          phase, plus the guard bits); the Fix16_13 input is shifted left by
//          guard_bits + 1 (exact).
//   constants (atan(2^-i), pi/4, pi/2, 3pi/4, pi, 2pi) are stored with 60
//          fractional bits and rounded to nearest to F bits.
//   micro-rotation i: X -/+= Y >>> i, Y +/-= X >>> i, Z -/+= atan(2^-i) at F bits,
//          where >>> is the arithmetic (floor) shift of the hardware.
//   gain compensation: X * round(2^32 / K(n)) (an unsigned Q0.32 constant,
//          K(n) = prod_{i<n} sqrt(1 + 2^-2i)), product exact in 128 bits.
//   outputs: one rounding to nearest (ties away from zero) from the exact
//          internal value to the output format, then saturation into int16
//          with the overflow flag.
// No floating point anywhere: every constant below is a literal integer,
// generated with 60-digit arithmetic (mpmath) offline.
#include "tlm/golden/cordic.hpp"

#include <algorithm>
#include <cstdint>

namespace mrca::golden {
namespace {

using fixed::Wide;
using fixed::asr;

// Largest parameters the tables and the 64-bit registers support; larger
// requests are clamped to these (deterministic, documented in docs/cordic.md).
constexpr unsigned kMaxIterations = 48;
constexpr unsigned kMaxGuardBits = 32;

constexpr unsigned kXyFrac = 14;     // Fix16_14
constexpr unsigned kPhaseFrac = 13;  // Fix16_13
constexpr unsigned kConstFrac = 60;  // fractional bits of the constant tables
constexpr unsigned kInvGainFrac = 32;

// atan(2^-i) * 2^60, rounded to nearest, i = 0..47.
constexpr int64_t kAtan60[kMaxIterations] = {
    INT64_C(905502432259640355),  // i = 0
    INT64_C(534549298976576474),  // i = 1
    INT64_C(282441168888798124),  // i = 2
    INT64_C(143371547418228444),  // i = 3
    INT64_C(71963988336308046),  // i = 4
    INT64_C(36017075762092179),  // i = 5
    INT64_C(18012932708689205),  // i = 6
    INT64_C(9007016009513623),  // i = 7
    INT64_C(4503576721087964),  // i = 8
    INT64_C(2251796950380271),  // i = 9
    INT64_C(1125899548928887),  // i = 10
    INT64_C(562949908682076),  // i = 11
    INT64_C(281474971118251),  // i = 12
    INT64_C(140737487656277),  // i = 13
    INT64_C(70368744090283),  // i = 14
    INT64_C(35184372077909),  // i = 15
    INT64_C(17592186043051),  // i = 16
    INT64_C(8796093022037),  // i = 17
    INT64_C(4398046511083),  // i = 18
    INT64_C(2199023255549),  // i = 19
    INT64_C(1099511627776),  // i = 20
    INT64_C(549755813888),  // i = 21
    INT64_C(274877906944),  // i = 22
    INT64_C(137438953472),  // i = 23
    INT64_C(68719476736),  // i = 24
    INT64_C(34359738368),  // i = 25
    INT64_C(17179869184),  // i = 26
    INT64_C(8589934592),  // i = 27
    INT64_C(4294967296),  // i = 28
    INT64_C(2147483648),  // i = 29
    INT64_C(1073741824),  // i = 30
    INT64_C(536870912),  // i = 31
    INT64_C(268435456),  // i = 32
    INT64_C(134217728),  // i = 33
    INT64_C(67108864),  // i = 34
    INT64_C(33554432),  // i = 35
    INT64_C(16777216),  // i = 36
    INT64_C(8388608),  // i = 37
    INT64_C(4194304),  // i = 38
    INT64_C(2097152),  // i = 39
    INT64_C(1048576),  // i = 40
    INT64_C(524288),  // i = 41
    INT64_C(262144),  // i = 42
    INT64_C(131072),  // i = 43
    INT64_C(65536),  // i = 44
    INT64_C(32768),  // i = 45
    INT64_C(16384),  // i = 46
    INT64_C(8192),  // i = 47
};

// 1/K(n) * 2^32, K(n) = prod_{i<n} sqrt(1 + 2^-2i), rounded to nearest,
// n = 0..48 (n = 0 is 1.0, no micro-rotation). Constant from n = 17 on.
constexpr int64_t kInvGain32[kMaxIterations + 1] = {
    INT64_C(4294967296),  // n = 0, 1/K = 1.0
    INT64_C(3037000500),  // n = 1, 1/K = 0.707106781187
    INT64_C(2716375826),  // n = 2, 1/K = 0.632455532034
    INT64_C(2635271635),  // n = 3, 1/K = 0.613571991078
    INT64_C(2614921743),  // n = 4, 1/K = 0.608833912518
    INT64_C(2609829388),  // n = 5, 1/K = 0.607648256256
    INT64_C(2608555990),  // n = 6, 1/K = 0.607351770141
    INT64_C(2608237621),  // n = 7, 1/K = 0.607277644094
    INT64_C(2608158028),  // n = 8, 1/K = 0.607259112299
    INT64_C(2608138129),  // n = 9, 1/K = 0.607254479333
    INT64_C(2608133154),  // n = 10, 1/K = 0.60725332109
    INT64_C(2608131911),  // n = 11, 1/K = 0.607253031529
    INT64_C(2608131600),  // n = 12, 1/K = 0.607252959139
    INT64_C(2608131522),  // n = 13, 1/K = 0.607252941041
    INT64_C(2608131503),  // n = 14, 1/K = 0.607252936517
    INT64_C(2608131498),  // n = 15, 1/K = 0.607252935386
    INT64_C(2608131497),  // n = 16, 1/K = 0.607252935103
    INT64_C(2608131496),  // n = 17, 1/K = 0.607252935032
    INT64_C(2608131496),  // n = 18, 1/K = 0.607252935015
    INT64_C(2608131496),  // n = 19, 1/K = 0.60725293501
    INT64_C(2608131496),  // n = 20, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 21, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 22, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 23, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 24, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 25, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 26, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 27, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 28, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 29, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 30, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 31, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 32, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 33, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 34, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 35, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 36, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 37, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 38, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 39, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 40, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 41, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 42, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 43, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 44, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 45, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 46, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 47, 1/K = 0.607252935009
    INT64_C(2608131496),  // n = 48, 1/K = 0.607252935009
};

// Angles * 2^60, rounded to nearest.
constexpr int64_t kQuarterPi60 = INT64_C(905502432259640355);
constexpr int64_t kHalfPi60 = INT64_C(1811004864519280711);
constexpr int64_t kThreeQuarterPi60 = INT64_C(2716507296778921066);
constexpr int64_t kPi60 = INT64_C(3622009729038561421);
constexpr int64_t kTwoPi60 = INT64_C(7244019458077122842);

// A non-negative 2^-60 constant rounded to nearest at 2^-f (f <= 60).
constexpr int64_t at_frac(int64_t c60, unsigned f) {
    const unsigned s = kConstFrac - f;
    if (s == 0) return c60;
    return (c60 + (INT64_C(1) << (s - 1))) >> s;
}

// v / 2^s rounded to nearest, ties away from zero (symmetric in sign).
constexpr Wide round_shift(Wide v, unsigned s) {
    if (s == 0) return v;
    const Wide half = static_cast<Wide>(1) << (s - 1);
    return v >= 0 ? (v + half) >> s : -((-v + half) >> s);
}

struct Shape {
    unsigned n;  // micro-rotations
    unsigned g;  // guard bits
    unsigned f;  // fractional bits of X, Y, Z = 14 + g
};

Shape shape_of(const CordicParams& p) {
    Shape s{};
    s.n = std::min(p.iterations, kMaxIterations);
    s.g = std::min(p.guard_bits, kMaxGuardBits);
    s.f = kXyFrac + s.g;
    return s;
}

// Internal X (F fractional bits) -> Fix16_14 raw, optionally gain compensated.
// Exact until this single rounding; not yet saturated.
Wide xy_out(int64_t v, const Shape& s, bool compensate) {
    if (!compensate) return round_shift(v, s.g);
    return round_shift(static_cast<Wide>(v) * kInvGain32[s.n], s.g + kInvGainFrac);
}

int16_t saturate(Wide v, fixed::Overflow& ovf) {
    // |v| is far below 2^62 for every supported shape (|X| < 2^50).
    return fixed::saturate_int16(static_cast<int64_t>(v), ovf);
}

}  // namespace

CordicTranslateOut cordic_translate(fixed::Fix16_14 x, fixed::Fix16_14 y, const CordicParams& p) {
    CordicTranslateOut out;
    // atan2(0, 0) is defined as 0 (a zero detector in hardware); the
    // micro-rotations alone would drift to -1.74 rad.
    if (x.raw() == 0 && y.raw() == 0) return out;

    const Shape s = shape_of(p);
    int64_t X = static_cast<int64_t>(x.raw()) * (INT64_C(1) << s.g);
    int64_t Y = static_cast<int64_t>(y.raw()) * (INT64_C(1) << s.g);
    // Coarse rotation: bring the vector into the first quadrant (X >= 0,
    // Y >= 0), as PG105's coarse stage does, here by reflection; it is undone
    // on the phase at the end (pi - Z for x < 0, then -Z for y < 0), so the
    // phase is exactly odd in y and the magnitude equal in all quadrants.
    const bool neg_x = p.coarse_rotation && X < 0;
    const bool neg_y = p.coarse_rotation && Y < 0;
    if (neg_x) X = -X;
    if (neg_y) Y = -Y;

    int64_t Z = 0;
    for (unsigned i = 0; i < s.n; ++i) {
        const int64_t a = at_frac(kAtan60[i], s.f);
        const int64_t dx = asr(Y, i);
        const int64_t dy = asr(X, i);
        if (Y >= 0) {  // rotate clockwise towards the +x axis
            X += dx;
            Y -= dy;
            Z += a;
        } else {
            X -= dx;
            Y += dy;
            Z -= a;
        }
    }
    if (neg_x) Z = at_frac(kPi60, s.f) - Z;
    if (neg_y) Z = -Z;

    fixed::Overflow ovf;
    out.magnitude = fixed::Fix16_14::from_raw(saturate(xy_out(X, s, p.gain_compensation), ovf));
    // The phase range is [-kPiRaw, kPiRaw] by convention: a result that rounds
    // just beyond it (never more than the algorithm's error) is clamped to it
    // and is not an overflow.
    const Wide ph = round_shift(Z, s.f - kPhaseFrac);
    out.phase = fixed::Fix16_13::from_raw(static_cast<int16_t>(
        std::clamp<Wide>(ph, -static_cast<Wide>(fixed::kPiRaw), static_cast<Wide>(fixed::kPiRaw))));
    out.overflow = ovf.raised();
    return out;
}

CordicRotateOut cordic_rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase,
                              const CordicParams& p) {
    const Shape s = shape_of(p);
    int64_t X = static_cast<int64_t>(x.raw()) * (INT64_C(1) << s.g);
    int64_t Y = static_cast<int64_t>(y.raw()) * (INT64_C(1) << s.g);
    int64_t Z = static_cast<int64_t>(phase.raw()) * (INT64_C(1) << (s.f - kPhaseFrac));

    // Phase inputs beyond [-kPiRaw, kPiRaw] (int16 reaches +-4 rad) are
    // wrapped once by 2 pi; one wrap always lands inside (-pi, pi).
    if (phase.raw() > fixed::kPiRaw) Z -= at_frac(kTwoPi60, s.f);
    if (phase.raw() < -fixed::kPiRaw) Z += at_frac(kTwoPi60, s.f);

    // Coarse rotation by a multiple of pi/2 (exact on X, Y: swaps and
    // negations), leaving |Z| <= pi/4 for the micro-rotations.
    if (p.coarse_rotation) {
        const int64_t q1 = at_frac(kQuarterPi60, s.f);
        const int64_t q3 = at_frac(kThreeQuarterPi60, s.f);
        if (Z > q3) {  // by +pi
            X = -X;
            Y = -Y;
            Z -= at_frac(kPi60, s.f);
        } else if (Z > q1) {  // by +pi/2
            const int64_t t = X;
            X = -Y;
            Y = t;
            Z -= at_frac(kHalfPi60, s.f);
        } else if (Z < -q3) {  // by -pi
            X = -X;
            Y = -Y;
            Z += at_frac(kPi60, s.f);
        } else if (Z < -q1) {  // by -pi/2
            const int64_t t = X;
            X = Y;
            Y = -t;
            Z += at_frac(kHalfPi60, s.f);
        }
    }

    for (unsigned i = 0; i < s.n; ++i) {
        const int64_t a = at_frac(kAtan60[i], s.f);
        const int64_t dx = asr(Y, i);
        const int64_t dy = asr(X, i);
        if (Z >= 0) {  // rotate counter-clockwise
            X -= dx;
            Y += dy;
            Z -= a;
        } else {
            X += dx;
            Y -= dy;
            Z += a;
        }
    }

    fixed::Overflow ovf;
    CordicRotateOut out;
    out.x = fixed::Fix16_14::from_raw(saturate(xy_out(X, s, p.gain_compensation), ovf));
    out.y = fixed::Fix16_14::from_raw(saturate(xy_out(Y, s, p.gain_compensation), ovf));
    out.overflow = ovf.raised();
    return out;
}

}  // namespace mrca::golden
