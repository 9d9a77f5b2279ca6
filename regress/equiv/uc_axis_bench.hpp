// A lean cycle-level testbench for one Verilated (--cc) block with one
// AXI4-Stream input channel and one output channel (update_unit,
// collision_unit). No SystemC: the bench toggles aclk itself.
//
// Every cycle it checks the pins against a reference model of the timing
// contract (docs/rtl_axis_unit_pipe.md, "Timing and stalls"):
//   - beats leave in order, each exactly once, with the golden TDATA (byte
//     for byte, pads and reserved bits included), TUSER and TLAST;
//   - a beat accepted at edge A enters the output register at edge
//     V = max(A + L, edge the previous result was taken), so TVALID is high
//     from A + L on unless the output was stalled;
//   - s_tready: iterative (II = L): no beat in flight, or the one in flight
//     leaves in this cycle; pipelined (II = 1): fewer beats in flight than
//     registers (L + 1: input register, L - 1 stages, output register), or
//     the output is being taken;
//   - AXI4-Stream rules: TVALID held until TREADY, TDATA/TUSER/TLAST stable
//     while stalled, consecutive acceptances at least II cycles apart.
// The master obeys AXI4-Stream too (TVALID held until accepted) and drives
// junk on TDATA/TUSER/TLAST while TVALID is low.
#pragma once

#include <verilated.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "regress/common/test_seed.hpp"

