// Unit tests of the bit-exact CORDIC (tlm/golden/cordic.cpp, docs/cordic.md).
//
// Random inputs come from a fully specified generator (splitmix64), drawn
// exactly like regress/bench/cordic_error, so a failing seed replays with
//   ./build/regress/bench/cordic_error --samples 100000 --seed S
// Every failure message names the seed, the sample index and the input.
#include "tlm/golden/cordic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <utility>

#include "app/splitmix.hpp"
namespace {

using mrca::fixed::Fix16_13;
using mrca::fixed::Fix16_14;
using mrca::fixed::kPiRaw;
using mrca::golden::CordicParams;
using mrca::golden::CordicRotateOut;
using mrca::golden::CordicTranslateOut;
using mrca::golden::cordic_rotate;
using mrca::golden::cordic_translate;

constexpr uint64_t kSeed = 1;
constexpr int kSamples = 100000;
constexpr int kOne = 16384;          // 1.0 in Fix16_14
constexpr int kHalfPiRaw = 12868;    // pi/2 in Fix16_13, rounded
constexpr int kQuarterPiRaw = 6434;  // pi/4 in Fix16_13, rounded
constexpr int kPi = kPiRaw;          // pi in Fix16_13, as int
constexpr double kTwoPi = 6.283185307179586476925286766559;
// The contract (docs/cordic.md): at most 2 LSB of the output format.
constexpr double kBoundLsb = 2.0;
constexpr int kMaxReportedFailures = 5;

using Rng = mrca::app::SplitMix64;
constexpr uint64_t kRotateStream = 0x5EED5EED5EED5EEDULL;

Fix16_14 xy(int raw) { return Fix16_14::from_raw(static_cast<int16_t>(raw)); }
Fix16_13 ph(int raw) { return Fix16_13::from_raw(static_cast<int16_t>(raw)); }

// |phase error| in Fix16_13 LSB, modulo 2 pi.
double phase_err(int raw, double exact_rad) {
    return std::fabs(std::remainder(raw / 8192.0 - exact_rad, kTwoPi)) * 8192.0;
}
double mag_err(const CordicTranslateOut& o, int x, int y) {
    return std::fabs(o.magnitude.raw() - std::hypot(double(x), double(y)));
}
double translate_phase_err(const CordicTranslateOut& o, int x, int y) {
    return phase_err(o.phase.raw(), std::atan2(double(y), double(x)));
}
// max(|x err|, |y err|) of a rotation, in Fix16_14 LSB.
double rotate_err(const CordicRotateOut& o, int x, int y, int phase) {
    const double t = phase / 8192.0;
    const double ex = x * std::cos(t) - y * std::sin(t);
    const double ey = x * std::sin(t) + y * std::cos(t);
    return std::fmax(std::fabs(o.x.raw() - ex), std::fabs(o.y.raw() - ey));
}
void random_xy(Rng& rng, int& x, int& y) {
    x = rng.uniform(-kOne, kOne);
    y = rng.uniform(-kOne, kOne);
}
void random_xy_in_disc(Rng& rng, int& x, int& y) {
    do random_xy(rng, x, y);
    while (int64_t(x) * x + int64_t(y) * y > int64_t(kOne) * kOne);
}

std::string where(uint64_t seed, int k, int x, int y) {
    std::ostringstream s;
    s << "seed " << seed << " sample " << k << " input x=" << x << " y=" << y;
    return s.str();
}

// Max errors of translate and rotate over n random samples (for the
// parameter-sensitivity tests).
struct MaxErr {
    double mag = 0, phase = 0, rot = 0;
};
MaxErr measure(const CordicParams& p, int n, uint64_t seed) {
    MaxErr m;
    Rng rng(seed), rrng(seed ^ kRotateStream);
    for (int k = 0; k < n; ++k) {
        int x, y;
        random_xy(rng, x, y);
        const auto t = cordic_translate(xy(x), xy(y), p);
        m.mag = std::fmax(m.mag, mag_err(t, x, y));
        m.phase = std::fmax(m.phase, translate_phase_err(t, x, y));
        random_xy_in_disc(rrng, x, y);
        const int a = rrng.uniform(-kPiRaw, kPiRaw);
        m.rot = std::fmax(m.rot, rotate_err(cordic_rotate(xy(x), xy(y), ph(a), p), x, y, a));
    }
    return m;
}

TEST(Cordic, TranslateMatchesAtan2HypotWithin2LsbOver100kSeededInputs) {
    Rng rng(kSeed);
    double worst_mag = 0, worst_phase = 0;
    int failures = 0;
    for (int k = 0; k < kSamples; ++k) {
        int x, y;
        random_xy(rng, x, y);
        const auto o = cordic_translate(xy(x), xy(y));
        const double em = mag_err(o, x, y), ep = translate_phase_err(o, x, y);
        worst_mag = std::fmax(worst_mag, em);
        worst_phase = std::fmax(worst_phase, ep);
        if ((em > kBoundLsb || ep > kBoundLsb || o.overflow) && failures++ < kMaxReportedFailures)
            ADD_FAILURE() << where(kSeed, k, x, y) << ": magnitude " << o.magnitude.raw() << " (err " << em
                          << " LSB), phase " << o.phase.raw() << " (err " << ep << " LSB), overflow "
                          << o.overflow;
    }
    EXPECT_EQ(failures, 0);
    RecordProperty("max_magnitude_err_lsb", std::to_string(worst_mag));
    RecordProperty("max_phase_err_lsb", std::to_string(worst_phase));
}

TEST(Cordic, RotateMatchesCosSinWithin2LsbOver100kSeededInputsInUnitDisc) {
    Rng rng(kSeed ^ kRotateStream);
    double worst = 0;
    int failures = 0;
    for (int k = 0; k < kSamples; ++k) {
        int x, y;
        random_xy_in_disc(rng, x, y);
        const int a = rng.uniform(-kPiRaw, kPiRaw);
        const auto o = cordic_rotate(xy(x), xy(y), ph(a));
        const double e = rotate_err(o, x, y, a);
        worst = std::fmax(worst, e);
        if ((e > kBoundLsb || o.overflow) && failures++ < kMaxReportedFailures)
            ADD_FAILURE() << where(kSeed ^ kRotateStream, k, x, y) << " phase=" << a << ": out (" << o.x.raw()
                          << ", " << o.y.raw() << "), err " << e << " LSB, overflow " << o.overflow;
    }
    EXPECT_EQ(failures, 0);
    RecordProperty("max_xy_err_lsb", std::to_string(worst));
}

// The documented round-trip bound (docs/cordic.md): 2 LSB, measured over 10^6
// samples of several seeds.
TEST(Cordic, TranslateThenRotateReturnsInputWithin2LsbOver100kSeededInputs) {
    Rng rng(kSeed);
    int failures = 0;
    for (int k = 0; k < kSamples; ++k) {
        int x, y;
        random_xy(rng, x, y);
        const auto t = cordic_translate(xy(x), xy(y));
        const auto r = cordic_rotate(t.magnitude, xy(0), t.phase);
        const int e = std::max(std::abs(r.x.raw() - x), std::abs(r.y.raw() - y));
        if ((e > 2 || t.overflow || r.overflow) && failures++ < kMaxReportedFailures)
            ADD_FAILURE() << where(kSeed, k, x, y) << ": magnitude " << t.magnitude.raw() << " phase "
                          << t.phase.raw() << " -> (" << r.x.raw() << ", " << r.y.raw() << ")";
    }
    EXPECT_EQ(failures, 0);
}

TEST(Cordic, TinyVectorPhaseWithin2LsbExhaustivelyForAbsXYUpTo64) {
    int failures = 0;
    double worst = 0;
    for (int x = -64; x <= 64; ++x)
        for (int y = -64; y <= 64; ++y) {
            if (x == 0 && y == 0) continue;
            const auto o = cordic_translate(xy(x), xy(y));
            const double ep = translate_phase_err(o, x, y), em = mag_err(o, x, y);
            worst = std::fmax(worst, ep);
            if ((ep > kBoundLsb || em > kBoundLsb) && failures++ < kMaxReportedFailures)
                ADD_FAILURE() << "input x=" << x << " y=" << y << ": phase " << o.phase.raw() << " (err " << ep
                              << " LSB), magnitude " << o.magnitude.raw() << " (err " << em << " LSB)";
        }
    EXPECT_EQ(failures, 0);
    RecordProperty("max_tiny_phase_err_lsb", std::to_string(worst));
}

TEST(Cordic, TinyVectorsOneLsbLongHavePhaseWithin2Lsb) {
    const int cases[][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 1}, {-1, -1}, {1, -1}, {-1, 1}, {2, 1}};
    for (const auto& c : cases) {
        const auto o = cordic_translate(xy(c[0]), xy(c[1]));
        EXPECT_LE(translate_phase_err(o, c[0], c[1]), kBoundLsb)
            << "input x=" << c[0] << " y=" << c[1] << " phase " << o.phase.raw();
        EXPECT_LE(mag_err(o, c[0], c[1]), 1.0) << "input x=" << c[0] << " y=" << c[1];
        EXPECT_FALSE(o.overflow);
    }
}

