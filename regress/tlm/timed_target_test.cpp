// TimedTarget: END_REQ follows the initiation interval and BEGIN_RESP the
// latency, back-to-back and with gaps; the response channel carries one
// response at a time; b_transport annotates the same timing; the statistics
// count what happened; results are the golden block's.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <tuple>
#include <vector>

#include <systemc>

#include "tlm/golden/collision_unit.hpp"
#include "tlm/golden/update_unit.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/protocol_checker.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/protocol/timed_target.hpp"
#include "tlm_bench.hpp"

using namespace mrca;
using namespace mrca::protocol;
using mrca::test::Runner;
using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

namespace {

const sc_time kT = sc_time(10, sc_core::SC_NS);  // clock period of every test unit

sc_time cycles(double n) { return kT * n; }

UnitTiming timing(unsigned latency, unsigned ii) {
    UnitTiming t;
    t.clock_period = kT;
    t.latency = latency;
    t.ii = ii;
    return t;
}

sc_time next_edge(const sc_time& t) {
    const auto p = kT.value();
    return sc_time::from_value((t.value() + p - 1) / p * p);
}

// initiator -> checker -> update-unit target.
struct Bench {
    explicit Bench(const UnitTiming& t)
        : init("init"),
          check("check"),
          unit("unit", t, axis::request_bytes(axis::Unit::update_unit), axis::response_bytes(axis::Unit::update_unit),
               test::update_unit_compute()) {
        init.socket.bind(check.target_socket);
        check.initiator_socket.bind(unit.socket);
    }
    TimedInitiator init;
    ProtocolChecker check;
    TimedTarget unit;
};

bool same(const golden::UpdateUnitOut& a, const golden::UpdateUnitOut& b) {
    return a.xnew == b.xnew && a.ynew == b.ynew && a.vxnew == b.vxnew && a.vynew == b.vynew &&
           a.overflow == b.overflow;
}

class TimedTargetTiming : public ::testing::TestWithParam<std::tuple<unsigned, unsigned>> {};

}  // namespace

TEST_P(TimedTargetTiming, BackToBackEndReqEveryIiAndBeginRespLatencyAfterAcceptance) {
    const auto [latency, ii] = GetParam();
    Bench b(timing(latency, ii));
    constexpr std::size_t kN = 12;
    std::mt19937_64 rng(7);
    std::vector<golden::UpdateUnitIn> in(kN);
    for (auto& v : in) v = test::random_update_in(rng);
    std::vector<golden::UpdateUnitOut> out(kN);
    Runner run("run", [&] { b.init.call_batch(in.data(), out.data(), kN, 3); });
    sc_core::sc_start();

    ASSERT_TRUE(b.check.violations().empty()) << b.check.violations().front();
    ASSERT_EQ(b.check.transactions(), kN);
    const auto begin_req = b.check.times(tlm::BEGIN_REQ);
    const auto end_req = b.check.times(tlm::END_REQ);
    const auto begin_resp = b.check.times(tlm::BEGIN_RESP);
    for (std::size_t i = 0; i < kN; ++i) {
        EXPECT_EQ(end_req[i], cycles(static_cast<double>(i * ii))) << "END_REQ " << i;
        EXPECT_EQ(begin_resp[i], end_req[i] + cycles(latency)) << "BEGIN_RESP " << i;
        if (i > 0) {
            EXPECT_EQ(begin_req[i], end_req[i - 1]) << "back-to-back BEGIN_REQ " << i;
        }
        EXPECT_TRUE(same(out[i], golden::update_unit(in[i]))) << "result " << i;
    }
    for (const auto& r : b.check.log()) EXPECT_EQ(r.tuser, 3) << "TUSER carries the robot id";
    EXPECT_EQ(sc_core::sc_time_stamp(), cycles(static_cast<double>((kN - 1) * ii + latency)));
}

