// rtl/src/pool_arbiter.v against tlm/protocol/round_robin_arbiter.*: the same
// seeded request streams from several clients go once through the TLM
// RoundRobinArbiter with TLM TimedTarget units and once through the
// Verilated pool_arbiter with C++ units of the same latency and II at its
// pins; every grant (unit, client, grant cycle, acceptance cycle, request)
// and every result delivery (client, cycle, payload) must be equal.
//
// Edge t of the RTL is SystemC time t * T. A client's request shows (TVALID)
// from just after the edge its previous request was taken plus its gap, so
// its TLM BEGIN_REQ is one edge later; a result that first shows at edge v
// is taken at v + back-pressure (TREADY low meanwhile), the TLM END_RESP at
// that edge. A client keeps at most max_outstanding requests without result.
// The C++ units are TimedTarget at the pins: a request taken at edge a (not
// before the previous + II) has its result from just after a + L, one result
// at a time, never stalled by a held result. Where the TLM does several
// things at one time its order is SystemC's: where two units' next results
// follow END_RESPs at the same edge, they reach the arbiter in the order the
// units' response methods run in the next delta, the reverse of the order
// their END_RESPs came in (Accellera SystemC, observed: issuing them in
// ascending unit order makes the TLM take unit 2's result before unit 1's).
// The bench issues them in descending unit order, so that one client's
// results that arrive together are ordered by unit index, the RTL's rule.
//
// SystemC elaborates once per process: each test is one TLM run (ctest runs
// every test in its own process). MRCA_EQUIV_SEED replays another seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "pool_arbiter_bench.hpp"
#include "tlm/protocol/round_robin_arbiter.hpp"
#include "tlm/protocol/timed_target.hpp"

namespace {

using namespace pool_bench;
namespace protocol = mrca::protocol;
using sc_core::sc_time;
const sc_time kT(10, sc_core::SC_NS);

// --- the TLM run -------------------------------------------------------------
class TlmBench : public sc_core::sc_module {
  public:
    using Socket = tlm_utils::simple_initiator_socket_tagged<TlmBench>;

    TlmBench(const sc_core::sc_module_name& n, const Script& s, std::size_t units)
        : sc_module(n), script_(s), arbiter_("arbiter", s.clients.size(), units), state_(s.clients.size()),
          seen_(s.clients.size()) {
        const std::size_t m = s.clients.size();
        rec_.grants.resize(units);
        rec_.deliveries.resize(m);
        protocol::UnitTiming t{kT, s.latency, s.ii};
        for (std::size_t k = 0; k < units; ++k) {
            computed_.emplace_back();
            timings_.emplace_back();
            units_.push_back(std::make_unique<protocol::TimedTarget>(
                ("unit" + std::to_string(k)).c_str(), t, 4, 4,
                [this, k](const uint8_t* in, std::size_t, std::vector<uint8_t>& out) {
                    uint32_t v;
                    std::memcpy(&v, in, 4);
                    computed_[k].push_back(v);
                    const uint32_t r = compute(v, static_cast<unsigned>(k));
                    out.resize(4);
                    std::memcpy(out.data(), &r, 4);
                }));
            units_.back()->set_observer(
                [this, k](const protocol::TransactionTiming& x) { timings_[k].push_back(x); });
            arbiter_.unit_socket(k).bind(units_.back()->socket);
        }
        for (std::size_t c = 0; c < m; ++c) {
            sockets_.push_back(std::make_unique<Socket>(("client" + std::to_string(c)).c_str()));
            sockets_.back()->register_nb_transport_bw(this, &TlmBench::bw, static_cast<int>(c));
            sockets_.back()->bind(arbiter_.client_socket(c));
        }
        SC_HAS_PROCESS(TlmBench);
        SC_THREAD(drive);
    }

