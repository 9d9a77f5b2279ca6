// The Verilated half of the pool_arbiter equivalence bench (see
// pool_arbiter_equiv_test.cpp): the model at its pins, C++ units timed as
// protocol::TimedTarget, C++ clients following the script. No SystemC here.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "Vpool_arbiter_c3u1.h"
#include "Vpool_arbiter_c4u3.h"
#include "Vpool_arbiter_c8u1.h"
#include "Vpool_arbiter_c8u2.h"
#include "pool_arbiter_bench.hpp"
#include "verilated.h"

namespace pool_bench {
namespace {

// --- the RTL run -------------------------------------------------------------
// A W-bit field (W <= 32, never crossing a 32-bit word) of a Verilated port.
template <class S>
uint32_t get_field(const S& s, unsigned lo, unsigned w) {
    const uint64_t mask = (uint64_t{1} << w) - 1;
    if constexpr (std::is_integral_v<S>) {
        return static_cast<uint32_t>((static_cast<uint64_t>(s) >> lo) & mask);
    } else {
        return static_cast<uint32_t>((s[lo / 32] >> (lo % 32)) & mask);
    }
}
template <class S>
void set_field(S& s, unsigned lo, unsigned w, uint32_t v) {
    const uint64_t mask = (uint64_t{1} << w) - 1;
    if constexpr (std::is_integral_v<S>) {
        uint64_t x = static_cast<uint64_t>(s);
        x = (x & ~(mask << lo)) | ((uint64_t{v} & mask) << lo);
        s = static_cast<S>(x);
    } else {
        uint32_t x = s[lo / 32];
        const uint32_t m32 = static_cast<uint32_t>(mask << (lo % 32));
        s[lo / 32] = (x & ~m32) | ((v << (lo % 32)) & m32);
    }
}
template <class S>
bool get_bit(const S& s, unsigned i) {
    return get_field(s, i, 1) != 0;
}
template <class S>
void set_bit(S& s, unsigned i, bool v) {
    set_field(s, i, 1, v ? 1u : 0u);
}

// One unit at the pins, timed as protocol::TimedTarget.
struct PinUnit {
    unsigned index = 0, latency = 1, ii = 1;
    uint64_t next_accept = 0;
    struct Job {
        uint64_t ready;
        uint32_t tag;
        uint16_t tuser;
        std::size_t record;  // its grant in the record
        bool shown;
    };
    std::deque<Job> jobs;  // accepted, result not yet taken (in order)
    bool ready_at(uint64_t e) const { return e >= next_accept; }
    // The head result shows at edge e if it was ready by e-1 (and the one
    // before it was taken by e-1, which popping ensures).
    bool shows_at(uint64_t e) const { return !jobs.empty() && jobs.front().ready + 1 <= e; }
};

template <class M>
Record run_model(const Script& s, std::size_t units) {
    constexpr unsigned InW = 32, OutW = 32;
    const std::size_t m = s.clients.size();
    Record rec;
    rec.grants.resize(units);
    rec.deliveries.resize(m);
    VerilatedContext ctx;
    ctx.randReset(2);  // registers start random: the reset must clear them
    M dut(&ctx);
    std::vector<PinUnit> pu(units);
    for (std::size_t k = 0; k < units; ++k) pu[k] = {static_cast<unsigned>(k), s.latency, s.ii, 0, {}};
    std::vector<ClientState> st(m);
    // Pin client c: its request shows since edge req_since[c] (0: none).
    std::vector<uint64_t> req_since(m, 0);
    std::vector<bool> req_on(m, false);
    std::vector<uint64_t> res_seen(m, 0);  // first edge the current result showed (0: none)
    // Per unit: the request it carries (for grant edges) and since when.
    std::vector<int> unit_client(units, -1);
    std::vector<uint32_t> unit_tag(units, 0);
    std::vector<uint64_t> unit_grant(units, 0);
    std::vector<bool> unit_hs_prev(units, false);
    std::vector<bool> res_prev_valid(m, false);
    std::vector<uint32_t> res_prev_data(m, 0);

    auto tick = [&] {
        dut.aclk = 1;
        dut.eval();
        dut.aclk = 0;
        dut.eval();
    };
    dut.aclk = 0;
    dut.aresetn = 0;
    dut.s_axis_req_tvalid = 0;
    dut.m_axis_req_tready = 0;
    dut.s_axis_res_tvalid = 0;
    dut.m_axis_res_tready = 0;
    dut.eval();
    for (int i = 0; i < 3; ++i) tick();
    dut.aresetn = 1;
    dut.eval();
    // Edge 0 happens with nothing visible, as at the TLM's time 0.
    tick();

    for (uint64_t e = 1;; ++e) {
        // --- inputs for the cycle before edge e (decided after edge e-1).
        for (std::size_t c = 0; c < m; ++c) {
            const ClientScript& cs = s.clients[c];
            if (!req_on[c] && st[c].may_issue(cs, e)) {
                req_on[c] = true;
                req_since[c] = e;
                st[c].in_flight = true;
            }
            set_bit(dut.s_axis_req_tvalid, c, req_on[c]);
            const uint32_t tag = req_on[c] ? cs.requests[st[c].next].tag : 0xDEADBEEFu;
            set_field(dut.s_axis_req_tdata, c * InW, InW, tag);
            set_field(dut.s_axis_req_tuser, c * 16, 16, static_cast<uint32_t>(c));
            set_bit(dut.s_axis_req_tlast, c, true);
            // TREADY: high once the current result has waited its back-pressure;
            // with none seen, high if the next result needs no wait.
            const std::size_t r = st[c].results;
            bool ready = false;
            if (r < cs.back_pressure.size()) {
                if (res_seen[c] != 0) ready = e >= res_seen[c] + cs.back_pressure[r];
                else ready = cs.back_pressure[r] == 0;
            }
            set_bit(dut.m_axis_res_tready, c, ready);
        }
        for (std::size_t k = 0; k < units; ++k) {
            set_bit(dut.m_axis_req_tready, k, pu[k].ready_at(e));
            const bool show = pu[k].shows_at(e);
            if (show && !pu[k].jobs.front().shown) {
                pu[k].jobs.front().shown = true;
                rec.grants[k][pu[k].jobs.front().record].shown = e - 1;
            }
            set_bit(dut.s_axis_res_tvalid, k, show);
            set_field(dut.s_axis_res_tdata, k * OutW, OutW,
                      show ? compute(pu[k].jobs.front().tag, static_cast<unsigned>(k)) : 0xBADC0DEu);
            set_field(dut.s_axis_res_tuser, k * 16, 16, show ? pu[k].jobs.front().tuser : 0xFFFFu);
            set_bit(dut.s_axis_res_tlast, k, show);
        }
        dut.eval();

        // --- sample just before edge e.
        // Requests on the units' channels.
        std::vector<bool> hs(units, false);
        for (std::size_t k = 0; k < units; ++k) {
            const bool v = get_bit(dut.m_axis_req_tvalid, k);
            if (!v) {
                if (unit_client[k] >= 0) rec.errors.push_back("unit " + std::to_string(k) + ": TVALID dropped");
                unit_client[k] = -1;
                continue;
            }
            const uint32_t tag = get_field(dut.m_axis_req_tdata, k * InW, InW);
            const unsigned user = get_field(dut.m_axis_req_tuser, k * 16, 16);
            const unsigned client = tag >> 24;
            if (user != client || !get_bit(dut.m_axis_req_tlast, k))
                rec.errors.push_back("unit " + std::to_string(k) + ": TUSER/TLAST not the client's");
            if (unit_client[k] >= 0 && unit_tag[k] != tag)
                rec.errors.push_back("unit " + std::to_string(k) + ": request changed while stalled");
            if (unit_client[k] < 0) {
                // A new request on this unit: granted at this edge, or at the
                // last one if it was pending then and this unit took one then.
                if (client >= m || !req_on[client] || s.clients[client].requests[st[client].next].tag != tag) {
                    rec.errors.push_back("unit " + std::to_string(k) + ": carries no pending request");
                    continue;
                }
                unit_client[k] = static_cast<int>(client);
                unit_tag[k] = tag;
                unit_grant[k] = (unit_hs_prev[k] && req_since[client] <= e - 1) ? e - 1 : e;
            }
            hs[k] = pu[k].ready_at(e);
        }
        // Client request TREADY must be the handshake of its unit.
        for (std::size_t c = 0; c < m; ++c) {
            bool expect = false;
            for (std::size_t k = 0; k < units; ++k) expect |= hs[k] && unit_client[k] == static_cast<int>(c);
            if (get_bit(dut.s_axis_req_tready, c) != expect)
                rec.errors.push_back("client " + std::to_string(c) + ": request TREADY at edge " + std::to_string(e) +
                                     " is not its unit's");
        }
        // Results to the clients.
        std::vector<bool> res_hs(units, false);
        for (std::size_t c = 0; c < m; ++c) {
            const bool v = get_bit(dut.m_axis_res_tvalid, c);
            const uint32_t d = get_field(dut.m_axis_res_tdata, c * OutW, OutW);
            if (res_prev_valid[c] && (!v || d != res_prev_data[c]))
                rec.errors.push_back("client " + std::to_string(c) + ": result changed while stalled at edge " +
                                     std::to_string(e));
            if (!v) {
                res_prev_valid[c] = false;
                continue;
            }
            if (res_seen[c] == 0) res_seen[c] = e;
            if (get_field(dut.m_axis_res_tuser, c * 16, 16) != c)
                rec.errors.push_back("client " + std::to_string(c) + ": a result with another client's TUSER");
            const bool take = get_bit(dut.m_axis_res_tready, c);
            // Which unit: exactly the one whose result TREADY follows.
            int from = -1;
            for (std::size_t k = 0; k < units; ++k)
                if (get_bit(dut.s_axis_res_tready, k) && pu[k].shows_at(e) &&
                    compute(pu[k].jobs.front().tag, static_cast<unsigned>(k)) == d)
                    from = static_cast<int>(k);
            if (take) {
                if (from < 0) {
                    rec.errors.push_back("client " + std::to_string(c) + ": took a result no unit gave");
                } else {
                    res_hs[static_cast<std::size_t>(from)] = true;
                }
                rec.deliveries[c].push_back({static_cast<unsigned>(c), e, d});
                st[c].delivered.push_back(e);
                ++st[c].results;
                res_seen[c] = 0;
                res_prev_valid[c] = false;
            } else {
                res_prev_valid[c] = true;
                res_prev_data[c] = d;
            }
        }
        for (std::size_t k = 0; k < units; ++k) {
            const bool tr = get_bit(dut.s_axis_res_tready, k);
            if (tr && pu[k].shows_at(e) && !res_hs[k])
                rec.errors.push_back("unit " + std::to_string(k) + ": result TREADY without a client taking it");
        }

        // --- edge e.
        tick();
        for (std::size_t k = 0; k < units; ++k) {
            unit_hs_prev[k] = hs[k];
            if (hs[k]) {
                const auto c = static_cast<std::size_t>(unit_client[k]);
                rec.grants[k].push_back({static_cast<unsigned>(k), static_cast<unsigned>(c), unit_grant[k], e,
                                         unit_tag[k]});
                pu[k].next_accept = e + pu[k].ii;
                pu[k].jobs.push_back({e + pu[k].latency, unit_tag[k], static_cast<uint16_t>(c),
                                      rec.grants[k].size() - 1, false});
                st[c].in_flight = false;
                st[c].last_accept = e;
                st[c].accepts.push_back(e);
                ++st[c].next;
                req_on[c] = false;
                unit_client[k] = -1;
            }
            if (res_hs[k]) pu[k].jobs.pop_front();
        }
        bool all = true;
        for (std::size_t c = 0; c < m; ++c) all &= st[c].results >= s.clients[c].requests.size();
        if (all) break;
        if (e > 2000000 || rec.errors.size() > 20) {
            rec.errors.push_back("RTL run does not finish");
            break;
        }
    }
    dut.final();
    return rec;
}

}  // namespace

Record run_rtl(const std::string& shape, const Script& s, std::size_t units) {
    if (shape == "c3u1") return run_model<Vpool_arbiter_c3u1>(s, units);
    if (shape == "c8u1") return run_model<Vpool_arbiter_c8u1>(s, units);
    if (shape == "c8u2") return run_model<Vpool_arbiter_c8u2>(s, units);
    if (shape == "c4u3") return run_model<Vpool_arbiter_c4u3>(s, units);
    throw std::invalid_argument("no pool_arbiter model " + shape);
}

}  // namespace pool_bench
