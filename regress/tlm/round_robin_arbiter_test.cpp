// RoundRobinArbiter: clients sharing one unit serialise on its II, clients
// with a unit each run in parallel, round-robin keeps every client's wait
// bounded under saturation, the waits are counted, and responses find their
// way back to the client that asked, on every hop legal base protocol.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <systemc>

#include "tlm/golden/update_unit.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/protocol_checker.hpp"
#include "tlm/protocol/round_robin_arbiter.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/protocol/timed_target.hpp"
#include "tlm_bench.hpp"

using namespace mrca;
using namespace mrca::protocol;
using mrca::test::Runner;
using sc_core::sc_time;

namespace {

const sc_time kT = sc_time(10, sc_core::SC_NS);
sc_time cycles(double n) { return kT * n; }

std::string nm(const char* base, std::size_t i) { return base + std::to_string(i); }

// M clients -> checkers -> arbiter -> checkers -> K update units.
struct SharedBench {
    SharedBench(std::size_t m, const std::vector<UnitTiming>& units) : arbiter("arbiter", m, units.size()) {
        for (std::size_t i = 0; i < m; ++i) {
            clients.push_back(std::make_unique<TimedInitiator>(nm("client", i).c_str()));
            client_checks.push_back(std::make_unique<ProtocolChecker>(nm("client_check", i).c_str()));
            clients[i]->socket.bind(client_checks[i]->target_socket);
            client_checks[i]->initiator_socket.bind(arbiter.client_socket(i));
        }
        for (std::size_t k = 0; k < units.size(); ++k) {
            unit_checks.push_back(std::make_unique<ProtocolChecker>(nm("unit_check", k).c_str()));
            targets.push_back(std::make_unique<TimedTarget>(nm("unit", k).c_str(), units[k], 14, 9,
                                                            test::update_unit_compute()));
            arbiter.unit_socket(k).bind(unit_checks[k]->target_socket);
            unit_checks[k]->initiator_socket.bind(targets[k]->socket);
        }
    }
    void expect_legal_protocol() const {
        for (const auto& c : client_checks) {
            EXPECT_TRUE(c->violations().empty()) << c->violations().front();
        }
        for (const auto& c : unit_checks) {
            EXPECT_TRUE(c->violations().empty()) << c->violations().front();
        }
    }
    RoundRobinArbiter arbiter;
    std::vector<std::unique_ptr<TimedInitiator>> clients;
    std::vector<std::unique_ptr<ProtocolChecker>> client_checks;
    std::vector<std::unique_ptr<ProtocolChecker>> unit_checks;
    std::vector<std::unique_ptr<TimedTarget>> targets;
};

UnitTiming timing(unsigned latency, unsigned ii) {
    UnitTiming t;
    t.clock_period = kT;
    t.latency = latency;
    t.ii = ii;
    return t;
}

bool same(const golden::UpdateUnitOut& a, const golden::UpdateUnitOut& b) {
    return a.xnew == b.xnew && a.ynew == b.ynew && a.vxnew == b.vxnew && a.vynew == b.vynew &&
           a.overflow == b.overflow;
}

}  // namespace

TEST(RoundRobinArbiter, ThreeClientsOnOneUnitSerialiseOnItsIiAndCountArbitrationWait) {
    // L 10, II 4: requests sent together are accepted at 0, 4, 8 and answered
    // at 10, 14, 18: the last after 2 x II + L (the first needs no II).
    SharedBench b(3, {timing(10, 4)});
    std::vector<sc_time> done(3);
    std::vector<std::unique_ptr<Runner>> runs;
    for (std::size_t i = 0; i < 3; ++i) {
        runs.push_back(std::make_unique<Runner>(nm("run", i).c_str(), [&b, &done, i] {
            (void)b.clients[i]->call(golden::UpdateUnitIn{}, static_cast<uint16_t>(i));
            done[i] = sc_core::sc_time_stamp();
        }));
    }
    sc_core::sc_start();
    b.expect_legal_protocol();
    EXPECT_EQ(done[0], cycles(10));
    EXPECT_EQ(done[1], cycles(14));
    EXPECT_EQ(done[2], cycles(18));
    EXPECT_EQ(sc_core::sc_time_stamp(), cycles(2 * 4 + 10));
    // Arbitration wait: client 1 is forwarded as soon as the unit's request
    // channel frees (and waits II at the unit); client 2 waits here for that.
    EXPECT_EQ(b.arbiter.client_stats(0).total_arbitration_wait, cycles(0));
    EXPECT_EQ(b.arbiter.client_stats(1).total_arbitration_wait, cycles(0));
    EXPECT_EQ(b.arbiter.client_stats(2).total_arbitration_wait, cycles(4));
    EXPECT_EQ(b.arbiter.client_stats(0).total_request_wait, cycles(0));
    EXPECT_EQ(b.arbiter.client_stats(1).total_request_wait, cycles(4));
    EXPECT_EQ(b.arbiter.client_stats(2).total_request_wait, cycles(8));
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(b.arbiter.client_stats(i).requests, 1u);
    EXPECT_EQ(b.targets[0]->stats().accepted, 3u);
}

TEST(RoundRobinArbiter, ThreeClientsOnOneNonPipelinedUnitTakeThreeIi) {
    // The thesis UM (L 8, II 8): three requests sent together end at 3 x II.
    SharedBench b(3, {timing(8, 8)});
    std::vector<std::unique_ptr<Runner>> runs;
    for (std::size_t i = 0; i < 3; ++i) {
        runs.push_back(std::make_unique<Runner>(nm("run", i).c_str(), [&b, i] {
            (void)b.clients[i]->call(golden::UpdateUnitIn{}, static_cast<uint16_t>(i));
        }));
    }
    sc_core::sc_start();
    b.expect_legal_protocol();
    EXPECT_EQ(sc_core::sc_time_stamp(), cycles(24));
    EXPECT_EQ(b.targets[0]->stats().busy_cycles, 24u);
}