TEST(Cordic, ZeroVectorGivesPhaseZeroAndMagnitudeZero) {
    const auto t = cordic_translate(xy(0), xy(0));
    EXPECT_EQ(t.magnitude.raw(), 0);
    EXPECT_EQ(t.phase.raw(), 0);
    EXPECT_FALSE(t.overflow);
    for (int a : {0, 1000, -kPi, kPi, 32767, -32768}) {
        const auto r = cordic_rotate(xy(0), xy(0), ph(a));
        EXPECT_EQ(r.x.raw(), 0) << "phase " << a;
        EXPECT_EQ(r.y.raw(), 0) << "phase " << a;
        EXPECT_FALSE(r.overflow);
    }
}

TEST(Cordic, TranslateOfAxesAndDiagonalsIsExactlyTheRoundedResult) {
    struct Case {
        int x, y, mag, phase;
    };
    const Case cases[] = {
        {kOne, 0, kOne, 0},
        {0, kOne, kOne, kHalfPiRaw},
        {-kOne, 0, kOne, kPiRaw},  // atan2(+0, -1) = +pi
        {0, -kOne, kOne, -kHalfPiRaw},
        {kOne, kOne, 23170, kQuarterPiRaw},  // sqrt(2) = 23170.475
        {-kOne, kOne, 23170, 19302},         // 3pi/4 = 19301.95
        {-kOne, -kOne, 23170, -19302},
        {kOne, -kOne, 23170, -kQuarterPiRaw},
        {8192, 0, 8192, 0},
        {0, -100, 100, -kHalfPiRaw},
    };
    for (const auto& c : cases) {
        const auto o = cordic_translate(xy(c.x), xy(c.y));
        EXPECT_EQ(o.magnitude.raw(), c.mag) << "input x=" << c.x << " y=" << c.y;
        EXPECT_EQ(o.phase.raw(), c.phase) << "input x=" << c.x << " y=" << c.y;
        EXPECT_FALSE(o.overflow);
    }
}