    Record result() {
        for (std::size_t k = 0; k < units_.size(); ++k) {
            if (computed_[k].size() != timings_[k].size()) rec_.errors.push_back("unit records do not pair up");
            for (std::size_t i = 0; i < std::min(computed_[k].size(), timings_[k].size()); ++i) {
                const uint32_t tag = computed_[k][i];
                rec_.grants[k].push_back({static_cast<unsigned>(k), tag >> 24, edge(timings_[k][i].arrival),
                                          edge(timings_[k][i].accept), tag, edge(timings_[k][i].begin_resp)});
            }
        }
        return rec_;
    }
    bool done() const { return done_; }

  private:
    struct Txn {
        tlm::tlm_generic_payload gp;
        uint8_t bytes[8] = {};
        std::size_t client = 0;
    };
    struct Seen {
        Txn* txn = nullptr;
        uint64_t due = 0;
    };

    static uint64_t edge(const sc_time& t) { return t.value() / kT.value(); }
    uint64_t now() const { return edge(sc_core::sc_time_stamp()); }

    tlm::tlm_sync_enum bw(int id, tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase, sc_time& delay) {
        const std::size_t c = static_cast<std::size_t>(id);
        if (delay != sc_core::SC_ZERO_TIME) rec_.errors.push_back("annotated backward call");
        if (phase == tlm::END_REQ) {
            state_[c].in_flight = false;
            state_[c].last_accept = now();
            state_[c].accepts.push_back(now());
            return tlm::TLM_ACCEPTED;
        }
        if (phase == tlm::BEGIN_RESP) {
            if (seen_[c].txn != nullptr) rec_.errors.push_back("client " + std::to_string(c) + ": two responses");
            Txn* t = nullptr;
            for (auto& p : txns_)
                if (&p->gp == &gp) t = p.get();
            seen_[c].txn = t;
            // Shows from just after this time: visible at the next edge.
            seen_[c].due = now() + 1 + script_.clients[c].back_pressure.at(state_[c].results);
            return tlm::TLM_ACCEPTED;
        }
        rec_.errors.push_back("illegal backward phase");
        return tlm::TLM_COMPLETED;
    }

    void drive() {
        const std::size_t m = script_.clients.size();
        for (;;) {
            sc_core::wait(kT);
            const uint64_t t = now();
            // Results taken at this edge, in descending unit order (see the header).
            std::vector<std::pair<unsigned, std::size_t>> take;
            for (std::size_t c = 0; c < m; ++c)
                if (seen_[c].txn != nullptr && seen_[c].due == t) {
                    uint32_t r;
                    std::memcpy(&r, seen_[c].txn->bytes + 4, 4);
                    take.emplace_back(r >> 28, c);
                }
            std::sort(take.rbegin(), take.rend());
            for (const auto& [unit, c] : take) {
                Txn* x = seen_[c].txn;
                seen_[c].txn = nullptr;
                uint32_t r;
                std::memcpy(&r, x->bytes + 4, 4);
                rec_.deliveries[c].push_back({static_cast<unsigned>(c), t, r});
                state_[c].delivered.push_back(t);
                ++state_[c].results;
                tlm::tlm_phase ph = tlm::END_RESP;
                sc_time d = sc_core::SC_ZERO_TIME;
                (*sockets_[c])->nb_transport_fw(x->gp, ph, d);
                (void)unit;
            }
            // Requests that show at this edge.
            bool all = true;
            for (std::size_t c = 0; c < m; ++c) {
                ClientState& st = state_[c];
                const ClientScript& cs = script_.clients[c];
                if (st.results < cs.requests.size()) all = false;
                if (!st.may_issue(cs, t)) continue;
                auto x = std::make_unique<Txn>();
                x->client = c;
                std::memcpy(x->bytes, &cs.requests[st.next].tag, 4);
                x->gp.set_command(tlm::TLM_WRITE_COMMAND);
                x->gp.set_data_ptr(x->bytes);
                x->gp.set_data_length(8);
                x->gp.set_streaming_width(8);
                x->gp.set_byte_enable_ptr(nullptr);
                x->gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
                ++st.next;
                st.in_flight = true;
                tlm::tlm_phase ph = tlm::BEGIN_REQ;
                sc_time d = sc_core::SC_ZERO_TIME;
                txns_.push_back(std::move(x));
                if ((*sockets_[c])->nb_transport_fw(txns_.back()->gp, ph, d) != tlm::TLM_ACCEPTED)
                    rec_.errors.push_back("BEGIN_REQ not accepted");
            }
            if (all) {
                done_ = true;
                return;
            }
            if (t > 2000000) {
                rec_.errors.push_back("TLM run does not finish");
                return;
            }
        }
    }

