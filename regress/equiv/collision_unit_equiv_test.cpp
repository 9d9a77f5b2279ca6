// rtl/src/collision_unit.v against tlm/golden/collision_unit: bit for bit and
// cycle for cycle, in both micro-architectures and both policies, the
// pipelined one at 6 (its default), 5, 4 and 3 register stages.
//
// Every failure names the block, the micro-architecture, the policy, the
// traffic, the seed and the sample index; vector i of a run is a pure
// function of (seed, i) (uc::sample_seed), and MRCA_EQUIV_SEED=<seed> reruns
// a test with another seed.
#include <gtest/gtest.h>

#include <cinttypes>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "Vcollision_unit_iter_rvo.h"
#include "Vcollision_unit_iter_thesis_tau0.h"
#include "Vcollision_unit_pipe_rvo.h"
#include "Vcollision_unit_pipe_rvo_s3.h"
#include "Vcollision_unit_pipe_rvo_s4.h"
#include "Vcollision_unit_pipe_thesis_tau65535.h"
#include "Vcollision_unit_pipe_thesis_tau65535_s5.h"
#include "tlm/golden/collision_unit.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "uc_axis_bench.hpp"

namespace {

using mrca::fixed::Q10_22;
using mrca::fixed::Q5_11;
using mrca::fixed::Seconds_Q8_8;
using mrca::fixed::Wide;
using mrca::golden::CollisionUnitIn;
using mrca::golden::CollisionUnitOut;
using mrca::golden::CollisionUnitParams;
using mrca::golden::Policy;
namespace axis = mrca::axis;

UC_AXIS_PORTS(CdPorts, s_axis_pair, m_axis_result);

// One Verilated configuration: the -G parameters it was built with are in
// rtl/variants.cmake (the equiv entries); Stages is the pipelined unit's
// register stages, its latency.
template <class M, bool Pipe, Policy P, uint16_t Tau, unsigned Stages = 6>
struct Config {
    using Model = M;
    static constexpr bool pipelined = Pipe;
    static constexpr Policy policy = P;
    static constexpr uint16_t tau = Tau;
    // Other vectors for the shorter pipelines (the 6-stage seeds as before).
    static constexpr unsigned seed_offset = Stages == 6 ? 0 : 64 * Stages;
    static std::string name() {
        return std::string("collision_unit/") + (Pipe ? "pipelined" : "iterative") +
               (Pipe && Stages != 6 ? "_stages" + std::to_string(Stages) : std::string()) + "/" +
               mrca::golden::to_string(P) + "/tau_q8_8=" + std::to_string(Tau);
    }
    static uc::Timing timing() { return Pipe ? uc::Timing{Stages, 1, true} : uc::Timing{10, 10, false}; }
    static CollisionUnitParams params() {
        CollisionUnitParams p;
        p.policy = P;
        p.tau = Seconds_Q8_8::from_raw(Tau);
        return p;
    }
};
using IterThesis = Config<Vcollision_unit_iter_thesis_tau0, false, Policy::thesis, 0>;
using IterRvo = Config<Vcollision_unit_iter_rvo, false, Policy::rvo, 1024>;
using PipeThesis = Config<Vcollision_unit_pipe_thesis_tau65535, true, Policy::thesis, 65535>;
using PipeRvo = Config<Vcollision_unit_pipe_rvo, true, Policy::rvo, 1024>;
using PipeThesisS5 = Config<Vcollision_unit_pipe_thesis_tau65535_s5, true, Policy::thesis, 65535, 5>;
using PipeRvoS4 = Config<Vcollision_unit_pipe_rvo_s4, true, Policy::rvo, 1024, 4>;
using PipeRvoS3 = Config<Vcollision_unit_pipe_rvo_s3, true, Policy::rvo, 1024, 3>;

constexpr std::size_t kRandomVectors = 100000;
const Q10_22 kThesisR2 = Q10_22::from_raw(0x318FC);

Q5_11 q(int v) { return Q5_11::from_raw(static_cast<int16_t>(v)); }

std::string describe(const CollisionUnitIn& in) {
    std::ostringstream s;
    s << "{\"x1\":" << in.x1.raw() << ",\"y1\":" << in.y1.raw() << ",\"vx1\":" << in.vx1.raw()
      << ",\"vy1\":" << in.vy1.raw() << ",\"x2\":" << in.x2.raw() << ",\"y2\":" << in.y2.raw()
      << ",\"vx2\":" << in.vx2.raw() << ",\"vy2\":" << in.vy2.raw() << ",\"r2\":" << in.r2.raw() << "}";
    return s.str();
}

std::string describe(const CollisionUnitOut& o) {
    using mrca::fixed::to_string;
    std::ostringstream s;
    s << "{\"r_sq\":" << o.r_sq << ",\"vab_sq\":" << o.vab_sq << ",\"dot\":" << o.dot
      << ",\"dot_sq\":" << to_string(o.dot_sq) << ",\"lhs\":" << to_string(o.lhs) << ",\"rhs\":" << to_string(o.rhs)
      << ",\"in_cone\":" << o.in_cone << ",\"overlap\":" << o.overlap << ",\"approaching\":" << o.approaching
      << ",\"within_horizon\":" << o.within_horizon << ",\"collision\":" << o.collision << "}";
    return s.str();
}

int16_t clamp16(int v) { return static_cast<int16_t>(v < -32768 ? -32768 : (v > 32767 ? 32767 : v)); }

// A position or velocity: full range, the physical range, or an extreme.
int16_t field(std::mt19937_64& rng) {
    static const int16_t kExtremes[] = {-32768, -32767, -1, 0, 1, 32766, 32767};
    const unsigned pick = rng() % 10;
    if (pick < 4) return static_cast<int16_t>(rng());
    if (pick < 8) return static_cast<int16_t>(static_cast<int>(rng() % 8193) - 4096);
    return kExtremes[rng() % (sizeof kExtremes / sizeof kExtremes[0])];
}

uint32_t radius_field(std::mt19937_64& rng) {
    static const uint32_t kSpecial[] = {0, 1, 0x318FC, 0x7FFFFFFF, 0x80000000, 0xFFFFFFFF};
    const unsigned pick = rng() % 10;
    if (pick < 3) return static_cast<uint32_t>(rng());
    if (pick < 6) return 0x318FC;  // the thesis' R = 0.22 m
    if (pick < 8) return static_cast<uint32_t>(rng() % 0x400000);  // up to 1 m^2
    return kSpecial[rng() % (sizeof kSpecial / sizeof kSpecial[0])];
}

CollisionUnitIn random_input(uint64_t seed, std::size_t index) {
    std::mt19937_64 rng(uc::sample_seed(seed, index));
    CollisionUnitIn in;
    in.x1 = Q5_11::from_raw(field(rng));
    in.y1 = Q5_11::from_raw(field(rng));
    in.vx1 = Q5_11::from_raw(field(rng));
    in.vy1 = Q5_11::from_raw(field(rng));
    if (rng() % 2 == 0) {
        // A near pair (within a few metres, similar speeds): the interesting
        // decisions, cones and overlaps live here.
        const int spread = 1 << (4 + rng() % 10);
        auto near = [&](int16_t v) {
            return Q5_11::from_raw(clamp16(v + static_cast<int>(rng() % (2 * spread + 1)) - spread));
        };
        in.x2 = near(in.x1.raw());
        in.y2 = near(in.y1.raw());
        in.vx2 = near(in.vx1.raw());
        in.vy2 = near(in.vy1.raw());
    } else {
        in.x2 = Q5_11::from_raw(field(rng));
        in.y2 = Q5_11::from_raw(field(rng));
        in.vx2 = Q5_11::from_raw(field(rng));
        in.vy2 = Q5_11::from_raw(field(rng));
    }
    in.r2 = Q10_22::from_raw(radius_field(rng));
    return in;
}

// Inputs, golden results and the explanation of a mismatch, for one run.
struct Run {
    std::vector<CollisionUnitIn> inputs;
    std::vector<uc::Beat> beats;
    std::vector<uc::Bytes> expected;
    std::vector<CollisionUnitOut> golden;
    uint64_t seed = 0;
    bool random = false;