TEST(Cordic, TranslateNearQuadrantBoundariesAndPlusMinusPiIsWithin1Lsb) {
    // One LSB either side of every axis; +-pi are the same angle, so a phase
    // of +kPiRaw for a vector just below the negative x axis is also correct.
    const int cases[][2] = {{kOne, 1},  {kOne, -1},  {-kOne, 1}, {-kOne, -1}, {1, kOne},
                            {-1, kOne}, {1, -kOne},  {-1, -kOne}, {-kOne, 0},  {-1, 0},
                            {-100, 1},  {-100, -1}, {kOne - 1, kOne}, {kOne, kOne - 1}};
    for (const auto& c : cases) {
        const auto o = cordic_translate(xy(c[0]), xy(c[1]));
        EXPECT_LE(translate_phase_err(o, c[0], c[1]), 1.0)
            << "input x=" << c[0] << " y=" << c[1] << " phase " << o.phase.raw();
        EXPECT_LE(mag_err(o, c[0], c[1]), 1.0) << "input x=" << c[0] << " y=" << c[1];
        EXPECT_GE(o.phase.raw(), -kPiRaw);
        EXPECT_LE(o.phase.raw(), kPiRaw);
    }
}

TEST(Cordic, TranslatePhaseIsExactlyOddInYAndMagnitudeEqualInAllQuadrants) {
    // The coarse rotation reflects into the first quadrant and the output
    // rounding is symmetric, so these hold bit for bit.
    Rng rng(kSeed + 1000);
    for (int k = 0; k < 20000; ++k) {
        int x, y;
        random_xy(rng, x, y);
        const auto a = cordic_translate(xy(x), xy(y));
        const auto b = cordic_translate(xy(x), xy(-y));
        const auto c = cordic_translate(xy(-x), xy(y));
        if (y != 0) {
            ASSERT_EQ(b.phase.raw(), -a.phase.raw()) << where(kSeed + 1000, k, x, y);
        }
        ASSERT_EQ(b.magnitude.raw(), a.magnitude.raw()) << where(kSeed + 1000, k, x, y);
        ASSERT_EQ(c.magnitude.raw(), a.magnitude.raw()) << where(kSeed + 1000, k, x, y);
    }
}

