// The neighbour-selection TLM block against the golden model and its timing
// against the RTL's (docs/rtl_neighbour_select.md "Timing"): one transaction
// per packet of n robots, latency n^2 + n + 2 and II n^2 + n + 4 cycles,
// typed in as numbers, back-to-back and with random gaps, through a
// protocol checker.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

#include <systemc>

#include "tlm/blocks/neighbour_select.hpp"
#include "tlm/golden/neighbour_select.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/protocol_checker.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm_bench.hpp"

using namespace mrca;
using protocol::TransactionTiming;
using sc_core::sc_time;

namespace {

const sc_time kT(10, sc_core::SC_NS);

struct Case {
    std::size_t n;
    unsigned latency, ii;  // cycles, from docs/rtl_neighbour_select.md
};
const Case kCases[] = {{1, 4, 6}, {2, 8, 10}, {5, 32, 34}, {9, 92, 94}, {16, 274, 276}};

fixed::Q5_11 q(long v) { return fixed::Q5_11::from_raw(static_cast<int16_t>(v)); }

struct Packet {
    std::vector<golden::NeighbourPosition> robots;
    golden::NeighbourSelectParams params;
};

Packet random_packet(std::mt19937_64& rng, std::size_t n) {
    Packet p;
    const long span = 1L << (4 + rng() % 12);
    for (std::size_t i = 0; i < n; ++i)
        p.robots.push_back({q(static_cast<long>(rng() % (2 * span + 1)) - span),
                            q(static_cast<long>(rng() % (2 * span + 1)) - span)});
    p.params.max_neighbours = static_cast<uint16_t>(1 + rng() % axis::kNeighbourSlots);
    p.params.limit_radius = rng() % 2 == 0;
    p.params.radius = q(p.params.limit_radius ? static_cast<long>(rng() % (span + 1)) : 0);
    return p;
}

axis::Bytes request(const Packet& p) {
    axis::Bytes b;
    for (const golden::NeighbourPosition& r : p.robots) {
        const axis::Bytes beat = axis::pack(axis::NeighbourSelectRobotIn{r, p.params});
        b.insert(b.end(), beat.begin(), beat.end());
    }
    return b;
}

axis::Bytes expected(const Packet& p) {
    axis::Bytes b;
    for (const golden::NeighbourList& l : golden::neighbour_select_all(p.robots, p.params)) {
        const axis::Bytes beat = axis::pack(l);
        b.insert(b.end(), beat.begin(), beat.end());
    }
    return b;
}

}  // namespace

