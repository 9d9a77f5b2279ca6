// Shared by the two halves of the pool_arbiter equivalence bench
// (pool_arbiter_equiv_test.cpp: the TLM run and the tests, with SystemC;
// pool_arbiter_rtl.cpp: the Verilated run, without SystemC, since a --cc
// model's header and <systemc> do not mix): the stimulus, what is compared,
// and the client rules both runs follow.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "regress/common/test_seed.hpp"

namespace pool_bench {

using mrca::test::seed_or;

// --- the stimulus ------------------------------------------------------------
struct Request {
    uint32_t tag;      // TDATA: unique in a run
    unsigned gap;      // edges between the previous request's handshake and this one's TVALID
};
struct ClientScript {
    std::vector<Request> requests;
    std::vector<unsigned> back_pressure;  // per result, in delivery order
    unsigned max_outstanding = 1;
};
struct Script {
    std::vector<ClientScript> clients;
    unsigned latency = 10, ii = 10;
};

struct Traffic {
    unsigned requests = 2000;      // per client
    double gap_prob = 0.5;         // a request waits at all
    unsigned max_gap = 6;
    double bp_prob = 0.4;          // a result is held back at all
    unsigned max_bp = 5;
    unsigned max_outstanding = 4;  // per client, at most (randomised 1..this)
};

inline Script make_script(std::size_t clients, unsigned latency, unsigned ii, const Traffic& tr, uint64_t seed) {
    std::mt19937_64 rng(seed);
    Script s;
    s.latency = latency;
    s.ii = ii;
    s.clients.resize(clients);
    for (std::size_t c = 0; c < clients; ++c) {
        ClientScript& cs = s.clients[c];
        cs.max_outstanding = 1 + static_cast<unsigned>(rng() % tr.max_outstanding);
        for (unsigned i = 0; i < tr.requests; ++i) {
            const bool wait = std::uniform_real_distribution<double>(0, 1)(rng) < tr.gap_prob;
            const unsigned gap = wait ? 1 + static_cast<unsigned>(rng() % tr.max_gap) : 0;
            // Tag: client in the top byte, a counter and noise below (unique).
            const uint32_t tag = (static_cast<uint32_t>(c) << 24) | ((i & 0xFFF) << 12) | (rng() & 0xFFF);
            cs.requests.push_back({tag, gap});
            const bool hold = std::uniform_real_distribution<double>(0, 1)(rng) < tr.bp_prob;
            cs.back_pressure.push_back(hold ? 1 + static_cast<unsigned>(rng() % tr.max_bp) : 0);
        }
    }
    return s;
}

// The units' arithmetic: a hash of the request, the unit index in the top
// nibble (so a result says where it was computed).
inline uint32_t compute(uint32_t in, unsigned unit) {
    uint32_t x = in;
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    return (x & 0x0FFFFFFFU) | (static_cast<uint32_t>(unit) << 28);
}

// --- what is compared --------------------------------------------------------
struct Grant {
    unsigned unit, client;
    uint64_t grant, accept;
    uint32_t tag;
    uint64_t shown = 0;  // the unit's BEGIN_RESP: its result TVALID rises just after this edge
    bool operator==(const Grant& o) const {
        return unit == o.unit && client == o.client && grant == o.grant && accept == o.accept && tag == o.tag &&
               shown == o.shown;
    }
};
struct Delivery {
    unsigned client;
    uint64_t edge;
    uint32_t data;
    bool operator==(const Delivery& o) const { return client == o.client && edge == o.edge && data == o.data; }
};
struct Record {
    std::vector<std::vector<Grant>> grants;         // per unit, in acceptance order
    std::vector<std::vector<Delivery>> deliveries;  // per client, in order
    std::vector<std::string> errors;                // protocol violations seen by the bench
};

inline std::string str(const Grant& g) {
    std::ostringstream s;
    s << "{unit " << g.unit << ", client " << g.client << ", grant " << g.grant << ", accept " << g.accept
      << ", shown " << g.shown << ", tag 0x" << std::hex << g.tag << "}";
    return s.str();
}
inline std::string str(const Delivery& d) {
    std::ostringstream s;
    s << "{client " << d.client << ", edge " << d.edge << ", data 0x" << std::hex << d.data << "}";
    return s.str();
}

// Client-side state both benches share: when the next request may show.
struct ClientState {
    std::size_t next = 0;          // next request to issue
    bool in_flight = false;        // issued, not yet taken by a unit
    uint64_t last_accept = 0;      // handshake edge of the previous request (0 before the first)
    std::vector<uint64_t> accepts; // handshake edges
    std::vector<uint64_t> delivered;  // result edges
    std::size_t results = 0;
    // May a request show at edge t (decided after edge t-1)?
    bool may_issue(const ClientScript& cs, uint64_t t) const {
        if (in_flight || next >= cs.requests.size()) return false;
        if (t < last_accept + cs.requests[next].gap + 1) return false;
        std::size_t acc = 0, del = 0;
        for (uint64_t a : accepts) acc += a < t;
        for (uint64_t d : delivered) del += d < t;
        return acc - del < cs.max_outstanding;
    }
};

// The Verilated run of a shape ("c3u1", "c8u1", "c8u2", "c4u3").
Record run_rtl(const std::string& shape, const Script& s, std::size_t units);

}  // namespace pool_bench