    const Script& script_;
    protocol::RoundRobinArbiter arbiter_;
    std::vector<std::unique_ptr<protocol::TimedTarget>> units_;
    std::vector<std::unique_ptr<Socket>> sockets_;
    std::vector<std::deque<uint32_t>> computed_;
    std::vector<std::vector<protocol::TransactionTiming>> timings_;
    std::vector<std::unique_ptr<Txn>> txns_;
    std::vector<ClientState> state_;
    std::vector<Seen> seen_;
    Record rec_;
    bool done_ = false;
};

Record run_tlm(const Script& s, std::size_t units) {
    auto bench = std::make_unique<TlmBench>("bench", s, units);
    sc_core::sc_start();
    Record r = bench->result();
    if (!bench->done()) r.errors.push_back("TLM run incomplete");
    return r;
}

// --- comparison ----------------------------------------------------------------
void dump(const Record& r, const char* who, uint64_t from, uint64_t to) {
    if (std::getenv("POOL_DUMP") == nullptr) return;
    for (const auto& u : r.grants)
        for (const Grant& g : u)
            if (g.accept >= from && g.grant <= to) std::printf("%s grant %s\n", who, str(g).c_str());
    for (const auto& c : r.deliveries)
        for (const Delivery& d : c)
            if (d.edge >= from && d.edge <= to) std::printf("%s deliver %s\n", who, str(d).c_str());
}

void expect_equal(const Record& tlm, const Record& rtl, const std::string& what) {
    for (const std::string& e : tlm.errors) ADD_FAILURE() << what << ": TLM bench: " << e;
    for (const std::string& e : rtl.errors) ADD_FAILURE() << what << ": RTL bench: " << e;
    ASSERT_EQ(tlm.grants.size(), rtl.grants.size());
    for (std::size_t k = 0; k < tlm.grants.size(); ++k) {
        const auto& a = tlm.grants[k];
        const auto& b = rtl.grants[k];
        for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
            if (!(a[i] == b[i])) {
                ADD_FAILURE() << what << ": unit " << k << " grant " << i << ": TLM " << str(a[i]) << ", RTL "
                              << str(b[i]);
                const uint64_t t = std::min(a[i].grant, b[i].grant);
                dump(tlm, "TLM", t > 30 ? t - 30 : 0, t + 15);
                dump(rtl, "RTL", t > 30 ? t - 30 : 0, t + 15);
                return;
            }
        }
        EXPECT_EQ(a.size(), b.size()) << what << ": grants of unit " << k;
    }
    for (std::size_t c = 0; c < tlm.deliveries.size(); ++c) {
        const auto& a = tlm.deliveries[c];
        const auto& b = rtl.deliveries[c];
        for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
            if (!(a[i] == b[i])) {
                ADD_FAILURE() << what << ": client " << c << " result " << i << ": TLM " << str(a[i]) << ", RTL "
                              << str(b[i]);
                return;
            }
        }
        EXPECT_EQ(a.size(), b.size()) << what << ": results of client " << c;
    }
}

void random_equivalence(const std::string& shape, std::size_t clients, std::size_t units, unsigned latency, unsigned ii, const Traffic& tr,
                        uint64_t default_seed) {
    const uint64_t seed = seed_or(default_seed);
    const Script s = make_script(clients, latency, ii, tr, seed);
    std::ostringstream what;
    what << "pool_arbiter clients " << clients << " units " << units << " L/II " << latency << "/" << ii
         << " seed 0x" << std::hex << seed;
    const Record tlm = run_tlm(s, units);
    const Record rtl = run_rtl(shape, s, units);
    std::size_t grants = 0;
    for (const auto& g : tlm.grants) grants += g.size();
    EXPECT_EQ(grants, clients * tr.requests) << what.str();
    expect_equal(tlm, rtl, what.str());
}