TEST(Cordic, RotateOfUnitXByAxisAnglesIsExact) {
    struct Case {
        int phase, x, y;
    };
    const Case cases[] = {
        {0, kOne, 0},       {kHalfPiRaw, 0, kOne}, {-kHalfPiRaw, 0, -kOne},
        {kPiRaw, -kOne, 0}, {-kPiRaw, -kOne, 0},
    };
    for (const auto& c : cases) {
        const auto o = cordic_rotate(xy(kOne), xy(0), ph(c.phase));
        EXPECT_EQ(o.x.raw(), c.x) << "phase " << c.phase;
        EXPECT_EQ(o.y.raw(), c.y) << "phase " << c.phase;
        EXPECT_FALSE(o.overflow);
    }
    // The coarse-rotation boundaries +-pi/4, +-3pi/4 and one LSB either side.
    for (int b : {kQuarterPiRaw, 19302}) {
        for (int a : {b - 1, b, b + 1, -b - 1, -b, -b + 1}) {
            for (const auto& v : {std::pair<int, int>{kOne, 0}, {0, kOne}, {-11585, 11585}}) {
                const auto o = cordic_rotate(xy(v.first), xy(v.second), ph(a));
                EXPECT_LE(rotate_err(o, v.first, v.second, a), 1.0)
                    << "input x=" << v.first << " y=" << v.second << " phase " << a;
            }
        }
    }
}

TEST(Cordic, RotatePhaseBeyondPlusMinusPiIsTakenModulo2PiWithin2Lsb) {
    // int16 phases reach +-4 rad; they are wrapped by 2 pi, so the result is
    // the rotation by raw / 8192 rad.
    for (int a = -32768; a <= 32767; a += 7) {
        if (a >= -kPiRaw && a <= kPiRaw) continue;
        for (const auto& v : {std::pair<int, int>{kOne, 0}, {-9000, 12000}}) {
            const auto o = cordic_rotate(xy(v.first), xy(v.second), ph(a));
            ASSERT_LE(rotate_err(o, v.first, v.second, a), kBoundLsb)
                << "input x=" << v.first << " y=" << v.second << " phase " << a;
            ASSERT_FALSE(o.overflow);
        }
    }
}

