// Cycle-level bench for one Verilated (--cc) velocity_selector model: one
// AXI4-Stream master on s_axis_candidate, one slave on m_axis_velocity, no
// SystemC (the bench toggles aclk itself).
//
// Every cycle it checks, against the timing contract of
// docs/rtl_velocity_selector.md:
//   - s_axis_candidate_tready is high exactly while no selection is in
//     flight or the one in flight hands its result over in this cycle (one
//     selection at a time, the next from the edge that transfers the result);
//   - a beat accepted at edge k raises m_axis_velocity_tvalid first after
//     edge k + latency (thesis 38, rvo 20, rvo stop / invalid index 2),
//     whatever the back-pressure;
//   - the beat equals axis::pack(golden::velocity_selector(...)) bit for bit
//     (reserved bits included), with the input's TUSER and TLAST;
//   - AXI4-Stream: TVALID held until TREADY, TDATA/TUSER/TLAST stable while
//     stalled, exactly one output beat per input beat.
// The master drives junk on TDATA/TUSER/TLAST while its TVALID is low.
#pragma once

#include <verilated.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "regress/common/test_seed.hpp"
#include "tlm/golden/cordic.hpp"
#include "tlm/golden/velocity_selector.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace vs {

using mrca::test::mix;
using mrca::test::seed_or;
using mrca::test::hex;

using mrca::axis::Bytes;
namespace golden = mrca::golden;
namespace fixed = mrca::fixed;

inline uint64_t bytes_to_u64(const Bytes& b) {
    uint64_t v = 0;
    for (std::size_t i = b.size(); i-- > 0;) v = (v << 8) | b[i];
    return v;
}

struct Vector {
    golden::VelocitySelectorIn in;
    uint16_t tuser = 0;
    bool tlast = false;
};

struct Expected {
    uint64_t tdata = 0;  // 40 bits
    uint16_t tuser = 0;
    bool tlast = false;
    unsigned latency = 0;
    std::string what;  // the vector, for failure messages
};

inline Expected expect(const Vector& v, const golden::VelocitySelectorParams& p, unsigned cordic_latency) {
    golden::GoldenCordic cordic;
    const golden::VelocitySelectorOut out = golden::velocity_selector(v.in, p, cordic);
    Expected e;
    e.tdata = bytes_to_u64(mrca::axis::pack(out));
    e.tuser = v.tuser;
    e.tlast = v.tlast;
    if (p.policy == golden::Policy::thesis) {
        e.latency = 2 + 2 * cordic_latency;
    } else {
        const auto& rom = golden::rvo_candidate_rom(p.rvo);
        const bool cordic_used = v.in.index < rom.size() && rom[v.in.index].speed_num != 0;
        e.latency = 2 + (cordic_used ? cordic_latency : 0);
    }
    char buf[200];
    std::snprintf(buf, sizeof buf, "vx=%d vy=%d speed=%d phase=%d index=%u tuser=%u tlast=%d", v.in.vx.raw(),
                  v.in.vy.raw(), v.in.speed.raw(), v.in.phase.raw(), static_cast<unsigned>(v.in.index),
                  static_cast<unsigned>(v.tuser), v.tlast ? 1 : 0);
    e.what = buf;
    return e;
}

struct Stats {
    uint64_t beats = 0;
    uint64_t cycles = 0;
    uint64_t stalls = 0;  // output cycles with TVALID and not TREADY
    std::vector<std::string> failures;
    void fail(const std::string& s) {
        if (failures.size() < 10) failures.push_back(s);
    }
};