Traffic saturated() {
    Traffic t;
    t.gap_prob = 0;
    t.bp_prob = 0;
    t.max_outstanding = 4;
    return t;
}
Traffic random_gaps_and_back_pressure() { return Traffic{}; }

// A script of one request per listed client, all showing at edge 1.
Script one_each(std::size_t clients, std::initializer_list<std::size_t> active, unsigned latency, unsigned ii) {
    Script s;
    s.latency = latency;
    s.ii = ii;
    s.clients.resize(clients);
    for (std::size_t c : active) {
        s.clients[c].requests.push_back({static_cast<uint32_t>(c << 24) | 0x123u, 0});
        s.clients[c].back_pressure.push_back(0);
        s.clients[c].max_outstanding = 1;
    }
    return s;
}

// --- directed: typed cycles ------------------------------------------------------
TEST(PoolArbiterDirected, TwoClientsOneIterativeUnitSecondRequestAcceptedTenCyclesAfterTheFirst) {
    // Clients 0 and 1 ask at edge 1; unit 0 (10/10) takes client 0 at once
    // and client 1 (granted at edge 1 too, once the unit took client 0's) one
    // II later; results show L after acceptance and are taken at the edge
    // after they show.
    const Script s = one_each(3, {0, 1}, 10, 10);
    const Record tlm = run_tlm(s, 1);
    const Record rtl = run_rtl("c3u1", s, 1);
    for (const Record* r : {&tlm, &rtl}) {
        const char* who = r == &tlm ? "TLM" : "RTL";
        ASSERT_EQ(r->grants[0].size(), 2u) << who;
        EXPECT_EQ(r->grants[0][0], (Grant{0, 0, 1, 1, 0x123u, 11})) << who << " " << str(r->grants[0][0]);
        EXPECT_EQ(r->grants[0][1], (Grant{0, 1, 1, 11, (1u << 24) | 0x123u, 21})) << who << " " << str(r->grants[0][1]);
        ASSERT_EQ(r->deliveries[0].size(), 1u) << who;
        ASSERT_EQ(r->deliveries[1].size(), 1u) << who;
        EXPECT_EQ(r->deliveries[0][0].edge, 12u) << who;
        EXPECT_EQ(r->deliveries[1][0].edge, 22u) << who;
        EXPECT_EQ(r->deliveries[1][0].data, compute((1u << 24) | 0x123u, 0)) << who;
    }
    expect_equal(tlm, rtl, "directed two clients, iterative unit");
}

TEST(PoolArbiterDirected, ThreeClientsOnePipelinedUnitOneAcceptancePerCycleInRoundRobinOrder) {
    // All three ask at edge 1; a 6/1 unit takes one per edge: client 0 at 1,
    // client 1 at 2 (granted at 1), client 2 at 3 (granted at 2, when the
    // unit took client 1's); results taken at 8, 9, 10.
    const Script s = one_each(3, {0, 1, 2}, 6, 1);
    const Record tlm = run_tlm(s, 1);
    const Record rtl = run_rtl("c3u1", s, 1);
    for (const Record* r : {&tlm, &rtl}) {
        const char* who = r == &tlm ? "TLM" : "RTL";
        ASSERT_EQ(r->grants[0].size(), 3u) << who;
        const uint64_t grant[3] = {1, 1, 2}, accept[3] = {1, 2, 3};
        for (unsigned c = 0; c < 3; ++c) {
            EXPECT_EQ(r->grants[0][c].client, c) << who;
            EXPECT_EQ(r->grants[0][c].grant, grant[c]) << who << " client " << c;
            EXPECT_EQ(r->grants[0][c].accept, accept[c]) << who << " client " << c;
            ASSERT_EQ(r->deliveries[c].size(), 1u) << who;
            EXPECT_EQ(r->deliveries[c][0].edge, 8u + c) << who << " client " << c;
        }
    }
    expect_equal(tlm, rtl, "directed three clients, pipelined unit");
}