TEST(Cordic, OutOfRangeInputsSaturateAndSetOverflowWithoutCrashingOrWrapping) {
    // Corners of the int16 range: |(x, y)| up to 2 sqrt(2).
    const auto t = cordic_translate(xy(-32768), xy(-32768));
    EXPECT_EQ(t.magnitude.raw(), 32767);
    EXPECT_TRUE(t.overflow);
    EXPECT_EQ(t.phase.raw(), -19302);  // the phase is still right
    const auto t2 = cordic_translate(xy(-32768), xy(0));
    EXPECT_EQ(t2.magnitude.raw(), 32767);
    EXPECT_TRUE(t2.overflow);
    EXPECT_EQ(t2.phase.raw(), kPiRaw);
    // Beyond [-1, 1] but still representable: computed, no overflow.
    const auto t3 = cordic_translate(xy(24000), xy(-7000));
    EXPECT_FALSE(t3.overflow);
    EXPECT_LE(mag_err(t3, 24000, -7000), kBoundLsb);

    const auto r = cordic_rotate(xy(-32768), xy(-32768), ph(kQuarterPiRaw));
    EXPECT_TRUE(r.overflow);
    EXPECT_EQ(r.y.raw(), -32768);  // saturated towards the true sign (-2.83)

    // Sweep a grid over the whole int16 square with several phases: whenever
    // the exact result clearly fits, it is within bound and not flagged;
    // whenever it clearly does not, the flag is set and the output is
    // saturated on the correct side (nothing wraps).
    for (int x = -32768; x <= 32767; x += 1489) {
        for (int y = -32768; y <= 32767; y += 1637) {
            const auto tt = cordic_translate(xy(x), xy(y));
            const double m = std::hypot(double(x), double(y));
            if (m < 32767 - 2) {
                ASSERT_FALSE(tt.overflow) << "input x=" << x << " y=" << y;
                ASSERT_LE(mag_err(tt, x, y), kBoundLsb) << "input x=" << x << " y=" << y;
            } else if (m > 32767 + 2) {
                ASSERT_TRUE(tt.overflow) << "input x=" << x << " y=" << y;
                ASSERT_EQ(tt.magnitude.raw(), 32767) << "input x=" << x << " y=" << y;
            }
            ASSERT_LE(translate_phase_err(tt, x, y), kBoundLsb) << "input x=" << x << " y=" << y;
            for (int a : {-kPiRaw, -20000, -9000, 0, 5000, 12868, 25000}) {
                const auto o = cordic_rotate(xy(x), xy(y), ph(a));
                const double ta = a / 8192.0;
                const double ex = x * std::cos(ta) - y * std::sin(ta);
                const double ey = x * std::sin(ta) + y * std::cos(ta);
                const double lim = 32767 - 2;
                if (std::fabs(ex) < lim && std::fabs(ey) < lim) {
                    ASSERT_FALSE(o.overflow) << "input x=" << x << " y=" << y << " phase " << a;
                    ASSERT_LE(rotate_err(o, x, y, a), kBoundLsb) << "input x=" << x << " y=" << y << " phase " << a;
                }
                if (std::fabs(ex) > 32768 + 2 || std::fabs(ey) > 32768 + 2) {
                    ASSERT_TRUE(o.overflow) << "input x=" << x << " y=" << y << " phase " << a;
                }
                // Saturated towards the true sign: nothing wraps.
                const int sx = ex > 32767 + 2 ? 32767 : ex < -32768 - 2 ? -32768 : o.x.raw();
                const int sy = ey > 32767 + 2 ? 32767 : ey < -32768 - 2 ? -32768 : o.y.raw();
                ASSERT_EQ(o.x.raw(), sx) << "input x=" << x << " y=" << y << " phase " << a;
                ASSERT_EQ(o.y.raw(), sy) << "input x=" << x << " y=" << y << " phase " << a;
            }
        }
    }
}