// SystemC elaborates once per process: every size's block, initiator and
// checker are built first, then one simulation runs them all.
TEST(NeighbourSelectBlock, MatchesGoldenWithLatencyNSquaredPlusNPlus2AndIINSquaredPlusNPlus4) {
    struct Rig {
        Case c;
        std::unique_ptr<blocks::NeighbourSelect> unit;
        std::unique_ptr<protocol::TimedInitiator> init;
        std::unique_ptr<protocol::ProtocolChecker> check;
        std::vector<TransactionTiming> log;
        bool finished = false;
    };
    std::vector<std::unique_ptr<Rig>> rigs;
    std::vector<std::unique_ptr<test::Runner>> runners;
    for (const Case& c : kCases) {
        auto r = std::make_unique<Rig>();
        r->c = c;
        const std::string id = std::to_string(c.n);
        r->unit = std::make_unique<blocks::NeighbourSelect>(("nbr" + id).c_str(), kT, c.n);
        r->init = std::make_unique<protocol::TimedInitiator>(("init" + id).c_str());
        r->check = std::make_unique<protocol::ProtocolChecker>(("check" + id).c_str());
        r->init->socket.bind(r->check->target_socket);
        r->check->initiator_socket.bind(r->unit->socket);
        Rig* rig = r.get();
        rig->unit->set_observer([rig](const TransactionTiming& t) { rig->log.push_back(t); });
        runners.push_back(std::make_unique<test::Runner>(("runner" + id).c_str(), [rig] {
            const std::size_t n = rig->c.n;
            const std::size_t resp = n * axis::response_bytes(axis::Unit::neighbour_select);
            std::mt19937_64 rng(1000 + n);
            // Back-to-back: a batch of packets, accepted every II cycles.
            std::vector<Packet> packets;
            std::vector<protocol::AxisRequest> reqs;
            for (int k = 0; k < 200; ++k) {
                packets.push_back(random_packet(rng, n));
                reqs.push_back({request(packets.back()), 0});
            }
            const std::vector<axis::Bytes> out = rig->init->transport_batch(reqs, resp);
            for (std::size_t k = 0; k < packets.size(); ++k)
                ASSERT_EQ(out[k], expected(packets[k])) << "n " << n << " packet " << k;
            ASSERT_EQ(rig->log.size(), packets.size());
            for (std::size_t k = 0; k < rig->log.size(); ++k) {
                ASSERT_EQ(rig->log[k].ready - rig->log[k].accept, kT * rig->c.latency) << "n " << n << " packet " << k;
                if (k > 0) {
                    ASSERT_EQ(rig->log[k].accept - rig->log[k - 1].accept, kT * rig->c.ii) << "n " << n;
                }
            }
            // With gaps: accepted at the first edge at or after arrival (or II after the last).
            rig->log.clear();
            for (int k = 0; k < 50; ++k) {
                wait(kT * static_cast<double>(rig->c.ii + rng() % 40) + sc_time(static_cast<double>(rng() % 9), sc_core::SC_NS));
                const Packet p = random_packet(rng, n);
                ASSERT_EQ(rig->init->transport(request(p), resp, 0), expected(p)) << "n " << n << " gap packet " << k;
            }
            for (const TransactionTiming& t : rig->log) {
                ASSERT_EQ(t.accept, protocol::next_edge(t.arrival, kT)) << "n " << n;
                ASSERT_EQ(t.ready - t.accept, kT * rig->c.latency) << "n " << n;
            }
            rig->finished = true;
        }));
        rigs.push_back(std::move(r));
    }
    sc_core::sc_start();
    for (const auto& r : rigs) {
        EXPECT_TRUE(r->finished) << "n " << r->c.n << ": the test thread did not finish";
        EXPECT_TRUE(r->check->violations().empty()) << "n " << r->c.n;
    }
}

TEST(NeighbourSelectBlock, TimingIsTheRtlsForEveryRobotCount) {
    // The formula behind the table, against the RTL bench's numbers
    // (regress/equiv/neighbour_select_equiv_test.cpp): first result n + 3
    // after TLAST, then n per robot, TLAST n - 1 after the first beat.
    for (std::size_t n = 1; n <= 64; ++n) {
        const protocol::UnitTiming t = blocks::NeighbourSelect::timing_for(n, kT);
        EXPECT_EQ(t.latency, (n - 1) + (n + 3) + (n - 1) * n) << n;
        EXPECT_EQ(t.ii, t.latency + 2) << n;
    }
    EXPECT_THROW(blocks::NeighbourSelect::timing_for(0, kT), std::invalid_argument);
}

// Distance lanes: the RTL bench's measured packet periods as typed numbers
// (regress/equiv/neighbour_select_equiv_test.cpp, models n16l4 and n9l3;
// latency = period - 2), and one lane is the formula above.
TEST(NeighbourSelectBlock, TimingWithLanesIsTheRtlBenchsNumbers) {
    struct LaneCase {
        unsigned lanes;
        std::size_t n;
        unsigned latency, ii;
    };
    const LaneCase kLaneCases[] = {{4, 1, 4, 6},  {4, 2, 7, 9},  {4, 5, 17, 19}, {4, 9, 38, 40}, {4, 16, 85, 87},
                                   {3, 1, 4, 6},  {3, 2, 7, 9},  {3, 5, 18, 20}, {3, 9, 40, 42}};
    for (const LaneCase& c : kLaneCases) {
        const protocol::UnitTiming t = blocks::NeighbourSelect::timing_for(c.n, kT, c.lanes);
        EXPECT_EQ(t.latency, c.latency) << "lanes " << c.lanes << " n " << c.n;
        EXPECT_EQ(t.ii, c.ii) << "lanes " << c.lanes << " n " << c.n;
    }
    for (std::size_t n = 1; n <= 64; ++n) {
        EXPECT_EQ(blocks::NeighbourSelect::timing_for(n, kT, 1).latency, blocks::NeighbourSelect::timing_for(n, kT).latency);
        // As many lanes as robots: one row of n pairs, then the lanes one a cycle.
        EXPECT_EQ(blocks::NeighbourSelect::timing_for(n, kT, 64).latency, (n - 1) + 3 + n + (n - 1)) << n;
    }
    // 256 robots, 8 lanes (arch/swarm_256.json): 32 rows of 256 pairs instead of 256.
    EXPECT_EQ(blocks::NeighbourSelect::timing_for(256, kT, 8).ii, 255u + 3u + 32u * 256u + 7u + 2u);
    EXPECT_THROW(blocks::NeighbourSelect::timing_for(4, kT, 0), std::invalid_argument);
}