TEST_P(TimedTargetTiming, WithGapsEndReqIsTheLaterOfArrivalEdgeAndPreviousAcceptPlusIi) {
    const auto [latency, ii] = GetParam();
    Bench b(timing(latency, ii));
    // Arrival times in cycles: bursts, off-edge arrivals and long gaps.
    const std::vector<double> arrivals = {0, 0.5, 1, 2, 13, 13.5, 30, 30.25, 31, 60, 60.75, 90};
    std::vector<std::unique_ptr<Runner>> threads;
    for (std::size_t i = 0; i < arrivals.size(); ++i) {
        const double a = arrivals[i];
        threads.push_back(std::make_unique<Runner>(sc_core::sc_gen_unique_name("req"), [&b, a, i] {
            sc_core::wait(cycles(a));
            std::mt19937_64 rng(i);
            const golden::UpdateUnitIn in = test::random_update_in(rng);
            EXPECT_TRUE(same(b.init.call(in, static_cast<uint16_t>(i)), golden::update_unit(in)));
        }));
    }
    sc_core::sc_start();

    ASSERT_TRUE(b.check.violations().empty()) << b.check.violations().front();
    ASSERT_EQ(b.check.transactions(), arrivals.size());
    const auto begin_req = b.check.times(tlm::BEGIN_REQ);
    const auto end_req = b.check.times(tlm::END_REQ);
    const auto begin_resp = b.check.times(tlm::BEGIN_RESP);
    int waited = 0, immediate = 0;
    for (std::size_t i = 0; i < arrivals.size(); ++i) {
        sc_time expect = next_edge(begin_req[i]);
        if (i > 0 && end_req[i - 1] + cycles(ii) > expect) expect = end_req[i - 1] + cycles(ii);
        EXPECT_EQ(end_req[i], expect) << "END_REQ " << i;
        EXPECT_EQ(begin_resp[i], end_req[i] + cycles(latency)) << "BEGIN_RESP " << i;
        (end_req[i] > begin_req[i] ? waited : immediate)++;
    }
    // The schedule exercises both cases: accepted at once and held by II or the clock edge.
    EXPECT_GT(waited, 0);
    EXPECT_GT(immediate, 0);
}

INSTANTIATE_TEST_SUITE_P(ThesisAndPipelined, TimedTargetTiming,
                         ::testing::Values(std::make_tuple(8u, 8u), std::make_tuple(10u, 1u),
                                           std::make_tuple(16u, 1u)),
                         [](const auto& p) {
                             return "L" + std::to_string(std::get<0>(p.param)) + "_II" +
                                    std::to_string(std::get<1>(p.param));
                         });

TEST(TimedTarget, ResponseExclusionHonouredWhenTheInitiatorDelaysEndResp) {
    Bench b(timing(2, 1));
    b.init.set_end_resp_delay(cycles(5));
    constexpr std::size_t kN = 4;
    std::mt19937_64 rng(11);
    std::vector<golden::UpdateUnitIn> in(kN);
    for (auto& v : in) v = test::random_update_in(rng);
    std::vector<golden::UpdateUnitOut> out(kN);
    Runner run("run", [&] { b.init.call_batch(in.data(), out.data(), kN, 0); });
    sc_core::sc_start();

    ASSERT_TRUE(b.check.violations().empty()) << b.check.violations().front();
    const auto end_req = b.check.times(tlm::END_REQ);
    const auto begin_resp = b.check.times(tlm::BEGIN_RESP);
    const auto end_resp = b.check.times(tlm::END_RESP);
    for (std::size_t i = 0; i < kN; ++i) {
        EXPECT_EQ(end_req[i], cycles(static_cast<double>(i))) << "the unit keeps accepting at II 1";
        // Results are ready at i + 2, but each BEGIN_RESP waits for the previous END_RESP.
        EXPECT_EQ(begin_resp[i], cycles(2.0 + 5.0 * static_cast<double>(i))) << "BEGIN_RESP " << i;
        EXPECT_EQ(end_resp[i], begin_resp[i] + cycles(5)) << "END_RESP " << i;
        if (i > 0) {
            EXPECT_GE(begin_resp[i], end_resp[i - 1]);
        }
        EXPECT_TRUE(same(out[i], golden::update_unit(in[i])));
    }
    EXPECT_EQ(b.unit.stats().completed, kN);
}

TEST(TimedTarget, InitiatorCompletingOnBeginRespFreesTheResponseChannelAtOnce) {
    Bench b(timing(3, 1));
    b.init.set_complete_on_begin_resp(true);
    constexpr std::size_t kN = 5;
    std::vector<golden::UpdateUnitIn> in(kN);
    std::mt19937_64 rng(12);
    for (auto& v : in) v = test::random_update_in(rng);
    std::vector<golden::UpdateUnitOut> out(kN);
    Runner run("run", [&] { b.init.call_batch(in.data(), out.data(), kN, 0); });
    sc_core::sc_start();

    ASSERT_TRUE(b.check.violations().empty()) << b.check.violations().front();
    const auto begin_resp = b.check.times(tlm::BEGIN_RESP);
    for (std::size_t i = 0; i < kN; ++i) {
        EXPECT_EQ(begin_resp[i], cycles(3.0 + static_cast<double>(i)));
        EXPECT_TRUE(same(out[i], golden::update_unit(in[i])));
    }
    for (const auto& r : b.check.log()) EXPECT_NE(r.phase, tlm::END_RESP) << "TLM_COMPLETED replaces END_RESP";
    EXPECT_EQ(b.unit.stats().completed, kN);
    EXPECT_EQ(b.init.memory_manager().in_use(), 0u);
}

