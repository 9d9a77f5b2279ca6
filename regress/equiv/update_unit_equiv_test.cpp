// rtl/src/update_unit.v against tlm/golden/update_unit: bit for bit and cycle
// for cycle, in both micro-architectures and two t_frac_bits settings.
//
// Every failure names the block, the micro-architecture, the traffic, the
// seed and the sample index; vector i of a run is a pure function of
// (seed, i) (uc::sample_seed), and MRCA_EQUIV_SEED=<seed> reruns a test
// with another seed.
#include <gtest/gtest.h>

#include <cinttypes>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "Vupdate_unit_iter.h"
#include "Vupdate_unit_iter_f8.h"
#include "Vupdate_unit_pipe.h"
#include "Vupdate_unit_pipe_f8.h"
#include "tlm/golden/update_unit.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "uc_axis_bench.hpp"

namespace {

using mrca::fixed::Q5_11;
using mrca::golden::UpdateUnitIn;
using mrca::golden::UpdateUnitOut;
using mrca::golden::UpdateUnitParams;
namespace axis = mrca::axis;

UC_AXIS_PORTS(UmPorts, s_axis_state, m_axis_prediction);

// One Verilated configuration: the -G parameters it was built with are in
// rtl/variants.cmake (the equiv entries).
template <class M, bool Pipe, unsigned F>
struct Config {
    using Model = M;
    static constexpr bool pipelined = Pipe;
    static constexpr unsigned t_frac_bits = F;
    static std::string name() {
        return std::string("update_unit/") + (Pipe ? "pipelined" : "iterative") + "/t_frac_bits=" + std::to_string(F);
    }
    static uc::Timing timing() { return Pipe ? uc::Timing{4, 1, true} : uc::Timing{8, 8, false}; }
};
using IterF0 = Config<Vupdate_unit_iter, false, 0>;
using PipeF0 = Config<Vupdate_unit_pipe, true, 0>;
using IterF8 = Config<Vupdate_unit_iter_f8, false, 8>;
using PipeF8 = Config<Vupdate_unit_pipe_f8, true, 8>;

constexpr std::size_t kRandomVectors = 100000;

Q5_11 q(int v) { return Q5_11::from_raw(static_cast<int16_t>(v)); }

std::string describe(const UpdateUnitIn& in) {
    std::ostringstream s;
    s << "{\"x\":" << in.x.raw() << ",\"y\":" << in.y.raw() << ",\"vx\":" << in.vx.raw() << ",\"vy\":" << in.vy.raw()
      << ",\"ax\":" << in.ax.raw() << ",\"ay\":" << in.ay.raw() << ",\"t\":" << in.t << "}";
    return s.str();
}

std::string describe(const UpdateUnitOut& o) {
    std::ostringstream s;
    s << "{\"xnew\":" << o.xnew.raw() << ",\"ynew\":" << o.ynew.raw() << ",\"vxnew\":" << o.vxnew.raw()
      << ",\"vynew\":" << o.vynew.raw() << ",\"overflow\":" << (o.overflow ? "true" : "false") << "}";
    return s.str();
}

// A 16-bit field: full range, the physical range, or an extreme.
int16_t field(std::mt19937_64& rng) {
    static const int16_t kExtremes[] = {-32768, -32767, -2048, -1, 0, 1, 2047, 32766, 32767};
    const unsigned pick = rng() % 10;
    if (pick < 4) return static_cast<int16_t>(rng());
    if (pick < 7) return static_cast<int16_t>(static_cast<int>(rng() % 4097) - 2048);
    if (pick < 9) return static_cast<int16_t>(static_cast<int>(rng() % 16385) - 8192);
    return kExtremes[rng() % (sizeof kExtremes / sizeof kExtremes[0])];
}

uint16_t time_field(std::mt19937_64& rng, unsigned f) {
    const uint16_t kSpecial[] = {0, 1, 2, 26, static_cast<uint16_t>(1u << f), 255, 256, 65535};
    const unsigned pick = rng() % 10;
    if (pick < 3) return static_cast<uint16_t>(rng());
    if (pick < 6) return static_cast<uint16_t>(rng() % 513);
    if (pick < 8) return static_cast<uint16_t>(rng() % 65);
    return kSpecial[rng() % (sizeof kSpecial / sizeof kSpecial[0])];
}

UpdateUnitIn random_input(uint64_t seed, std::size_t index, unsigned f) {
    std::mt19937_64 rng(uc::sample_seed(seed, index));
    UpdateUnitIn in;
    in.x = Q5_11::from_raw(field(rng));
    in.y = Q5_11::from_raw(field(rng));
    in.vx = Q5_11::from_raw(field(rng));
    in.vy = Q5_11::from_raw(field(rng));
    in.ax = Q5_11::from_raw(field(rng));
    in.ay = Q5_11::from_raw(field(rng));
    in.t = time_field(rng, f);
    return in;
}

// Inputs, golden results and the explanation of a mismatch, for one run.
struct Run {
    std::vector<UpdateUnitIn> inputs;
    std::vector<uc::Beat> beats;
    std::vector<uc::Bytes> expected;
    std::vector<UpdateUnitOut> golden;
    uint64_t seed = 0;
    bool random = false;