// 100,000 random packets of 8 robots, one at a time with random gaps before
// each request and a consumer that takes each response after a random delay
// (back-pressure on the response channel): every response byte for byte
// axis::pack of the golden lists (the bytes the RTL bench checks the RTL's
// beats against), every acceptance at its edge and every response after the
// claimed latency, through a protocol checker.
TEST(NeighbourSelectBlock, RandomPacketsBitExactWithGoldenUnderRequestGapsAndResponseBackPressure) {
    constexpr std::size_t kN = 8;
    constexpr std::size_t kPackets = 100000;
    blocks::NeighbourSelect unit("nbr", kT, kN);
    protocol::TimedInitiator init("init");
    protocol::ProtocolChecker check("check");
    init.socket.bind(check.target_socket);
    check.initiator_socket.bind(unit.socket);
    const protocol::UnitTiming timing = blocks::NeighbourSelect::timing_for(kN, kT);
    std::size_t done = 0, limited = 0, lists_full = 0, lists_empty = 0;
    std::vector<TransactionTiming> log;
    unit.set_observer([&log](const TransactionTiming& t) { log.push_back(t); });
    bool finished = false;
    test::Runner runner("runner", [&] {
        std::mt19937_64 rng(0x4E42544Cu);
        const std::size_t resp = kN * axis::response_bytes(axis::Unit::neighbour_select);
        for (std::size_t k = 0; k < kPackets; ++k) {
            Packet p = random_packet(rng, kN);
            if (rng() % 4 == 0) p.params.max_neighbours = 0;  // "all": N - 1 = 7 fit the 8 slots
            limited += p.params.limit_radius;
            for (const golden::NeighbourList& l : golden::neighbour_select_all(p.robots, p.params)) {
                lists_full += l.count() == (p.params.max_neighbours == 0 ? kN - 1 : p.params.max_neighbours);
                lists_empty += l.count() == 0;
            }
            if (rng() % 2 == 0)
                wait(kT * static_cast<double>(rng() % 20) + sc_time(static_cast<double>(rng() % 9), sc_core::SC_NS));
            init.set_end_resp_delay(rng() % 3 == 0 ? kT * static_cast<double>(rng() % 30) : sc_core::SC_ZERO_TIME);
            ASSERT_EQ(init.transport(request(p), resp, 0), expected(p)) << "packet " << k;
            ++done;
        }
        finished = true;
    });
    sc_core::sc_start();
    EXPECT_TRUE(finished);
    EXPECT_EQ(done, kPackets);
    EXPECT_TRUE(check.violations().empty());
    ASSERT_EQ(log.size(), kPackets);
    for (std::size_t k = 0; k < log.size(); ++k) {
        // Accepted at the first edge at or after arrival, and II after the last.
        sc_time want = protocol::next_edge(log[k].arrival, kT);
        if (k > 0 && log[k - 1].accept + kT * timing.ii > want) want = log[k - 1].accept + kT * timing.ii;
        ASSERT_EQ(log[k].accept, want) << "packet " << k;
        ASSERT_EQ(log[k].ready - log[k].accept, kT * timing.latency) << "packet " << k;
    }
    // The run proves little unless radius cuts, full and empty lists all occur.
    EXPECT_GT(limited, kPackets / 4);
    EXPECT_GT(lists_full, kPackets);
    EXPECT_GT(lists_empty, kPackets / 10);
}