namespace uc {

using mrca::test::mix;
using mrca::test::seed_or;
using mrca::test::hex;

using Bytes = std::vector<uint8_t>;

inline uint64_t sample_seed(uint64_t seed, uint64_t index) { return mix(seed ^ mix(index)); }

// TDATA bytes (little end first, as axis::pack gives them) <-> Verilator words.
template <std::size_t N>
void to_wide(VlWide<N>& w, const Bytes& b) {
    for (std::size_t i = 0; i < N; ++i) {
        uint32_t word = 0;
        for (std::size_t k = 0; k < 4; ++k) {
            const std::size_t j = 4 * i + k;
            if (j < b.size()) word |= static_cast<uint32_t>(b[j]) << (8 * k);
        }
        w[i] = word;
    }
}
template <std::size_t N>
void from_wide(const VlWide<N>& w, Bytes& b) {
    for (std::size_t j = 0; j < b.size(); ++j) b[j] = static_cast<uint8_t>(w[j / 4] >> (8 * (j % 4)));
}
template <std::size_t N>
constexpr std::size_t wide_words(const VlWide<N>&) { return N; }
template <class T>
constexpr std::size_t wide_words(const T&) { return 0; }  // not a wide port

// Accessors of a model's two channels, by their PG105 names.
#define UC_AXIS_PORTS(Name, S, M)                                               \
    struct Name {                                                               \
        template <class T> static auto& s_valid(T& t) { return t.S##_tvalid; }  \
        template <class T> static auto& s_ready(T& t) { return t.S##_tready; }  \
        template <class T> static auto& s_data(T& t) { return t.S##_tdata; }    \
        template <class T> static auto& s_user(T& t) { return t.S##_tuser; }    \
        template <class T> static auto& s_last(T& t) { return t.S##_tlast; }    \
        template <class T> static auto& m_valid(T& t) { return t.M##_tvalid; }  \
        template <class T> static auto& m_ready(T& t) { return t.M##_tready; }  \
        template <class T> static auto& m_data(T& t) { return t.M##_tdata; }    \
        template <class T> static auto& m_user(T& t) { return t.M##_tuser; }    \
        template <class T> static auto& m_last(T& t) { return t.M##_tlast; }    \
    }

struct Beat {
    Bytes tdata;
    uint16_t tuser = 0;
    bool tlast = false;
};

struct Timing {
    unsigned latency = 1;
    unsigned ii = 1;
    bool pipelined = false;
    // Registers a beat can occupy: the iterative unit holds one beat in
    // flight and one in its output register.
    unsigned capacity() const { return pipelined ? latency + 1 : 2; }
};

struct Traffic {
    const char* name;
    double offer;  // chance per cycle that an idle master offers its next beat
    double ready;  // chance per cycle that the slave's TREADY is high
};
inline const Traffic kContinuous{"continuous input", 1.0, 1.0};
inline const Traffic kGaps{"random input gaps", 0.35, 1.0};
inline const Traffic kBackPressure{"random gaps and back-pressure", 0.7, 0.45};
inline const Traffic kHeavyBackPressure{"heavy back-pressure", 1.0, 0.12};

struct Stats {
    uint64_t beats = 0;        // results taken and checked
    uint64_t cycles = 0;       // clock cycles simulated and checked
    uint64_t latency_min = ~0ull, latency_max = 0;  // acceptance -> output valid
    uint64_t exact_latency = 0;                     // beats with latency == L
    uint64_t gap_min = ~0ull;                       // between two acceptances
    uint64_t stalled_cycles = 0;                    // TVALID && !TREADY
    uint64_t not_ready_cycles = 0;                  // s_tready low
    void add(const Stats& o) {
        beats += o.beats;
        cycles += o.cycles;
        latency_min = std::min(latency_min, o.latency_min);
        latency_max = std::max(latency_max, o.latency_max);
        exact_latency += o.exact_latency;
        gap_min = std::min(gap_min, o.gap_min);
        stalled_cycles += o.stalled_cycles;
        not_ready_cycles += o.not_ready_cycles;
    }
};

// Describes beat `index` and how `got` differs from the golden result.
using Explain = std::function<std::string(std::size_t index, const Bytes& got)>;

template <class Model, class Ports>
class AxisBench {
  public:
    AxisBench(std::string what, Timing timing, std::size_t in_bytes, std::size_t out_bytes, uint64_t seed)
        : what_(std::move(what)), timing_(timing), in_bytes_(in_bytes), out_bytes_(out_bytes) {
        // Registers start random: the reset must clear every one that matters.
        ctx_.randReset(2);
        ctx_.randSeed(static_cast<int>(seed & 0x7fffffff));
        model_ = std::make_unique<Model>(&ctx_, "dut");
        model_->aclk = 0;
        model_->aresetn = 0;
        model_->eval();
    }
    ~AxisBench() { model_->final(); }
    AxisBench(const AxisBench&) = delete;
    AxisBench& operator=(const AxisBench&) = delete;

    Model& model() { return *model_; }

    // Keeps the TDATA of every result taken from now on.
    void record(bool on) { record_ = on; recorded_.clear(); }
    const std::vector<Bytes>& recorded() const { return recorded_; }

    // Synchronous reset: aresetn low over `cycles` rising edges, master idle.
    void reset(unsigned cycles = 2) {
        Model& m = *model_;
        Ports::s_valid(m) = 0;
        Ports::m_ready(m) = 0;
        m.aresetn = 0;
        for (unsigned i = 0; i < cycles; ++i) tick();
        m.aresetn = 1;
        m.aclk = 0;
        m.eval();
    }

    // Streams `beats` through the unit; expected[i] is the golden TDATA of
    // beat i. Returns "" or the first failure, naming the block, the
    // traffic, the seed, the cycle and the beat. stop_after > 0 leaves the
    // run after that many cycles without checking completion.
    std::string run(const std::vector<Beat>& beats, const std::vector<Bytes>& expected, const Traffic& traffic,
                    uint64_t seed, Stats& st, const Explain& explain, uint64_t stop_after = 0,
                    bool start_with_reset = true) {
        if (start_with_reset) reset();
        Model& m = *model_;
        std::mt19937_64 rng(mix(seed ^ 0x7A4FF1Cull));
        const uint64_t offer_th = threshold(traffic.offer), ready_th = threshold(traffic.ready);
        const unsigned lat = timing_.latency;
        const std::size_t n = beats.size();

        struct Flight {
            std::size_t index;
            uint64_t accepted;  // edge
        };
        std::deque<Flight> pending;  // accepted, not yet in the output register
        bool out_full = false;
        std::size_t out_index = 0;
        std::size_t next = 0, taken = 0;
        bool offering = false, have_accept = false;
        uint64_t last_accept = 0, edge = 0;
        bool prev_stalled = false;
        Bytes got(out_bytes_), prev(out_bytes_);
        uint16_t prev_user = 0;
        bool prev_last = false;
        const uint64_t limit = 1000 + static_cast<uint64_t>(n + 2) * (lat + timing_.ii) * 40;

        auto where = [&](uint64_t at_edge) {
            return what_ + " [" + traffic.name + ", traffic seed " + hex(seed) + "] cycle before edge " +
                   std::to_string(at_edge) + ": ";
        };

        while (taken < n) {
            if (stop_after != 0 && edge >= stop_after) return "";
            if (edge > limit) {
                return where(edge) + "hang: " + std::to_string(taken) + " of " + std::to_string(n) +
                       " results after " + std::to_string(edge) + " cycles";
            }
            // Inputs of this cycle.
            if (!offering && next < n && rng() < offer_th) {
                offering = true;
                to_wide(Ports::s_data(m), beats[next].tdata);
                Ports::s_user(m) = beats[next].tuser;
                Ports::s_last(m) = beats[next].tlast;
            } else if (!offering) {
                junk(rng);
            }
            Ports::s_valid(m) = offering ? 1 : 0;
            const bool m_ready = rng() < ready_th;
            Ports::m_ready(m) = m_ready ? 1 : 0;
            m.aclk = 0;
            m.eval();

            // Outputs of this cycle against the reference model.
            const uint64_t e = edge + 1;
            const bool s_ready = Ports::s_ready(m) != 0;
            const bool m_valid = Ports::m_valid(m) != 0;
            const std::size_t in_flight = pending.size() + (out_full ? 1u : 0u);
            const bool want_ready =
                timing_.pipelined
                    ? (in_flight < timing_.capacity() || m_ready)
                    : (pending.empty() || (e - pending.front().accepted >= lat && (!out_full || m_ready)));
            if (s_ready != want_ready) {
                return where(e) + "s_tready is " + std::to_string(s_ready) + ", the timing contract says " +
                       std::to_string(want_ready) + " (beats in flight " + std::to_string(in_flight) +
                       (pending.empty() ? std::string()
                                        : ", oldest accepted at edge " + std::to_string(pending.front().accepted)) +
                       ", m_tready " + std::to_string(m_ready) + ")";
            }
            if (m_valid != out_full) {
                return where(e) + "m_tvalid is " + std::to_string(m_valid) + ", expected " +
                       std::to_string(out_full) +
                       (out_full ? " (result of beat " + std::to_string(out_index) + " lost or late)"
                                 : " (a result nobody asked for: duplicated or early)");
            }
            if (prev_stalled && !m_valid) return where(e) + "TVALID dropped before TREADY";
            if (m_valid) {
                from_wide(Ports::m_data(m), got);
                const uint16_t user = Ports::m_user(m);
                const bool last = Ports::m_last(m) != 0;
                if (prev_stalled && (got != prev || user != prev_user || last != prev_last)) {
                    return where(e) + "TDATA/TUSER/TLAST changed while stalled (beat " + std::to_string(out_index) +
                           ")";
                }
                if (got != expected[out_index]) {
                    return where(e) + "beat " + std::to_string(out_index) + " differs from golden: " +
                           explain(out_index, got);
                }
                if (user != beats[out_index].tuser || last != beats[out_index].tlast) {
                    return where(e) + "beat " + std::to_string(out_index) + " TUSER/TLAST " + std::to_string(user) +
                           "/" + std::to_string(last) + ", expected " + std::to_string(beats[out_index].tuser) +
                           "/" + std::to_string(beats[out_index].tlast);
                }
                prev = got;
                prev_user = user;
                prev_last = last;
            }
            const bool fire_in = offering && s_ready;
            const bool fire_out = m_valid && m_ready;
            prev_stalled = m_valid && !m_ready;
            if (prev_stalled) ++st.stalled_cycles;
            if (!s_ready) ++st.not_ready_cycles;

            // The rising edge.
            m.aclk = 1;
            m.eval();
            edge = e;
            ++st.cycles;

            // The reference model follows the edge.
            if (fire_out) {
                if (record_) recorded_.push_back(got);
                out_full = false;
                ++taken;
                ++st.beats;
            }
            if (!out_full && !pending.empty() && e - pending.front().accepted >= lat) {
                const uint64_t latency = e - pending.front().accepted;
                st.latency_min = std::min(st.latency_min, latency);
                st.latency_max = std::max(st.latency_max, latency);
                if (latency == lat) ++st.exact_latency;
                out_full = true;
                out_index = pending.front().index;
                pending.pop_front();
            }
            if (fire_in) {
                if (have_accept) {
                    const uint64_t gap = e - last_accept;
                    if (gap < timing_.ii) {
                        return where(e) + "beat " + std::to_string(next) + " accepted " + std::to_string(gap) +
                               " cycles after the previous one, II is " + std::to_string(timing_.ii);
                    }
                    st.gap_min = std::min(st.gap_min, gap);
                }
                have_accept = true;
                last_accept = e;
                pending.push_back({next, e});
                ++next;
                offering = false;
            }
        }
        return "";
    }

  private:
    static uint64_t threshold(double p) {
        if (p >= 1.0) return ~0ull;
        return static_cast<uint64_t>(p * 18446744073709551615.0);
    }
    // Junk on the input channel while TVALID is low (TDATA keeps its width:
    // Verilator wants the unused top bits of a word clear).
    void junk(std::mt19937_64& rng) {
        Bytes b(in_bytes_);
        for (uint8_t& x : b) x = static_cast<uint8_t>(rng());
        to_wide(Ports::s_data(*model_), b);
        Ports::s_user(*model_) = static_cast<uint16_t>(rng());
        Ports::s_last(*model_) = static_cast<uint8_t>(rng() & 1);
    }
    void tick() {
        model_->aclk = 0;
        model_->eval();
        model_->aclk = 1;
        model_->eval();
    }

    std::string what_;
    Timing timing_;
    std::size_t in_bytes_;
    std::size_t out_bytes_;
    VerilatedContext ctx_;
    std::unique_ptr<Model> model_;
    bool record_ = false;
    std::vector<Bytes> recorded_;
};

}  // namespace uc