    Run(std::vector<UpdateUnitIn> in, unsigned f, uint64_t s, bool is_random)
        : inputs(std::move(in)), seed(s), random(is_random) {
        const UpdateUnitParams p{f};
        std::mt19937_64 side(uc::mix(seed ^ 0x51DEull));
        for (const UpdateUnitIn& v : inputs) {
            golden.push_back(mrca::golden::update_unit(v, p));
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
                s += ", rtl " + describe(axis::unpack_update_unit_out(got.data(), got.size()));
            } catch (const std::exception& e) {
                s += std::string(", rtl unreadable: ") + e.what();
            }
            return s + ", rtl tdata " + axis::tdata_hex(got.data(), got.size()) + ", golden tdata " +
                   axis::tdata_hex(expected[i].data(), expected[i].size());
        };
    }
};

Run random_run(uint64_t seed, std::size_t n, unsigned f) {
    std::vector<UpdateUnitIn> in;
    in.reserve(n);
    for (std::size_t i = 0; i < n; ++i) in.push_back(random_input(seed, i, f));
    return Run(std::move(in), f, seed, true);
}

// int16 extremes, zeros, both saturations, large t.
std::vector<UpdateUnitIn> edge_inputs(unsigned f) {
    const int kVals[] = {0, 1, -1, 32767, -32768};
    const uint16_t kTimes[] = {0, 1, 2, static_cast<uint16_t>(1u << f), 26, 32768, 65535};
    std::vector<UpdateUnitIn> out;
    for (uint16_t t : kTimes) {
        for (int i = 0; i < 125; ++i) {
            const int j = (i * 7 + 3) % 125;  // the y lane takes another combination
            UpdateUnitIn in;
            in.x = q(kVals[i % 5]);
            in.vx = q(kVals[(i / 5) % 5]);
            in.ax = q(kVals[i / 25]);
            in.y = q(kVals[j % 5]);
            in.vy = q(kVals[(j / 5) % 5]);
            in.ay = q(kVals[j / 25]);
            in.t = t;
            out.push_back(in);
        }
    }
    return out;
}

UpdateUnitIn thesis_table_4_1(unsigned f) {
    UpdateUnitIn in{q(0x1000), q(0x1800), q(0x333), q(0x333), q(0x14), q(0x14), 1};
    in.t = static_cast<uint16_t>(1u << f);  // 1 s at any t_frac_bits
    return in;
}

template <class C>
using Bench = uc::AxisBench<typename C::Model, UmPorts>;

template <class C>
std::unique_ptr<Bench<C>> make_bench(uint64_t seed) {
    return std::make_unique<Bench<C>>(C::name(), C::timing(), axis::request_bytes(axis::Unit::update_unit),
                                      axis::response_bytes(axis::Unit::update_unit), seed);
}