TEST(Cordic, FewerIterationsGiveLargerError) {
    CordicParams p;
    const MaxErr full = measure(p, 20000, kSeed);
    p.iterations = 12;
    const MaxErr i12 = measure(p, 20000, kSeed);
    p.iterations = 8;
    const MaxErr i8 = measure(p, 20000, kSeed);
    EXPECT_LE(full.phase, kBoundLsb);
    EXPECT_LE(full.rot, kBoundLsb);
    // Phase and rotation are limited by the last micro-rotation angle.
    EXPECT_GT(i12.phase, full.phase);
    EXPECT_GT(i12.rot, full.rot);
    EXPECT_GT(i8.phase, i12.phase);
    EXPECT_GT(i8.rot, i12.rot);
    EXPECT_GT(i8.phase, 10 * kBoundLsb);
    EXPECT_GT(i8.rot, 10 * kBoundLsb);
}

TEST(Cordic, FewerGuardBitsGiveLargerPhaseErrorOnTinyVectors) {
    // The phase resolution of the vectoring iterations is about 1 / X in
    // internal units, so it degrades for short vectors unless guard bits
    // make X long.
    auto worst_tiny = [](const CordicParams& p) {
        double w = 0;
        for (int x = -16; x <= 16; ++x)
            for (int y = -16; y <= 16; ++y)
                if (x != 0 || y != 0)
                    w = std::fmax(w, translate_phase_err(cordic_translate(xy(x), xy(y), p), x, y));
        return w;
    };
    CordicParams p;
    const double full = worst_tiny(p);
    p.guard_bits = 8;
    const double g8 = worst_tiny(p);
    p.guard_bits = 4;
    const double g4 = worst_tiny(p);
    EXPECT_LE(full, kBoundLsb);
    EXPECT_GT(g8, full);
    EXPECT_GT(g4, g8);
    EXPECT_GT(g4, 100.0);
}

TEST(Cordic, GainCompensationOffLeavesTheCordicGain) {
    CordicParams p;
    p.gain_compensation = false;
    const auto t = cordic_translate(xy(8192), xy(0), p);
    EXPECT_NEAR(t.magnitude.raw(), 8192 * 1.6467602581210654, 2.0);
    EXPECT_FALSE(t.overflow);
    // A unit vector grows to 1.647 (still fits Fix16_14); 1.46 grows to 2.41,
    // which does not, and is flagged.
    const auto r1 = cordic_rotate(xy(kOne), xy(0), ph(0), p);
    EXPECT_NEAR(r1.x.raw(), kOne * 1.6467602581210654, 2.0);
    EXPECT_FALSE(r1.overflow);
    const auto r = cordic_rotate(xy(24000), xy(0), ph(0), p);
    EXPECT_TRUE(r.overflow);
    EXPECT_EQ(r.x.raw(), 32767);
}

TEST(Cordic, CoarseRotationOffOnlyConvergesInTheRightHalfPlane) {
    CordicParams p;
    p.coarse_rotation = false;
    const auto right = cordic_translate(xy(8192), xy(8192), p);
    EXPECT_LE(translate_phase_err(right, 8192, 8192), kBoundLsb);
    const auto left = cordic_translate(xy(-kOne), xy(1), p);
    EXPECT_GT(translate_phase_err(left, -kOne, 1), 1000.0);
    // Rotation converges only for |phase| up to about 1.74 rad.
    const auto ok = cordic_rotate(xy(kOne), xy(0), ph(kHalfPiRaw), p);
    EXPECT_LE(rotate_err(ok, kOne, 0, kHalfPiRaw), kBoundLsb);
    const auto bad = cordic_rotate(xy(kOne), xy(0), ph(kPiRaw), p);
    EXPECT_GT(rotate_err(bad, kOne, 0, kPiRaw), 1000.0);
}

