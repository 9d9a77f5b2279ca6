// Number formats: saturation raises the flag, shifts floor, conversions are explicit.
#include <gtest/gtest.h>

#include "tlm/fixed/formats.hpp"

using namespace mrca::fixed;

TEST(FixedFormats, SaturateInt16ClipsAtBothEdgesAndRaisesOverflow) {
    Overflow ovf;
    EXPECT_EQ(saturate_int16(32767, ovf), 32767);
    EXPECT_EQ(saturate_int16(-32768, ovf), -32768);
    EXPECT_FALSE(ovf.raised()) << "values inside the format must not raise overflow";
    EXPECT_EQ(saturate_int16(32768, ovf), 32767);
    EXPECT_TRUE(ovf.raised());
    Overflow low;
    EXPECT_EQ(saturate_int16(-32769, low), -32768);
    EXPECT_TRUE(low.raised());
}

TEST(FixedFormats, ArithmeticShiftRoundsTowardsMinusInfinity) {
    EXPECT_EQ(asr(int64_t{-1}, 1), -1);
    EXPECT_EQ(asr(int64_t{-3}, 1), -2);
    EXPECT_EQ(asr(int64_t{3}, 1), 1);
    EXPECT_EQ(asr(int64_t{-4096}, 11), -2);
    EXPECT_EQ(asr(int64_t{-4097}, 11), -3);
    EXPECT_EQ(asr(INT64_MIN, 1), INT64_MIN / 2);
    EXPECT_EQ(asr(Wide{-5}, 2), -2);
}

TEST(FixedFormats, Q5_11RealConversionRoundsAndSaturatesWithFlag) {
    Overflow ovf;
    EXPECT_EQ(metres(1.0, ovf).raw(), 2048);
    EXPECT_EQ(metres(0.4, ovf).raw(), 819);  // thesis 0x333
    EXPECT_EQ(metres(-0.2, ovf).raw(), -410);
    EXPECT_FALSE(ovf.raised());
    EXPECT_EQ(metres(16.0, ovf).raw(), 32767);
    EXPECT_TRUE(ovf.raised());
    Overflow nan_ovf;
    EXPECT_EQ(metres(std::nan(""), nan_ovf).raw(), 0);
    EXPECT_TRUE(nan_ovf.raised()) << "NaN is not representable and must be flagged";
}

TEST(FixedFormats, CordicBoundaryShiftsByThreeAndSaturatesAboveOneMetrePerSecond) {
    Overflow ovf;
    EXPECT_EQ(to_cordic(Q5_11::from_raw(2048), ovf).raw(), 16384);
    EXPECT_EQ(to_cordic(Q5_11::from_raw(-2048), ovf).raw(), -16384);
    EXPECT_FALSE(ovf.raised());
    EXPECT_EQ(to_cordic(Q5_11::from_raw(2049), ovf).raw(), 16384);
    EXPECT_TRUE(ovf.raised());
    // Back to Q5.11 rounds to nearest: 11 / 8 = 1.375 -> 1, 12 / 8 = 1.5 -> 2, -12 / 8 -> -1.
    EXPECT_EQ(from_cordic(Fix16_14::from_raw(11)).raw(), 1);
    EXPECT_EQ(from_cordic(Fix16_14::from_raw(12)).raw(), 2);
    EXPECT_EQ(from_cordic(Fix16_14::from_raw(-12)).raw(), -1);
    EXPECT_EQ(from_cordic(Fix16_14::from_raw(-32768)).raw(), -4096);
}

TEST(FixedFormats, ThesisCombinedRadiusIs0x318FC) {
    Overflow ovf;
    EXPECT_EQ(Q10_22::from_radius(0.22, ovf).raw(), 0x318FCu);
    EXPECT_FALSE(ovf.raised());
    EXPECT_EQ(Q10_22::from_radius(100.0, ovf).raw(), UINT32_MAX);
    EXPECT_TRUE(ovf.raised());
}

TEST(FixedFormats, WideToStringHandlesSixtyEightBitValues) {
    EXPECT_EQ(to_string(Wide{0}), "0");
    EXPECT_EQ(to_string(Wide{-42}), "-42");
    EXPECT_EQ(to_string(Wide{1} << 67), "147573952589676412928");
    EXPECT_EQ(to_string(-(Wide{1} << 67)), "-147573952589676412928");
}