void print(const std::string& what, const uc::Stats& st) {
    std::printf("%s: %" PRIu64 " vectors, %" PRIu64 " cycles checked, latency %" PRIu64 "..%" PRIu64
                " (%" PRIu64 " exactly L), min acceptance gap %" PRIu64 ", %" PRIu64 " stalled output cycles, %" PRIu64
                " s_tready-low cycles\n",
                what.c_str(), st.beats, st.cycles, st.latency_min, st.latency_max, st.exact_latency, st.gap_min,
                st.stalled_cycles, st.not_ready_cycles);
}

template <class C>
void check_thesis_table() {
    auto bench = make_bench<C>(1);
    const Run run({thesis_table_4_1(C::t_frac_bits)}, C::t_frac_bits, 0, false);
    uc::Stats st;
    bench->record(true);
    ASSERT_EQ(bench->run(run.beats, run.expected, uc::kContinuous, 0, st, run.explain()), "");
    EXPECT_EQ(st.latency_min, C::timing().latency);
    EXPECT_EQ(st.latency_max, C::timing().latency);
    // Independently of the golden model: the thesis' own numbers, read from
    // the RTL's beat through the field table.
    ASSERT_EQ(bench->recorded().size(), 1u);
    const uc::Bytes& b = bench->recorded()[0];
    const UpdateUnitOut r = axis::unpack_update_unit_out(b.data(), b.size());
    EXPECT_EQ(r.xnew.raw(), 0x133D) << C::name();
    EXPECT_EQ(r.ynew.raw(), 0x1B3D) << C::name();
    EXPECT_EQ(r.vxnew.raw(), 0x347) << C::name();
    EXPECT_EQ(r.vynew.raw(), 0x347) << C::name();
    EXPECT_FALSE(r.overflow) << C::name();
}

template <class C>
void check_edge_cases() {
    const Run run(edge_inputs(C::t_frac_bits), C::t_frac_bits, 0, false);
    unsigned sat_hi = 0, sat_lo = 0;
    for (const UpdateUnitOut& o : run.golden) {
        sat_hi += o.overflow && (o.xnew.raw() == 32767 || o.vxnew.raw() == 32767);
        sat_lo += o.overflow && (o.xnew.raw() == -32768 || o.vxnew.raw() == -32768);
    }
    ASSERT_GT(sat_hi, 10u) << "edge vectors must saturate upwards";
    ASSERT_GT(sat_lo, 10u) << "edge vectors must saturate downwards";
    auto bench = make_bench<C>(2);
    uc::Stats total;
    for (const uc::Traffic* t : {&uc::kContinuous, &uc::kBackPressure, &uc::kHeavyBackPressure}) {
        uc::Stats st;
        const std::string err = bench->run(run.beats, run.expected, *t, 2, st, run.explain());
        ASSERT_EQ(err, "");
        ASSERT_EQ(st.beats, run.beats.size());
        total.add(st);
    }
    print(C::name() + " edge cases", total);
}

// The main equivalence run: 100,000 vectors back to back, output always
// ready. Every transaction must show exactly latency L and II.
template <class C>
void check_random_continuous() {
    const uint64_t seed = uc::seed_or(0x0D0E0000u + C::t_frac_bits * 2 + C::pipelined);
    const Run run = random_run(seed, kRandomVectors, C::t_frac_bits);
    unsigned ovf = 0;
    for (const UpdateUnitOut& o : run.golden) ovf += o.overflow;
    ASSERT_GT(ovf, kRandomVectors / 20) << "the random mix must saturate often";
    ASSERT_LT(ovf, kRandomVectors - kRandomVectors / 20) << "and often not";
    auto bench = make_bench<C>(seed);
    uc::Stats st;
    const std::string err = bench->run(run.beats, run.expected, uc::kContinuous, seed, st, run.explain());
    ASSERT_EQ(err, "");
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
        const uint64_t seed = uc::seed_or(0x0D0E1000u + C::t_frac_bits * 2 + C::pipelined + 16 * mode++);
        const std::size_t n = t == &uc::kHeavyBackPressure ? kRandomVectors / 4 : kRandomVectors / 2;
        const Run run = random_run(seed, n, C::t_frac_bits);
        auto bench = make_bench<C>(seed);
        uc::Stats st;
        const std::string err = bench->run(run.beats, run.expected, *t, seed, st, run.explain());
        ASSERT_EQ(err, "");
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
    const uint64_t seed = uc::seed_or(0x0D0E2000u + C::pipelined);
    const Run run = random_run(seed, 2000, C::t_frac_bits);
    auto bench = make_bench<C>(seed);
    for (uint64_t stop : {3u, 11u, 37u, 101u}) {
        uc::Stats st;
        ASSERT_EQ(bench->run(run.beats, run.expected, uc::kBackPressure, seed + stop, st, run.explain(), stop), "");
        bench->reset(1);
        EXPECT_EQ(UmPorts::m_valid(bench->model()), 0) << C::name() << ": TVALID after reset";
        EXPECT_EQ(UmPorts::s_ready(bench->model()), 1) << C::name() << ": TREADY after reset";
        ASSERT_EQ(bench->run(run.beats, run.expected, uc::kBackPressure, seed + stop, st, run.explain(), 0, false),
                  "");
    }
}