TEST(PoolArbiterDirected, RoundRobinStartsAfterTheClientGrantedLast) {
    // Eight clients, one iterative unit, every client asks at edge 1: the
    // unit serves clients 0..7 in order, one per II (accepts 1, 11, ..., 71).
    const Script s = one_each(8, {0, 1, 2, 3, 4, 5, 6, 7}, 10, 10);
    const Record tlm = run_tlm(s, 1);
    const Record rtl = run_rtl("c8u1", s, 1);
    for (const Record* r : {&tlm, &rtl}) {
        const char* who = r == &tlm ? "TLM" : "RTL";
        ASSERT_EQ(r->grants[0].size(), 8u) << who;
        for (unsigned c = 0; c < 8; ++c) {
            EXPECT_EQ(r->grants[0][c].client, c) << who;
            EXPECT_EQ(r->grants[0][c].accept, 1u + 10u * c) << who;
        }
    }
    expect_equal(tlm, rtl, "directed eight clients, iterative unit");
}

TEST(PoolArbiterDirected, TwoUnitsTheLeastLoadedTakesTheRequest) {
    // Eight clients, two pipelined units: at edge 1 clients 0 and 1 go to
    // units 0 and 1 at once, the second round gives 2 and 3 to units 0 and 1
    // (accepted at 2), and so on: two acceptances per edge.
    const Script s = one_each(8, {0, 1, 2, 3, 4, 5, 6, 7}, 6, 1);
    const Record tlm = run_tlm(s, 2);
    const Record rtl = run_rtl("c8u2", s, 2);
    for (const Record* r : {&tlm, &rtl}) {
        const char* who = r == &tlm ? "TLM" : "RTL";
        for (unsigned k = 0; k < 2; ++k) {
            ASSERT_EQ(r->grants[k].size(), 4u) << who;
            for (unsigned i = 0; i < 4; ++i) {
                EXPECT_EQ(r->grants[k][i].client, 2 * i + k) << who << " unit " << k;
                EXPECT_EQ(r->grants[k][i].accept, 1u + i) << who << " unit " << k;
            }
        }
    }
    expect_equal(tlm, rtl, "directed eight clients, two pipelined units");
}

// --- random: every shape, both unit timings, two traffic profiles ---------------
#define POOL_RANDOM(Shape, Model, C, U)                                                              \
    TEST(PoolArbiterRandom, Shape##IterativeSaturatedGrantsAndResultsEqualTlm) {                    \
        random_equivalence(#Model, C, U, 10, 10, saturated(), 0x5eed0000u + C * 16 + U);            \
    }                                                                                                \
    TEST(PoolArbiterRandom, Shape##PipelinedSaturatedGrantsAndResultsEqualTlm) {                    \
        random_equivalence(#Model, C, U, 6, 1, saturated(), 0x5eed1000u + C * 16 + U);              \
    }                                                                                                \
    TEST(PoolArbiterRandom, Shape##IterativeGapsAndBackPressureGrantsAndResultsEqualTlm) {          \
        random_equivalence(#Model, C, U, 10, 10, random_gaps_and_back_pressure(), 0x5eed2000u + C * 16 + U); \
    }                                                                                                \
    TEST(PoolArbiterRandom, Shape##PipelinedGapsAndBackPressureGrantsAndResultsEqualTlm) {          \
        random_equivalence(#Model, C, U, 6, 1, random_gaps_and_back_pressure(), 0x5eed3000u + C * 16 + U); \
    }

POOL_RANDOM(Clients3Units1, c3u1, 3, 1)
POOL_RANDOM(Clients8Units1, c8u1, 8, 1)
POOL_RANDOM(Clients8Units2, c8u2, 8, 2)
POOL_RANDOM(Clients4Units3, c4u3, 4, 3)

}  // namespace