TEST(Cordic, OversizedParametersAreClampedDeterministically) {
    CordicParams big;
    big.iterations = 1000;
    big.guard_bits = 1000;
    CordicParams max;
    max.iterations = 48;
    max.guard_bits = 32;
    Rng rng(kSeed + 7);
    for (int k = 0; k < 1000; ++k) {
        int x, y;
        random_xy(rng, x, y);
        const int a = rng.uniform(-32768, 32767);
        const auto t1 = cordic_translate(xy(x), xy(y), big), t2 = cordic_translate(xy(x), xy(y), max);
        ASSERT_EQ(t1.magnitude, t2.magnitude) << where(kSeed + 7, k, x, y);
        ASSERT_EQ(t1.phase, t2.phase) << where(kSeed + 7, k, x, y);
        ASSERT_LE(mag_err(t1, x, y), 0.51) << where(kSeed + 7, k, x, y);
        const auto r1 = cordic_rotate(xy(x), xy(y), ph(a), big), r2 = cordic_rotate(xy(x), xy(y), ph(a), max);
        ASSERT_EQ(r1.x, r2.x) << where(kSeed + 7, k, x, y) << " phase " << a;
        ASSERT_EQ(r1.y, r2.y) << where(kSeed + 7, k, x, y) << " phase " << a;
    }
    // Zero iterations: only the coarse rotation, still no crash.
    CordicParams none;
    none.iterations = 0;
    none.guard_bits = 0;
    const auto r = cordic_rotate(xy(kOne), xy(0), ph(kHalfPiRaw), none);
    EXPECT_EQ(r.x.raw(), 0);
    EXPECT_EQ(r.y.raw(), kOne);
}

TEST(Cordic, GoldenCordicPortForwardsItsParams) {
    CordicParams p;
    p.iterations = 8;
    mrca::golden::GoldenCordic port(p);
    const auto a = port.translate(xy(1234), xy(-5678));
    const auto b = cordic_translate(xy(1234), xy(-5678), p);
    EXPECT_EQ(a.magnitude, b.magnitude);
    EXPECT_EQ(a.phase, b.phase);
    const auto c = port.rotate(xy(1234), xy(-5678), ph(4321));
    const auto d = cordic_rotate(xy(1234), xy(-5678), ph(4321), p);
    EXPECT_EQ(c.x, d.x);
    EXPECT_EQ(c.y, d.y);
}

// Signed mean errors over the random inputs: rounding to nearest leaves no
// bias, while truncating the outputs (within the 2 LSB bound) is about -0.5
// LSB on every one, which the max-error tests above cannot see.
constexpr double kMaxBiasLsb = 0.1;

TEST(Cordic, TranslateMeanSignedErrorIsBelowATenthLsbSoOutputsRoundNotTruncate) {
    Rng rng(kSeed);
    double sum_mag = 0, sum_phase = 0;
    for (int k = 0; k < kSamples; ++k) {
        int x, y;
        random_xy(rng, x, y);
        const auto o = cordic_translate(xy(x), xy(y));
        sum_mag += o.magnitude.raw() - std::hypot(double(x), double(y));
        sum_phase += std::remainder(o.phase.raw() / 8192.0 - std::atan2(double(y), double(x)), kTwoPi) * 8192.0;
    }
    EXPECT_LT(std::fabs(sum_mag / kSamples), kMaxBiasLsb) << "magnitude mean error, LSB (seed " << kSeed << ")";
    EXPECT_LT(std::fabs(sum_phase / kSamples), kMaxBiasLsb) << "phase mean error, LSB (seed " << kSeed << ")";
    RecordProperty("mean_magnitude_err_lsb", std::to_string(sum_mag / kSamples));
    RecordProperty("mean_phase_err_lsb", std::to_string(sum_phase / kSamples));
}