// Runs `n` vectors (vector i from gen(i)) through model M. in_gap / out_stall
// are the probabilities that the master holds TVALID low in a cycle and that
// the slave holds TREADY low.
template <class M>
Stats run(const char* name, const golden::VelocitySelectorParams& p, unsigned cordic_latency, uint64_t seed,
          uint64_t n, const std::function<Vector(uint64_t)>& gen, double in_gap, double out_stall) {
    auto ctx = std::make_unique<VerilatedContext>();
    ctx->randReset(2);  // registers start random: the reset must clear them
    ctx->randSeed(static_cast<int>(seed & 0x7fffffff));
    auto m = std::make_unique<M>(ctx.get(), name);
    std::mt19937_64 rng(mix(seed ^ 0x5eed));
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    Stats st;

    auto set_in = [&](const Bytes& b) {
        for (int w = 0; w < 3; ++w) {
            uint32_t word = 0;
            for (int k = 3; k >= 0; --k) {
                const std::size_t i = static_cast<std::size_t>(4 * w + k);
                word = (word << 8) | (i < b.size() ? b[i] : 0u);
            }
            m->s_axis_candidate_tdata[w] = word;
        }
    };
    auto junk = [&]() {
        Bytes b(10);
        for (auto& x : b) x = static_cast<uint8_t>(rng());
        set_in(b);
        m->s_axis_candidate_tuser = static_cast<uint16_t>(rng());
        m->s_axis_candidate_tlast = static_cast<uint8_t>(rng() & 1);
    };

    // Reset: 4 cycles of aresetn low, inputs junk.
    m->aclk = 0;
    m->aresetn = 0;
    m->s_axis_candidate_tvalid = 0;
    m->m_axis_velocity_tready = 0;
    junk();
    for (int i = 0; i < 4; ++i) {
        m->aclk = 0;
        m->eval();
        m->aclk = 1;
        m->eval();
    }
    m->aresetn = 1;

    uint64_t edge = 0;      // edges since reset release
    uint64_t next = 0;      // next vector to send
    bool offering = false;  // master TVALID high
    Vector cur;
    bool busy = false;  // a selection in flight
    Expected exp;
    uint64_t accept_edge = 0;
    bool seen_valid = false;
    bool prev_stalled = false;
    uint64_t prev_data = 0;
    uint16_t prev_user = 0;
    uint8_t prev_last = 0;
    const uint64_t limit = n * (3 * cordic_latency + 60) + 1000;

    while (st.beats < n && st.failures.empty()) {
        if (++st.cycles > limit) {
            st.fail(std::string(name) + ": deadlock, beats " + std::to_string(st.beats));
            break;
        }
        m->aclk = 0;
        // Master.
        if (!offering && next < n && u01(rng) >= in_gap) {
            cur = gen(next);
            offering = true;
        }
        if (offering) {
            set_in(mrca::axis::pack(cur.in));
            m->s_axis_candidate_tuser = cur.tuser;
            m->s_axis_candidate_tlast = cur.tlast;
        } else {
            junk();
        }
        m->s_axis_candidate_tvalid = offering;
        const bool out_ready = u01(rng) >= out_stall;
        m->m_axis_velocity_tready = out_ready;
        m->eval();

        const std::string at = std::string(name) + " seed " + hex(seed) + " vector " + std::to_string(st.beats) +
                               " edge " + std::to_string(edge) + ": ";
        // Output.
        const bool ov = m->m_axis_velocity_tvalid;
        // s_tready: exactly while idle or while the result transfers.
        const bool free = !busy || (ov && out_ready);
        if (static_cast<bool>(m->s_axis_candidate_tready) != free)
            st.fail(at + "s_axis_candidate_tready " + std::to_string(m->s_axis_candidate_tready) +
                    (free ? " while free" : " while busy"));
        const uint64_t od = m->m_axis_velocity_tdata;
        if (prev_stalled) {
            if (!ov) st.fail(at + "m_axis_velocity_tvalid dropped while stalled");
            if (od != prev_data || m->m_axis_velocity_tuser != prev_user || m->m_axis_velocity_tlast != prev_last)
                st.fail(at + "m_axis_velocity TDATA/TUSER/TLAST changed while stalled");
        }
        if (ov) {
            if (!busy) {
                st.fail(at + "m_axis_velocity_tvalid with no selection in flight");
            } else if (!seen_valid) {
                seen_valid = true;
                if (edge - accept_edge != exp.latency)
                    st.fail(at + "latency " + std::to_string(edge - accept_edge) + " != " +
                            std::to_string(exp.latency) + " for " + exp.what);
                if (od != exp.tdata || m->m_axis_velocity_tuser != exp.tuser ||
                    static_cast<bool>(m->m_axis_velocity_tlast) != exp.tlast)
                    st.fail(at + "tdata " + hex(od) + " tuser " + std::to_string(m->m_axis_velocity_tuser) +
                            " tlast " + std::to_string(m->m_axis_velocity_tlast) + ", golden " + hex(exp.tdata) +
                            " tuser " + std::to_string(exp.tuser) + " tlast " + std::to_string(exp.tlast) +
                            " for " + exp.what);
            }
        } else if (busy && !seen_valid && edge - accept_edge > exp.latency + 200) {
            st.fail(at + "m_axis_velocity_tvalid low at latency " + std::to_string(edge - accept_edge) + " for " +
                    exp.what);
        }
        prev_stalled = ov && !out_ready;
        if (prev_stalled) ++st.stalls;
        prev_data = od;
        prev_user = m->m_axis_velocity_tuser;
        prev_last = m->m_axis_velocity_tlast;
        const bool in_hs = offering && m->s_axis_candidate_tready;
        const bool out_hs = ov && out_ready;

        m->aclk = 1;
        m->eval();
        ++edge;
        if (out_hs && busy) {
            busy = false;
            ++st.beats;
        }
        if (in_hs) {
            busy = true;
            seen_valid = false;
            accept_edge = edge;
            exp = expect(cur, p, cordic_latency);
            offering = false;
            ++next;
        }
    }
    m->final();
    return st;
}

}  // namespace vs