TEST(TimedTarget, StatisticsCountAcceptedBusyCyclesAndRequestWait) {
    // Non-pipelined (L 8, II 8): 4 requests back-to-back wait 0, 8, 8, 8 cycles.
    Bench b(timing(8, 8));
    std::vector<golden::UpdateUnitIn> in(4);
    std::vector<golden::UpdateUnitOut> out(4);
    Runner run("run", [&] { b.init.call_batch(in.data(), out.data(), in.size(), 0); });
    sc_core::sc_start();
    const UnitStats s = b.unit.stats();
    EXPECT_EQ(s.accepted, 4u);
    EXPECT_EQ(s.completed, 4u);
    EXPECT_EQ(s.errors, 0u);
    EXPECT_EQ(s.busy_cycles, 32u);
    EXPECT_EQ(s.total_wait, cycles(24));
    EXPECT_EQ(s.max_wait, cycles(8));
    EXPECT_EQ(b.unit.cycles(sc_core::sc_time_stamp()), 32u);
    EXPECT_EQ(b.init.stats().transactions, 4u);
    EXPECT_EQ(b.init.stats().max_latency, cycles(16)) << "round trip of the last request: 8 waiting + 8 latency";
}

TEST(TimedTarget, PipelinedUnitIsBusyForTheUnionOfItsTransactionsNotTheirSum) {
    Bench b(timing(10, 1));
    std::vector<golden::UpdateUnitIn> in(4);
    std::vector<golden::UpdateUnitOut> out(4);
    Runner run("run", [&] { b.init.call_batch(in.data(), out.data(), in.size(), 0); });
    sc_core::sc_start();
    const UnitStats s = b.unit.stats();
    EXPECT_EQ(s.busy_cycles, 13u) << "accepts at 0..3, last result at 13";
    EXPECT_EQ(s.total_wait, cycles(3));
}

namespace {
// A plain blocking caller: b_transport through a simple initiator socket.
struct BlockingCaller : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<BlockingCaller> socket;
    explicit BlockingCaller(const sc_core::sc_module_name& n) : sc_core::sc_module(n), socket("socket") {}
};

void fill_request(tlm::tlm_generic_payload& gp, std::vector<uint8_t>& buf, const golden::UpdateUnitIn& in) {
    const axis::Bytes req = axis::pack(in);
    buf.assign(req.size() + axis::response_bytes(axis::Unit::update_unit), 0);
    std::copy(req.begin(), req.end(), buf.begin());
    gp.set_command(tlm::TLM_WRITE_COMMAND);
    gp.set_address(0);
    gp.set_data_ptr(buf.data());
    gp.set_data_length(static_cast<unsigned>(buf.size()));
    gp.set_streaming_width(static_cast<unsigned>(buf.size()));
    gp.set_byte_enable_ptr(nullptr);
    gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
}
}  // namespace