// The spatial grid (grid_bits 4): each packet's own latency, (n - 1) + 3 +
// sum of (1 + c_i), c_i the robots in robot i's 3 x 3 cells, II two more.
// The 5 robots of the RTL bench's grid timing test as typed numbers (rows
// of 2, 2, 2, 2, 1 robots: latency 21, II 23, the bench's period), then 300
// random packets of 8 back to back: each accepted its predecessor's II
// after it, each ready its own latency after acceptance, every response the
// golden lists, through a protocol checker.
TEST(NeighbourSelectBlock, GridTimingFollowsWhereTheRobotsAreAndResultsMatchGolden) {
    constexpr std::size_t kN = 8;
    const Packet five{{{q(0), q(0)}, {q(4096), q(0)}, {q(12288), q(100)}, {q(14000), q(-100)}, {q(0), q(30000)}},
                      [] {
                          golden::NeighbourSelectParams p;
                          p.max_neighbours = 8;
                          p.limit_radius = true;
                          p.radius = q(4096);
                          return p;
                      }()};
    const axis::Bytes five_req = request(five);
    const auto five_timing = blocks::NeighbourSelect::grid_timing(five_req.data(), five_req.size(), 4);
    EXPECT_EQ(five_timing.first, 21u);
    EXPECT_EQ(five_timing.second, 23u);
    // No radius: one cell, n + 1 cycles a row.
    Packet one_cell = five;
    one_cell.params.limit_radius = false;
    const axis::Bytes one_req = request(one_cell);
    EXPECT_EQ(blocks::NeighbourSelect::grid_timing(one_req.data(), one_req.size(), 4).first, 4u + 3u + 5u * 6u);

    blocks::NeighbourSelect unit("nbr_grid", kT, kN, 1, 4);
    protocol::TimedInitiator init("init");
    protocol::ProtocolChecker check("check");
    init.socket.bind(check.target_socket);
    check.initiator_socket.bind(unit.socket);
    std::vector<TransactionTiming> log;
    unit.set_observer([&log](const TransactionTiming& t) { log.push_back(t); });
    std::vector<Packet> packets;
    std::set<unsigned> latencies;
    bool finished = false;
    test::Runner runner("runner", [&] {
        std::mt19937_64 rng(0x47524944u);
        std::vector<protocol::AxisRequest> reqs;
        for (int k = 0; k < 300; ++k) {
            packets.push_back(random_packet(rng, kN));
            reqs.push_back({request(packets.back()), 0});
        }
        const std::vector<axis::Bytes> out =
            init.transport_batch(reqs, kN * axis::response_bytes(axis::Unit::neighbour_select));
        for (std::size_t k = 0; k < packets.size(); ++k) ASSERT_EQ(out[k], expected(packets[k])) << "packet " << k;
        finished = true;
    });
    sc_core::sc_start();
    ASSERT_TRUE(finished);
    EXPECT_TRUE(check.violations().empty());
    ASSERT_EQ(log.size(), packets.size());
    unsigned prev_ii = 0;
    for (std::size_t k = 0; k < log.size(); ++k) {
        unsigned walk = 0;
        for (std::size_t c : golden::grid_row_pairs(packets[k].robots, packets[k].params, 4))
            walk += 1 + static_cast<unsigned>(c);
        const unsigned latency = static_cast<unsigned>(kN - 1) + 3 + walk;
        latencies.insert(latency);
        ASSERT_EQ(log[k].ready - log[k].accept, kT * latency) << "packet " << k;
        if (k > 0) {
            ASSERT_EQ(log[k].accept - log[k - 1].accept, kT * prev_ii) << "packet " << k;
        }
        prev_ii = latency + 2;
    }
    // The packets' spread and radii give many different latencies, from
    // robots alone in their cells to one crowded cell.
    EXPECT_GE(latencies.size(), 8u);
    EXPECT_EQ(*latencies.rbegin(), static_cast<unsigned>(kN - 1) + 3 + kN * (kN + 1));
}
