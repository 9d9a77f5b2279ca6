// RTL velocity_selector (rtl/src/velocity_selector.v) against
// golden::velocity_selector with GoldenCordic: bit for bit (axis::pack of the
// golden result is the expected m_axis_velocity beat), latency equal to the
// TLM contract for every transaction, AXI4-Stream rules under random
// back-pressure (regress/equiv/vs_bench.hpp). docs/rtl_velocity_selector.md.
// A failure names the model, the seed and the vector; MRCA_EQUIV_SEED=<seed>
// replays a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "Vvelocity_selector_rvo_par.h"
#include "Vvelocity_selector_rvo_par_r4.h"
#include "Vvelocity_selector_rvo_ser.h"
#include "Vvelocity_selector_thesis_par.h"
#include "Vvelocity_selector_thesis_par_r4.h"
#include "Vvelocity_selector_thesis_ser.h"
#include "vs_bench.hpp"
#include "vs_rom_gen.hpp"

namespace {

using mrca::fixed::Fix16_13;
using mrca::fixed::Fix16_14;
using mrca::fixed::Q5_11;
using vs::Vector;

constexpr unsigned kCordicLatency = 16 + 2;  // Iterations + 2, parallel and serial alike
// Four micro-rotations per register stage: ceil(16 / 4) + 2.
constexpr unsigned kCordicLatencyR4 = 16 / 4 + 2;
constexpr uint64_t kRandomVectors = 100000;

vs::golden::VelocitySelectorParams params(vs::golden::Policy policy) {
    vs::golden::VelocitySelectorParams p;
    p.policy = policy;
    return p;
}

void report(const vs::Stats& st, uint64_t n) {
    for (const auto& f : st.failures) ADD_FAILURE() << f;
    EXPECT_EQ(st.beats, n);
    std::printf("  %llu beats, %llu cycles, %llu stalled output cycles\n", static_cast<unsigned long long>(st.beats),
                static_cast<unsigned long long>(st.cycles), static_cast<unsigned long long>(st.stalls));
}

Vector thesis_random(uint64_t seed, uint64_t i) {
    std::mt19937_64 r(vs::mix(seed ^ vs::mix(i)));
    std::uniform_int_distribution<int> v(-4096, 4096);
    Vector x;
    x.in.vx = Q5_11::from_raw(static_cast<int16_t>(v(r)));
    x.in.vy = Q5_11::from_raw(static_cast<int16_t>(v(r)));
    // rvo fields: ignored in thesis mode, so junk.
    x.in.speed = Fix16_14::from_raw(static_cast<int16_t>(r()));
    x.in.phase = Fix16_13::from_raw(static_cast<int16_t>(r()));
    x.in.index = static_cast<uint16_t>(r());
    x.tuser = static_cast<uint16_t>(r());
    x.tlast = (r() & 1) != 0;
    return x;
}

Vector rvo_random(uint64_t seed, uint64_t i) {
    std::mt19937_64 r(vs::mix(seed ^ vs::mix(i)));
    Vector x;
    x.in.vx = Q5_11::from_raw(static_cast<int16_t>(r()));
    x.in.vy = Q5_11::from_raw(static_cast<int16_t>(r()));
    x.in.speed = Fix16_14::from_raw(static_cast<int16_t>(std::uniform_int_distribution<int>(0, 16384)(r)));
    x.in.phase = Fix16_13::from_raw(static_cast<int16_t>(std::uniform_int_distribution<int>(-25736, 25736)(r)));
    x.in.index = static_cast<uint16_t>(std::uniform_int_distribution<int>(0, 66)(r));
    x.tuser = static_cast<uint16_t>(r());
    x.tlast = (r() & 1) != 0;
    return x;
}

// Thesis edge cases: int16 extremes, zero, the saturation boundary (|v| 2048),
// the magnitude-min boundary (|v << 3| - step ~ min: |v| ~ 614), axes and
// diagonals (quadrant boundaries).
std::vector<Vector> thesis_edges() {
    const int16_t vals[] = {-32768, -32767, -4096, -2049, -2048, -2047, -616, -615, -614, -410, -1, 0,
                            1,      410,    614,   615,   616,   2047,  2048, 2049, 4096, 32767};
    std::vector<Vector> out;
    uint16_t u = 0;
    for (int16_t a : vals)
        for (int16_t b : vals) {
            Vector x;
            x.in.vx = Q5_11::from_raw(a);
            x.in.vy = Q5_11::from_raw(b);
            x.tuser = u++;
            x.tlast = (u & 1) != 0;
            out.push_back(x);
        }
    // The magnitude-min decision itself: vectors (all four quadrants) whose
    // translated magnitude minus the step lands on min - 1, min and min + 1.
    const vs::golden::VsThesisParams tp;
    const int target = tp.magnitude_min.raw() + tp.magnitude_step.raw();
    for (int a = 0; a <= 620; ++a) {
        const int b0 = static_cast<int>(std::sqrt(std::max(0.0, target * target / 64.0 - a * a)));
        for (int b = b0 - 2; b <= b0 + 2; ++b) {
            if (b < 0) continue;
            const auto polar = vs::golden::cordic_translate(Fix16_14::from_raw(static_cast<int16_t>(8 * a)),
                                                            Fix16_14::from_raw(static_cast<int16_t>(8 * b)));
            if (std::abs(polar.magnitude.raw() - target) > 1) continue;
            for (int q = 0; q < 4; ++q) {
                Vector x;
                x.in.vx = Q5_11::from_raw(static_cast<int16_t>((q & 1) ? -a : a));
                x.in.vy = Q5_11::from_raw(static_cast<int16_t>((q & 2) ? -b : b));
                x.tuser = u++;
                out.push_back(x);
            }
        }
    }
    return out;
}

// rvo edge cases: every index (and some past the table) x speed extremes x
// phases at +-pi, 0, +-pi/2 and the int16 extremes.
std::vector<Vector> rvo_edges() {
    const int16_t speeds[] = {0, 1, -1, 3, 8191, 16384, 32767, -32768};
    const int16_t phases[] = {0, 1, -1, 25736, -25736, 25735, -25735, 12868, -12868, 32767, -32768};
    std::vector<uint16_t> idx;
    for (uint16_t i = 0; i <= 70; ++i) idx.push_back(i);
    idx.push_back(1000);
    idx.push_back(65535);
    std::vector<Vector> out;
    uint16_t u = 0;
    for (uint16_t i : idx)
        for (int16_t s : speeds)
            for (int16_t ph : phases) {
                Vector x;
                x.in.speed = Fix16_14::from_raw(s);
                x.in.phase = Fix16_13::from_raw(ph);
                x.in.index = i;
                x.tuser = u++;
                x.tlast = (u & 2) != 0;
                out.push_back(x);
            }
    return out;
}

template <class M>
void run_random(const char* name, vs::golden::Policy policy, Vector (*gen)(uint64_t, uint64_t), uint64_t seed,
                double in_gap, double out_stall, unsigned cordic_latency) {
    seed = vs::seed_or(seed);
    const auto st = vs::run<M>(name, params(policy), cordic_latency, seed, kRandomVectors,
                               [&](uint64_t i) { return gen(seed, i); }, in_gap, out_stall);
    report(st, kRandomVectors);
}

template <class M>
void run_list(const char* name, vs::golden::Policy policy, const std::vector<Vector>& list, double in_gap,
              double out_stall, unsigned cordic_latency) {
    const uint64_t seed = vs::seed_or(0xed9e);
    const auto st = vs::run<M>(name, params(policy), cordic_latency, seed, list.size(),
                               [&](uint64_t i) { return list[i]; }, in_gap, out_stall);
    report(st, list.size());
}

// The random and edge-case runs of one model, its CORDIC cores' latency L.
#define VS_MODEL_TESTS_L(Suite, Model, policy, gen, edges, seed, L)                                              \
    TEST(Suite, Random) { run_random<Model>(#Model, policy, gen, seed, 0.3, 0.4, L); }                           \
    TEST(Suite, RandomNoBackPressure) {                                                                          \
        /* fewer vectors: input offered every cycle, output always ready */                                      \
        const uint64_t s = vs::seed_or((seed) + 1);                                                              \
        const uint64_t n = 20000;                                                                                \
        const auto st = vs::run<Model>(#Model, params(policy), L, s, n,                                          \
                                       [&](uint64_t i) { return gen(s, i); }, 0.0, 0.0);                         \
        report(st, n);                                                                                           \
    }                                                                                                            \
    TEST(Suite, Edges) { run_list<Model>(#Model, policy, edges(), 0.0, 0.0, L); }                                \
    TEST(Suite, EdgesBackPressure) { run_list<Model>(#Model, policy, edges(), 0.5, 0.7, L); }
#define VS_MODEL_TESTS(Suite, Model, policy, gen, edges, seed) \
    VS_MODEL_TESTS_L(Suite, Model, policy, gen, edges, seed, kCordicLatency)

VS_MODEL_TESTS(Thesis, Vvelocity_selector_thesis_par, vs::golden::Policy::thesis, thesis_random, thesis_edges, 0x7e515)
VS_MODEL_TESTS(Rvo, Vvelocity_selector_rvo_par, vs::golden::Policy::rvo, rvo_random, rvo_edges, 0x5a0)
// The same with word-serial CORDIC cores (same latency; one selection at a
// time never needs their II).
VS_MODEL_TESTS(ThesisSerialCordic, Vvelocity_selector_thesis_ser, vs::golden::Policy::thesis, thesis_random,
               thesis_edges, 0x7e517)
VS_MODEL_TESTS(RvoSerialCordic, Vvelocity_selector_rvo_ser, vs::golden::Policy::rvo, rvo_random, rvo_edges, 0x5a2)
// Parallel cores with four micro-rotations per register stage (arch/fast_3.json):
// the same values, thesis 2 + 2 x 6 and rvo 2 + 6 cycles.
VS_MODEL_TESTS_L(ThesisFourRotationsPerStage, Vvelocity_selector_thesis_par_r4, vs::golden::Policy::thesis,
                 thesis_random, thesis_edges, 0x7e519, kCordicLatencyR4)
VS_MODEL_TESTS_L(RvoFourRotationsPerStage, Vvelocity_selector_rvo_par_r4, vs::golden::Policy::rvo, rvo_random,
                 rvo_edges, 0x5a4, kCordicLatencyR4)

// The checked-in ROM (rtl/src/velocity_selector_rom.v) is exactly what the
// generator makes of golden::rvo_candidate_table(); MRCA_VS_REGEN=1 rewrites it.
TEST(Rom, MatchesGoldenTable) {
    const std::string want = vs::rom_verilog({});
    if (std::getenv("MRCA_VS_REGEN") != nullptr) {
        std::ofstream(VS_ROM_PATH) << want;
    }
    std::ifstream f(VS_ROM_PATH);
    ASSERT_TRUE(f.good()) << VS_ROM_PATH;
    std::stringstream ss;
    ss << f.rdbuf();
    EXPECT_EQ(ss.str(), want) << VS_ROM_PATH << " is stale: regenerate it (MRCA_VS_REGEN=1)";
    EXPECT_EQ(vs::golden::rvo_candidate_table({}).size(), 65u);
}

}  // namespace