TEST(Cordic, RotateMeanSignedErrorIsBelowATenthLsbSoOutputsRoundNotTruncate) {
    Rng rng(kSeed ^ kRotateStream);
    double sum_x = 0, sum_y = 0;
    for (int k = 0; k < kSamples; ++k) {
        int x, y;
        random_xy_in_disc(rng, x, y);
        const int a = rng.uniform(-kPiRaw, kPiRaw);
        const auto o = cordic_rotate(xy(x), xy(y), ph(a));
        const double t = a / 8192.0;
        sum_x += o.x.raw() - (x * std::cos(t) - y * std::sin(t));
        sum_y += o.y.raw() - (x * std::sin(t) + y * std::cos(t));
    }
    EXPECT_LT(std::fabs(sum_x / kSamples), kMaxBiasLsb) << "x mean error, LSB (seed " << (kSeed ^ kRotateStream) << ")";
    EXPECT_LT(std::fabs(sum_y / kSamples), kMaxBiasLsb) << "y mean error, LSB (seed " << (kSeed ^ kRotateStream) << ")";
    RecordProperty("mean_x_err_lsb", std::to_string(sum_x / kSamples));
    RecordProperty("mean_y_err_lsb", std::to_string(sum_y / kSamples));
}

// Exact ties: with gain compensation off and few micro-rotations the
// internal value before the output rounding is known in closed form, and
// these inputs put it exactly halfway between two outputs. docs/cordic.md:
// ties go away from zero. Truncation (floor or towards zero), half-up and
// half-even each give another answer on at least one of them. At the
// default 16 iterations / 13 guard bits random inputs practically never tie.
TEST(Cordic, RotateOutputTiesRoundAwayFromZero) {
    CordicParams p;
    p.iterations = 2;  // phase 0: X = (3x - y) / 2, Y = (x + 3y) / 2, exactly
    p.guard_bits = 1;
    p.gain_compensation = false;
    struct Case {
        int x, y, out_x, out_y;
    };
    const Case cases[] = {
        {1, 0, 2, 1},       // 1.5, 0.5
        {-1, 0, -2, -1},    // -1.5, -0.5
        {3, 0, 5, 2},       // 4.5, 1.5
        {-3, 0, -5, -2},    // -4.5, -1.5
        {0, 1, -1, 2},      // -0.5, 1.5
        {2, -1, 4, -1},     // 3.5, -0.5
        {101, 0, 152, 51},  // 151.5, 50.5
    };
    for (const auto& c : cases) {
        const auto o = cordic_rotate(xy(c.x), xy(c.y), ph(0), p);
        EXPECT_EQ(o.x.raw(), c.out_x) << "input x=" << c.x << " y=" << c.y;
        EXPECT_EQ(o.y.raw(), c.out_y) << "input x=" << c.x << " y=" << c.y;
        EXPECT_FALSE(o.overflow);
    }
}

TEST(Cordic, TranslateMagnitudeAndPhaseTiesRoundAwayFromZero) {
    CordicParams p;
    p.gain_compensation = false;
    p.iterations = 2;  // first quadrant: X = (3x + y) / 2 for y < x, (x + 3y) / 2 otherwise
    p.guard_bits = 1;
    const int mags[][3] = {{1, 0, 2}, {3, 0, 5}, {-3, 0, 5}, {0, -1, 2}, {4, 1, 7}, {1, 2, 4}};
    for (const auto& c : mags) {
        const auto o = cordic_translate(xy(c[0]), xy(c[1]), p);
        EXPECT_EQ(o.magnitude.raw(), c[2]) << "input x=" << c[0] << " y=" << c[1];
    }
    // Phase: with no guard bits Z has 14 fractional bits and is rounded by
    // one; after 4 micro-rotations it is odd (atan(2^-3) * 2^14 rounds to
    // 2037), so every phase is a tie: Z = 7249 -> 3624.5, 44223 -> 22111.5
    // (pi - Z for x < 0), 779 -> 389.5.
    p.iterations = 4;
    p.guard_bits = 0;
    const int phases[][3] = {{100, 37, 3625}, {100, -37, -3625}, {-100, 37, 22112}, {-100, -37, -22112},
                             {kOne, -1, 390}, {kOne, 1, -390}};
    for (const auto& c : phases) {
        const auto o = cordic_translate(xy(c[0]), xy(c[1]), p);
        EXPECT_EQ(o.phase.raw(), c[2]) << "input x=" << c[0] << " y=" << c[1];
    }
}

}  // namespace