// One ctest per configuration and check.
#define UC_TESTS(Suite, C)                                                               \
    TEST(Suite, ThesisTable4_1) { check_thesis_table<C>(); }                             \
    TEST(Suite, EdgeCases) { check_edge_cases<C>(); }                                    \
    TEST(Suite, RandomContinuous) { check_random_continuous<C>(); }                      \
    TEST(Suite, RandomGapsAndBackPressure) { check_random_gaps_and_back_pressure<C>(); } \
    TEST(Suite, ResetMidStream) { check_reset_mid_stream<C>(); }

UC_TESTS(IterativeTFracBits0, IterF0)
UC_TESTS(PipelinedTFracBits0, PipeF0)
UC_TESTS(IterativeTFracBits8, IterF8)
UC_TESTS(PipelinedTFracBits8, PipeF8)

// The RTL is written against these places of the fields
// (tlm/protocol/axis_fields.cpp); if the table moves a field, this fails
// before the random vectors do.
TEST(Packing, FieldTableMatchesTheRtlPorts) {
    const axis::Interface& i = axis::interface_of(axis::Unit::update_unit);
    ASSERT_EQ(i.inputs.size(), 1u);
    ASSERT_EQ(i.outputs.size(), 1u);
    EXPECT_EQ(i.inputs[0].name, "s_axis_state");
    EXPECT_EQ(i.outputs[0].name, "m_axis_prediction");
    EXPECT_EQ(i.inputs[0].tdata_bits, 112u);
    EXPECT_EQ(i.outputs[0].tdata_bits, 72u);
    const char* in_names[] = {"x", "y", "vx", "vy", "ax", "ay", "t"};
    ASSERT_EQ(i.inputs[0].fields.size(), 7u);
    for (unsigned k = 0; k < 7; ++k) {
        EXPECT_EQ(i.inputs[0].fields[k].field.name, in_names[k]);
        EXPECT_EQ(i.inputs[0].fields[k].lsb, 16 * k);
        EXPECT_EQ(i.inputs[0].fields[k].field.width, 16u);
        EXPECT_EQ(i.inputs[0].fields[k].field.is_signed, k < 6);
    }
    const char* out_names[] = {"xnew", "ynew", "vxnew", "vynew", "overflow"};
    ASSERT_EQ(i.outputs[0].fields.size(), 5u);
    for (unsigned k = 0; k < 5; ++k) {
        EXPECT_EQ(i.outputs[0].fields[k].field.name, out_names[k]);
        EXPECT_EQ(i.outputs[0].fields[k].lsb, 16 * k);
    }
    VerilatedContext ctx;
    Vupdate_unit_iter m{&ctx, "dut"};
    EXPECT_EQ(uc::wide_words(m.s_axis_state_tdata), (112u + 31) / 32);
    EXPECT_EQ(uc::wide_words(m.m_axis_prediction_tdata), (72u + 31) / 32);
    m.final();
}

}  // namespace