    Run(std::vector<CollisionUnitIn> in, const CollisionUnitParams& p, uint64_t s, bool is_random)
        : inputs(std::move(in)), seed(s), random(is_random) {
        std::mt19937_64 side(uc::mix(seed ^ 0x51DEull));
        for (const CollisionUnitIn& v : inputs) {
            golden.push_back(mrca::golden::collision_unit(v, p));
            expected.push_back(axis::pack(golden.back()));
            beats.push_back({axis::pack(v), static_cast<uint16_t>(side()), (side() & 1) != 0});
        }
    }

    uc::Explain explain() const {
        return [this](std::size_t i, const uc::Bytes& got) {
            std::string s = random ? "sample " + std::to_string(i) + " of seed " + uc::hex(seed)
                                   : "vector " + std::to_string(i);
            s += ", input " + describe(inputs[i]) + ", golden " + describe(golden[i]);
            try {
                s += ", rtl " + describe(axis::unpack_collision_unit_out(got.data(), got.size()));
            } catch (const std::exception& e) {
                s += std::string(", rtl unreadable: ") + e.what();
            }
            return s + ", rtl tdata " + axis::tdata_hex(got.data(), got.size()) + ", golden tdata " +
                   axis::tdata_hex(expected[i].data(), expected[i].size());
        };
    }
};

Run random_run(uint64_t seed, std::size_t n, const CollisionUnitParams& p) {
    std::vector<CollisionUnitIn> in;
    in.reserve(n);
    for (std::size_t i = 0; i < n; ++i) in.push_back(random_input(seed, i));
    return Run(std::move(in), p, seed, true);
}

// Every coordinate pair at the int16 extremes (largest differences, so the
// widest products), zero vectors, equal robots; three radii.
std::vector<CollisionUnitIn> edge_inputs() {
    const int kPairs[][2] = {{32767, -32768}, {-32768, 32767}, {0, 0}, {32767, 32767}, {-32768, -32768}, {1, -1}};
    const uint32_t kR2[] = {0, 0x318FC, 0xFFFFFFFF};
    std::vector<CollisionUnitIn> out;
    for (uint32_t r2 : kR2) {
        for (int i = 0; i < 6 * 6 * 6 * 6; ++i) {
            const int* px = kPairs[i % 6];
            const int* py = kPairs[(i / 6) % 6];
            const int* pvx = kPairs[(i / 36) % 6];
            const int* pvy = kPairs[i / 216];
            out.push_back({q(px[0]), q(py[0]), q(pvx[0]), q(pvy[0]), q(px[1]), q(py[1]), q(pvx[1]), q(pvy[1]),
                           Q10_22::from_raw(r2)});
        }
    }
    return out;
}

template <class C>
using Bench = uc::AxisBench<typename C::Model, CdPorts>;

template <class C>
std::unique_ptr<Bench<C>> make_bench(uint64_t seed) {
    return std::make_unique<Bench<C>>(C::name(), C::timing(), axis::request_bytes(axis::Unit::collision_unit),
                                      axis::response_bytes(axis::Unit::collision_unit), seed);
}

void print(const std::string& what, const uc::Stats& st) {
    std::printf("%s: %" PRIu64 " vectors, %" PRIu64 " cycles checked, latency %" PRIu64 "..%" PRIu64
                " (%" PRIu64 " exactly L), min acceptance gap %" PRIu64 ", %" PRIu64 " stalled output cycles, %" PRIu64
                " s_tready-low cycles\n",
                what.c_str(), st.beats, st.cycles, st.latency_min, st.latency_max, st.exact_latency, st.gap_min,
                st.stalled_cycles, st.not_ready_cycles);
}

// Both values of every flag must be common in a run, or it proves little
// (within_horizon is nearly always set with a 256 s horizon: not checked).
void expect_flag_coverage(const std::string& what, const std::vector<CollisionUnitOut>& g, std::size_t at_least,
                          bool extreme_horizon) {
    std::size_t n[5] = {};
    for (const CollisionUnitOut& o : g) {
        n[0] += o.in_cone;
        n[1] += o.overlap;
        n[2] += o.approaching;
        n[3] += o.within_horizon;
        n[4] += o.collision;
    }
    const char* names[] = {"in_cone", "overlap", "approaching", "within_horizon", "collision"};
    for (int k = 0; k < 5; ++k) {
        if (k == 3 && extreme_horizon) continue;
        EXPECT_GE(n[k], at_least) << what << ": too few vectors with " << names[k] << " set";
        EXPECT_GE(g.size() - n[k], at_least) << what << ": too few vectors with " << names[k] << " clear";
    }
}


// Thesis Tables 4.2/4.3 (collision) and 4.4/4.5 (no collision), checked
// against the thesis' own numbers read from the RTL's beats.
template <class C>
void check_thesis_tables() {
    const std::vector<CollisionUnitIn> in = {
        {q(0x1000), q(0x1000), q(-0x199), q(-0x199), q(0), q(0), q(0x199), q(0x199), kThesisR2},
        {q(0xCC), q(0x199), q(0xCC), q(0x333), q(0x400), q(0xCC), q(0xCC), q(0x199), kThesisR2}};
    const Run run(in, C::params(), 0, false);
    auto bench = make_bench<C>(1);
    bench->record(true);
    uc::Stats st;
    ASSERT_EQ(bench->run(run.beats, run.expected, uc::kContinuous, 0, st, run.explain()), "");
    EXPECT_EQ(st.latency_min, C::timing().latency);
    EXPECT_EQ(st.latency_max, C::timing().latency);
    ASSERT_EQ(bench->recorded().size(), 2u);
    const uc::Bytes& b0 = bench->recorded()[0];
    const uc::Bytes& b1 = bench->recorded()[1];
    const CollisionUnitOut hit = axis::unpack_collision_unit_out(b0.data(), b0.size());
    const CollisionUnitOut miss = axis::unpack_collision_unit_out(b1.data(), b1.size());
    EXPECT_EQ(hit.r_sq, 0x2000000) << C::name();
    EXPECT_EQ(hit.vab_sq, 0x146B88) << C::name();
    EXPECT_TRUE(hit.dot_sq == Wide{0x28D710000000}) << C::name();
    EXPECT_TRUE(hit.lhs == 0) << C::name();
    EXPECT_TRUE(hit.rhs == Wide{0x3F40C699E0}) << C::name();
    EXPECT_TRUE(hit.in_cone && hit.approaching && !hit.overlap) << C::name();
    EXPECT_EQ(miss.r_sq, 0xAE6B9) << C::name();
    EXPECT_EQ(miss.vab_sq, 0x290A4) << C::name();
    EXPECT_TRUE(miss.dot_sq == Wide{0x1A5123A44}) << C::name();
    EXPECT_TRUE(miss.lhs == Wide{0x1A5123A440}) << C::name();
    EXPECT_TRUE(miss.rhs == Wide{0x7F201C170}) << C::name();
    EXPECT_FALSE(miss.in_cone || miss.overlap || miss.collision) << C::name();
    // Closest approach of the collision case: -dot / vab_sq = 6701056 / 1338248 = 5.0 s.
    const bool within = Wide{6701056} * 256 <= Wide{C::tau} * 1338248;
    EXPECT_EQ(hit.within_horizon, within) << C::name();
    EXPECT_EQ(hit.collision, C::policy == Policy::thesis || within) << C::name();
}

template <class C>
void check_edge_cases() {
    const Run run(edge_inputs(), C::params(), 0, false);
    auto bench = make_bench<C>(2);
    uc::Stats total;
    for (const uc::Traffic* t : {&uc::kContinuous, &uc::kBackPressure, &uc::kHeavyBackPressure}) {
        uc::Stats st;
        ASSERT_EQ(bench->run(run.beats, run.expected, *t, 2, st, run.explain()), "");
        ASSERT_EQ(st.beats, run.beats.size());
        total.add(st);
    }
    print(C::name() + " edge cases", total);
}

// The main equivalence run: 100,000 vectors back to back, output always
// ready. Every transaction must show exactly latency L and II.
template <class C>
void check_random_continuous() {
    const uint64_t seed = uc::seed_or(0xCD000000u + static_cast<unsigned>(C::policy) * 2 + C::pipelined + C::seed_offset);
    const Run run = random_run(seed, kRandomVectors, C::params());
    expect_flag_coverage(C::name(), run.golden, kRandomVectors / 50, C::tau == 65535);
    auto bench = make_bench<C>(seed);
    uc::Stats st;
    ASSERT_EQ(bench->run(run.beats, run.expected, uc::kContinuous, seed, st, run.explain()), "");
    ASSERT_EQ(st.beats, kRandomVectors);
    EXPECT_EQ(st.exact_latency, kRandomVectors) << C::name() << ": every latency must be exactly L";
    EXPECT_EQ(st.gap_min, C::timing().ii) << C::name() << ": back-to-back input must go at II";
    // First beat accepted at edge 1, the last at 1 + (n-1) II, its result
    // valid L edges later and taken at the next one.
    EXPECT_EQ(st.cycles, (kRandomVectors - 1) * C::timing().ii + C::timing().latency + 2)
        << C::name() << ": the whole run must take (n-1) II + L + 2 cycles";
    const uint64_t busy = C::pipelined ? 0 : (kRandomVectors - 1) * (C::timing().ii - 1) + C::timing().latency - 1;
    EXPECT_EQ(st.not_ready_cycles, busy) << C::name() << ": s_tready low only while busy";
    print(C::name() + " random, " + uc::kContinuous.name, st);
}

template <class C>
void check_random_gaps_and_back_pressure() {
    uint64_t mode = 0;
    for (const uc::Traffic* t : {&uc::kGaps, &uc::kBackPressure, &uc::kHeavyBackPressure}) {
        const uint64_t seed =
            uc::seed_or(0xCD001000u + static_cast<unsigned>(C::policy) * 2 + C::pipelined + 16 * mode++ + C::seed_offset);
        const std::size_t n = t == &uc::kHeavyBackPressure ? kRandomVectors / 4 : kRandomVectors / 2;
        const Run run = random_run(seed, n, C::params());
        auto bench = make_bench<C>(seed);
        uc::Stats st;
        ASSERT_EQ(bench->run(run.beats, run.expected, *t, seed, st, run.explain()), "");
        ASSERT_EQ(st.beats, n);
        if (t->ready < 1.0) {
            EXPECT_GT(st.stalled_cycles, n / 4) << C::name() << ": the traffic must stall the output";
        }
        print(C::name() + " random, " + t->name, st);
    }
}

// Reset in the middle of a stream: the unit forgets every beat in flight,
// then works from a clean state.
template <class C>
void check_reset_mid_stream() {
    const uint64_t seed = uc::seed_or(0xCD002000u + C::pipelined + C::seed_offset);
    const Run run = random_run(seed, 2000, C::params());
    auto bench = make_bench<C>(seed);
    for (uint64_t stop : {3u, 13u, 41u, 97u}) {
        uc::Stats st;
        ASSERT_EQ(bench->run(run.beats, run.expected, uc::kBackPressure, seed + stop, st, run.explain(), stop), "");
        bench->reset(1);
        EXPECT_EQ(CdPorts::m_valid(bench->model()), 0) << C::name() << ": TVALID after reset";
        EXPECT_EQ(CdPorts::s_ready(bench->model()), 1) << C::name() << ": TREADY after reset";
        ASSERT_EQ(bench->run(run.beats, run.expected, uc::kBackPressure, seed + stop, st, run.explain(), 0, false),
                  "");
    }
}

// One ctest per configuration and check.
#define UC_TESTS(Suite, C)                                                               \
    TEST(Suite, ThesisTables4_2To4_5) { check_thesis_tables<C>(); }                      \
    TEST(Suite, EdgeCases) { check_edge_cases<C>(); }                                    \
    TEST(Suite, RandomContinuous) { check_random_continuous<C>(); }                      \
    TEST(Suite, RandomGapsAndBackPressure) { check_random_gaps_and_back_pressure<C>(); } \
    TEST(Suite, ResetMidStream) { check_reset_mid_stream<C>(); }

UC_TESTS(IterativeThesisTau0, IterThesis)
UC_TESTS(IterativeRvoTau1024, IterRvo)
UC_TESTS(PipelinedThesisTau65535, PipeThesis)
UC_TESTS(PipelinedRvoTau1024, PipeRvo)
UC_TESTS(PipelinedFiveStagesThesisTau65535, PipeThesisS5)
UC_TESTS(PipelinedFourStagesRvoTau1024, PipeRvoS4)
UC_TESTS(PipelinedThreeStagesRvoTau1024, PipeRvoS3)

// The RTL is written against these places of the fields
// (tlm/protocol/axis_fields.cpp); if the table moves a field, this fails
// before the random vectors do.
TEST(Packing, FieldTableMatchesTheRtlPorts) {
    const axis::Interface& i = axis::interface_of(axis::Unit::collision_unit);
    ASSERT_EQ(i.inputs.size(), 1u);
    ASSERT_EQ(i.outputs.size(), 1u);
    EXPECT_EQ(i.inputs[0].name, "s_axis_pair");
    EXPECT_EQ(i.outputs[0].name, "m_axis_result");
    EXPECT_EQ(i.inputs[0].tdata_bits, 160u);
    EXPECT_EQ(i.outputs[0].tdata_bits, 344u);
    struct Place {
        const char* name;
        unsigned lsb, width;
        bool is_signed;
    };
    const Place in[] = {{"x1", 0, 16, true},    {"y1", 16, 16, true},  {"vx1", 32, 16, true},
                        {"vy1", 48, 16, true},  {"x2", 64, 16, true},  {"y2", 80, 16, true},
                        {"vx2", 96, 16, true},  {"vy2", 112, 16, true}, {"r2", 128, 32, false}};
    const Place out[] = {{"r_sq", 0, 34, false},      {"vab_sq", 40, 34, false},      {"dot", 80, 35, true},
                         {"dot_sq", 120, 68, false},  {"lhs", 192, 68, false},        {"rhs", 264, 66, false},
                         {"in_cone", 336, 1, false},  {"overlap", 337, 1, false},     {"approaching", 338, 1, false},
                         {"within_horizon", 339, 1, false}, {"collision", 340, 1, false}};
    ASSERT_EQ(i.inputs[0].fields.size(), 9u);
    for (unsigned k = 0; k < 9; ++k) {
        const axis::PlacedField& f = i.inputs[0].fields[k];
        EXPECT_EQ(f.field.name, in[k].name);
        EXPECT_EQ(f.lsb, in[k].lsb) << in[k].name;
        EXPECT_EQ(f.field.width, in[k].width) << in[k].name;
        EXPECT_EQ(f.field.is_signed, in[k].is_signed) << in[k].name;
    }
    ASSERT_EQ(i.outputs[0].fields.size(), 11u);
    for (unsigned k = 0; k < 11; ++k) {
        const axis::PlacedField& f = i.outputs[0].fields[k];
        EXPECT_EQ(f.field.name, out[k].name);
        EXPECT_EQ(f.lsb, out[k].lsb) << out[k].name;
        EXPECT_EQ(f.field.width, out[k].width) << out[k].name;
        EXPECT_EQ(f.field.is_signed, out[k].is_signed) << out[k].name;
    }
    VerilatedContext ctx;
    Vcollision_unit_iter_rvo m{&ctx, "dut"};
    EXPECT_EQ(uc::wide_words(m.s_axis_pair_tdata), (160u + 31) / 32);
    EXPECT_EQ(uc::wide_words(m.m_axis_result_tdata), (344u + 31) / 32);
    m.final();
}

}  // namespace