TEST(RoundRobinArbiter, ThreeClientsOnThreeUnitsRunInParallel) {
    SharedBench b(3, {timing(10, 10), timing(10, 10), timing(10, 10)});
    std::vector<sc_time> done(3);
    std::vector<std::unique_ptr<Runner>> runs;
    for (std::size_t i = 0; i < 3; ++i) {
        runs.push_back(std::make_unique<Runner>(nm("run", i).c_str(), [&b, &done, i] {
            (void)b.clients[i]->call(golden::UpdateUnitIn{}, static_cast<uint16_t>(i));
            done[i] = sc_core::sc_time_stamp();
        }));
    }
    sc_core::sc_start();
    b.expect_legal_protocol();
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(done[i], cycles(10)) << "client " << i;
        EXPECT_EQ(b.arbiter.unit_grants(i), 1u) << "each unit serves one request";
        EXPECT_EQ(b.arbiter.client_stats(i).total_request_wait, cycles(0));
    }
}

TEST(RoundRobinArbiter, EightClientsHammeringOneUnitForThousandRequestsEachAreNotStarved) {
    constexpr std::size_t kM = 8;
    constexpr std::size_t kPerClient = 1000;
    constexpr unsigned kII = 2, kL = 3;
    SharedBench b(kM, {timing(kL, kII)});
    std::vector<sc_time> finished(kM);
    std::vector<int> wrong(kM, 0);
    std::vector<std::unique_ptr<Runner>> runs;
    for (std::size_t i = 0; i < kM; ++i) {
        runs.push_back(std::make_unique<Runner>(nm("run", i).c_str(), [&, i] {
            std::mt19937_64 rng(100 + i);
            std::vector<golden::UpdateUnitIn> in(kPerClient);
            for (auto& v : in) v = test::random_update_in(rng);
            std::vector<golden::UpdateUnitOut> out(kPerClient);
            b.clients[i]->call_batch(in.data(), out.data(), kPerClient, static_cast<uint16_t>(i));
            for (std::size_t k = 0; k < kPerClient; ++k) wrong[i] += !same(out[k], golden::update_unit(in[k]));
            finished[i] = sc_core::sc_time_stamp();
        }));
    }
    sc_core::sc_start();
    b.expect_legal_protocol();
    // The unit never idles: one acceptance every II, no bubbles.
    EXPECT_EQ(sc_core::sc_time_stamp(), cycles((kM * kPerClient - 1) * kII + kL));
    const auto [first, last] = std::minmax_element(finished.begin(), finished.end());
    EXPECT_LE(*last - *first, cycles(kM * kII)) << "clients finish within one round of each other";
    for (std::size_t i = 0; i < kM; ++i) {
        const ClientStats& s = b.arbiter.client_stats(i);
        EXPECT_EQ(s.requests, kPerClient) << "client " << i;
        EXPECT_EQ(wrong[i], 0) << "client " << i << " got another client's results";
        // Round-robin bound: at most M - 1 other grants, one II each.
        EXPECT_EQ(s.max_arbitration_wait, cycles((kM - 1) * kII)) << "client " << i;
        EXPECT_LE(s.max_request_wait, cycles(kM * kII)) << "client " << i;
        EXPECT_GT(s.total_arbitration_wait, cycles(0)) << "arbitration wait is counted";
    }
}

TEST(RoundRobinArbiter, ResponsesFromUnitsOfDifferentLatencyRouteBackToTheirClient) {
    constexpr std::size_t kM = 4;
    SharedBench b(kM, {timing(5, 3), timing(9, 1)});
    b.clients[1]->set_end_resp_delay(cycles(4));  // a slow consumer holds its responses
    b.clients[2]->set_complete_on_begin_resp(true);
    std::vector<int> wrong(kM, 0);
    std::vector<std::unique_ptr<Runner>> runs;
    for (std::size_t i = 0; i < kM; ++i) {
        runs.push_back(std::make_unique<Runner>(nm("run", i).c_str(), [&, i] {
            std::mt19937_64 rng(200 + i);
            for (int batch = 0; batch < 40; ++batch) {
                std::vector<golden::UpdateUnitIn> in(5);
                for (auto& v : in) v = test::random_update_in(rng);
                std::vector<golden::UpdateUnitOut> out(5);
                b.clients[i]->call_batch(in.data(), out.data(), in.size(), static_cast<uint16_t>(i));
                for (std::size_t k = 0; k < in.size(); ++k) wrong[i] += !same(out[k], golden::update_unit(in[k]));
                sc_core::wait(cycles(static_cast<double>(rng() % 7)));
            }
        }));
    }
    sc_core::sc_start();
    b.expect_legal_protocol();
    for (std::size_t i = 0; i < kM; ++i) {
        EXPECT_EQ(wrong[i], 0) << "client " << i;
        EXPECT_EQ(b.clients[i]->stats().transactions, 200u);
        for (const auto& r : b.client_checks[i]->log()) ASSERT_EQ(r.tuser, i) << "TUSER follows the beat";
    }
    EXPECT_GT(b.arbiter.unit_grants(0), 0u);
    EXPECT_GT(b.arbiter.unit_grants(1), 0u);
    EXPECT_EQ(b.arbiter.unit_grants(0) + b.arbiter.unit_grants(1), kM * 200);
}