TEST(TimedTarget, BTransportAnnotatesTheSameAcceptAndLatencyDelays) {
    BlockingCaller caller("caller");
    TimedTarget unit("unit", timing(8, 8), 14, 9, test::update_unit_compute());
    caller.socket.bind(unit.socket);
    std::vector<sc_time> delays;
    std::vector<tlm::tlm_response_status> status;
    std::mt19937_64 rng(5);
    const golden::UpdateUnitIn in = test::random_update_in(rng);
    golden::UpdateUnitOut got;
    Runner run("run", [&] {
        tlm::tlm_generic_payload gp;
        std::vector<uint8_t> buf;
        for (const sc_time& d0 : {SC_ZERO_TIME, SC_ZERO_TIME, cycles(100)}) {
            fill_request(gp, buf, in);
            sc_time d = d0;
            caller.socket->b_transport(gp, d);  // loosely timed: no wait in between
            delays.push_back(d);
            status.push_back(gp.get_response_status());
            got = axis::unpack_update_unit_out(buf.data() + 14, 9);
        }
        fill_request(gp, buf, in);
        gp.set_data_length(14);  // no room for the response
        sc_time d = SC_ZERO_TIME;
        caller.socket->b_transport(gp, d);
        status.push_back(gp.get_response_status());
        fill_request(gp, buf, in);
        gp.set_command(tlm::TLM_READ_COMMAND);
        caller.socket->b_transport(gp, d);
        status.push_back(gp.get_response_status());
    });
    sc_core::sc_start();
    ASSERT_EQ(delays.size(), 3u);
    EXPECT_EQ(delays[0], cycles(8)) << "accepted at once, result after the latency";
    EXPECT_EQ(delays[1], cycles(16)) << "accepted one II later";
    EXPECT_EQ(delays[2], cycles(108)) << "arrives at its annotated time 100, unit free";
    EXPECT_TRUE(same(got, golden::update_unit(in)));
    ASSERT_EQ(status.size(), 5u);
    EXPECT_EQ(status[0], tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(status[3], tlm::TLM_BURST_ERROR_RESPONSE) << "data length must be request + response bytes";
    EXPECT_EQ(status[4], tlm::TLM_COMMAND_ERROR_RESPONSE);
    EXPECT_EQ(unit.stats().errors, 2u);
}

TEST(TimedTarget, TimedResultsEqualTheGoldenBlocksOver2000RandomVectors) {
    TimedInitiator um_init("um_init");
    TimedInitiator cd_init("cd_init");
    TimedTarget um("um", timing(1, 1), 14, 9, test::update_unit_compute());
    TimedTarget cd("cd", timing(10, 1), 20, 43, test::collision_unit_compute(golden::Policy::rvo));
    um_init.socket.bind(um.socket);
    cd_init.socket.bind(cd.socket);
    int um_bad = 0, cd_bad = 0;
    Runner run_um("run_um", [&] {
        std::mt19937_64 rng(21);
        std::vector<golden::UpdateUnitIn> in(16);
        std::vector<golden::UpdateUnitOut> out(16);
        for (int batch = 0; batch < 125; ++batch) {
            for (auto& v : in) v = test::random_update_in(rng);
            um_init.call_batch(in.data(), out.data(), in.size(), 1);
            for (std::size_t i = 0; i < in.size(); ++i) um_bad += !same(out[i], golden::update_unit(in[i]));
        }
    });
    Runner run_cd("run_cd", [&] {
        std::mt19937_64 rng(22);
        for (int i = 0; i < 2000; ++i) {
            golden::CollisionUnitIn in{test::random_q(rng), test::random_q(rng), test::random_q(rng),
                                       test::random_q(rng), test::random_q(rng), test::random_q(rng),
                                       test::random_q(rng), test::random_q(rng),
                                       fixed::Q10_22::from_raw(static_cast<uint32_t>(rng()))};
            const golden::CollisionUnitOut got = cd_init.call(in, 2);
            const golden::CollisionUnitOut want = golden::collision_unit(in);
            cd_bad += !(got.r_sq == want.r_sq && got.vab_sq == want.vab_sq && got.dot == want.dot &&
                        got.dot_sq == want.dot_sq && got.lhs == want.lhs && got.rhs == want.rhs &&
                        got.in_cone == want.in_cone && got.overlap == want.overlap &&
                        got.approaching == want.approaching && got.within_horizon == want.within_horizon &&
                        got.collision == want.collision);
        }
    });
    sc_core::sc_start();
    EXPECT_EQ(um_bad, 0);
    EXPECT_EQ(cd_bad, 0);
    EXPECT_EQ(um.stats().completed, 2000u);
    EXPECT_EQ(cd.stats().completed, 2000u);
}

TEST(TimedTarget, ObserverSeesEveryTransactionWithItsArrivalAcceptReadyAndResponseTimes) {
    Bench b(timing(4, 2));
    b.init.set_end_resp_delay(cycles(3));  // responses queue behind a slow consumer
    std::vector<TransactionTiming> seen;
    b.unit.set_observer([&seen](const TransactionTiming& t) { seen.push_back(t); });
    std::vector<golden::UpdateUnitIn> in(5);
    std::vector<golden::UpdateUnitOut> out(5);
    Runner run("run", [&] { b.init.call_batch(in.data(), out.data(), in.size(), 9); });
    sc_core::sc_start();
    ASSERT_EQ(seen.size(), 5u);
    const auto begin_req = b.check.times(tlm::BEGIN_REQ);
    const auto end_req = b.check.times(tlm::END_REQ);
    const auto begin_resp = b.check.times(tlm::BEGIN_RESP);
    for (std::size_t i = 0; i < seen.size(); ++i) {
        EXPECT_EQ(seen[i].arrival, begin_req[i]);
        EXPECT_EQ(seen[i].accept, end_req[i]);
        EXPECT_EQ(seen[i].accept, cycles(2.0 * static_cast<double>(i)));
        EXPECT_EQ(seen[i].ready, seen[i].accept + cycles(4));
        EXPECT_EQ(seen[i].begin_resp, begin_resp[i]);
        EXPECT_GE(seen[i].begin_resp, seen[i].ready);
        EXPECT_EQ(seen[i].tuser, 9);
        EXPECT_TRUE(seen[i].ok);
        EXPECT_FALSE(seen[i].blocking);
    }
    EXPECT_GT(seen[4].begin_resp, seen[4].ready) << "the slow consumer delayed the last responses";
}
