// The generic transactor (rtl/bridge) against the TLM twin: the same seeded
// random traffic goes through TimedInitiator -> RtlUnit (the Verilated RTL)
// and TimedInitiator -> protocol::TimedTarget (the golden model with the
// architecture's latency and II), side by side in one simulation.
//   - every RTL response equals the golden response byte for byte;
//   - every transaction's TransactionTiming (arrival, END_REQ, ready,
//     BEGIN_RESP, TUSER, status) is the same on both sides: RTL cycles ==
//     TLM claims, back-to-back, with gaps (at and between edges, including
//     zero-time reactions to a response), and with a slow consumer;
//   - an idle unit costs no model clock cycle.
// A failure names the block, the seed and the vector (index, TDATA hex).
// MRCA_BRIDGE_SEED replays another seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <systemc>

#include "regress/common/random_states.hpp"
#include "rtl/bridge/rtl_unit.hpp"
#include "tlm/blocks/cordic.hpp"
#include "tlm/blocks/velocity_selector.hpp"
#include "tlm/golden/collision_unit.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/golden/update_unit.hpp"
#include "tlm/golden/velocity_selector.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/protocol/timed_target.hpp"
#include "tlm/system/architecture.hpp"

namespace {

using mrca::axis::Bytes;
using mrca::protocol::TransactionTiming;
using mrca::axis::Unit;
using sc_core::sc_time;
using sc_core::SC_NS;

constexpr std::size_t kVectors = 10000;
const sc_time kPeriod(10, SC_NS);

uint64_t seed_or(uint64_t fallback) {
    const char* s = std::getenv("MRCA_BRIDGE_SEED");
    return s != nullptr ? std::strtoull(s, nullptr, 0) : fallback;
}

struct Case {
    mrca::axis::Unit block;
    std::string micro_architecture;  // the selector: its CORDIC's
    mrca::golden::Policy policy;
    std::string title() const {
        return std::string(block_name()) + " " + micro_architecture + " " + mrca::golden::to_string(policy) +
               " defaults";
    }
    const char* block_name() const { return mrca::axis::to_string(block); }
    mrca::axis::Unit unit() const { return block; }
    bool cordic() const { return block == mrca::axis::Unit::cordic_translate || block == mrca::axis::Unit::cordic_rotate; }
};

mrca::golden::ControllerParams params_of(const Case& c) {
    mrca::golden::ControllerParams p = mrca::golden::default_params(c.policy);
    p.normalise();
    return p;
}

// The block's TLM timing; for the selector its CORDIC's.
mrca::protocol::UnitTiming tlm_timing(const Case& c, const mrca::golden::ControllerParams& p) {
    mrca::system::UnitConfig u;
    u.micro_architecture = c.micro_architecture;
    const bool cordic = c.cordic() || c.block == mrca::axis::Unit::velocity_selector;
    mrca::system::apply_micro_architecture(cordic ? "cordic" : c.block_name(), u, p.cordic);
    mrca::protocol::UnitTiming t;
    t.clock_period = kPeriod;
    t.latency = u.latency;
    t.ii = u.ii;
    return t;
}

using mrca::test::any16;

Bytes random_request(const Case& c, std::mt19937_64& rng) {
    using mrca::fixed::Fix16_13;
    using mrca::fixed::Fix16_14;
    using mrca::fixed::Q5_11;
    // CORDIC inputs: anything in the unit range and the phase range, sometimes the edges.
    auto unit_range = [&rng]() {
        switch (rng() % 8) {
            case 0: return Fix16_14::from_raw(16384);
            case 1: return Fix16_14::from_raw(-16384);
            case 2: return Fix16_14::from_raw(0);
            default: return Fix16_14::from_raw(static_cast<int16_t>(static_cast<int>(rng() % 32769) - 16384));
        }
    };
    auto phase = [&rng]() {
        return Fix16_13::from_raw(static_cast<int16_t>(static_cast<int>(rng() % 51473) - 25736));
    };
    switch (c.block) {
        case mrca::axis::Unit::update_unit: {
            mrca::golden::UpdateUnitIn in;
            in.x = Q5_11::from_raw(any16(rng));
            in.y = Q5_11::from_raw(any16(rng));
            in.vx = Q5_11::from_raw(any16(rng));
            in.vy = Q5_11::from_raw(any16(rng));
            in.ax = Q5_11::from_raw(any16(rng));
            in.ay = Q5_11::from_raw(any16(rng));
            in.t = rng() % 2 ? static_cast<uint16_t>(rng() % 8) : static_cast<uint16_t>(rng());
            return mrca::axis::pack(in);
        }
        case mrca::axis::Unit::collision_unit: {
            mrca::golden::CollisionUnitIn in;
            in.x1 = Q5_11::from_raw(any16(rng));
            in.y1 = Q5_11::from_raw(any16(rng));
            in.vx1 = Q5_11::from_raw(any16(rng));
            in.vy1 = Q5_11::from_raw(any16(rng));
            in.x2 = Q5_11::from_raw(any16(rng));
            in.y2 = Q5_11::from_raw(any16(rng));
            in.vx2 = Q5_11::from_raw(any16(rng));
            in.vy2 = Q5_11::from_raw(any16(rng));
            in.r2 = mrca::fixed::Q10_22::from_raw(rng() % 4 ? static_cast<uint32_t>(rng() % 400000)
                                                            : static_cast<uint32_t>(rng()));
            return mrca::axis::pack(in);
        }
        case mrca::axis::Unit::cordic_translate: return mrca::axis::pack(mrca::axis::CordicTranslateIn{unit_range(), unit_range()});
        case mrca::axis::Unit::cordic_rotate:
            return mrca::axis::pack(mrca::axis::CordicRotateIn{unit_range(), unit_range(), phase()});
        case mrca::axis::Unit::velocity_selector:
        case mrca::axis::Unit::neighbour_select: break;  // no RTL unit transactor: never a case here
    }
    mrca::golden::VelocitySelectorIn in;
    in.vx = Q5_11::from_raw(any16(rng));
    in.vy = Q5_11::from_raw(any16(rng));
    in.speed = Fix16_14::from_raw(static_cast<int16_t>(rng() % 16385));
    in.phase = phase();
    in.index = static_cast<uint16_t>(rng() % 70);  // 65 entries: some past the table
    return mrca::axis::pack(in);
}

Bytes golden_response(const Case& c, const mrca::golden::ControllerParams& p, const uint8_t* in, std::size_t n) {
    namespace axis = mrca::axis;
    namespace golden = mrca::golden;
    switch (c.block) {
        case mrca::axis::Unit::update_unit: return axis::pack(golden::update_unit(axis::unpack_update_unit_in(in, n), p.um));
        case mrca::axis::Unit::collision_unit:
            return axis::pack(golden::collision_unit(axis::unpack_collision_unit_in(in, n), p.cd));
        case mrca::axis::Unit::cordic_translate: {
            const axis::CordicTranslateIn v = axis::unpack_cordic_translate_in(in, n);
            return axis::pack(golden::cordic_translate(v.x, v.y, p.cordic));
        }
        case mrca::axis::Unit::cordic_rotate: {
            const axis::CordicRotateIn v = axis::unpack_cordic_rotate_in(in, n);
            return axis::pack(golden::cordic_rotate(v.x, v.y, v.phase, p.cordic));
        }
        case mrca::axis::Unit::velocity_selector:
        case mrca::axis::Unit::neighbour_select: break;  // no RTL unit transactor: never a case here
    }
    golden::GoldenCordic cordic(p.cordic);
    return axis::pack(golden::velocity_selector(axis::unpack_velocity_selector_in(in, n), p.vs, cordic));
}

// The TLM twin of a case: a TimedTarget computing through the golden model,
// or the selector with a CORDIC unit of its own.
class TlmTwin : public sc_core::sc_module {
  public:
    TlmTwin(const sc_core::sc_module_name& name, const Case& c, const mrca::golden::ControllerParams& p)
        : sc_module(name) {
        const mrca::protocol::UnitTiming timing = tlm_timing(c, p);
        if (c.block == mrca::axis::Unit::velocity_selector) {
            mrca::system::UnitConfig vs;
            vs.micro_architecture = "fsm";
            mrca::system::apply_micro_architecture("velocity_selector", vs, p.cordic);
            selector_ = std::make_unique<mrca::blocks::VelocitySelector>(
                "selector", mrca::protocol::UnitTiming{kPeriod, vs.latency, vs.ii}, p.vs);
            cordic_ = std::make_unique<mrca::blocks::Cordic>("cordic", timing, p.cordic);
            selector_->translate.socket.bind(cordic_->translate.socket);
            selector_->rotate.socket.bind(cordic_->rotate.socket);
            return;
        }
        const std::size_t req = mrca::axis::request_bytes(c.unit()), resp = mrca::axis::response_bytes(c.unit());
        target_ = std::make_unique<mrca::protocol::TimedTarget>(
            "target", timing, req, resp, [c, p](const uint8_t* in, std::size_t n, std::vector<uint8_t>& out) {
                out = golden_response(c, p, in, n);
            });
    }
    tlm::tlm_target_socket<>& socket() { return target_ ? static_cast<tlm::tlm_target_socket<>&>(target_->socket) : selector_->socket; }
    void set_observer(mrca::protocol::TimedTarget::Observer o) {
        if (target_) target_->set_observer(std::move(o));
        else selector_->set_observer(std::move(o));
    }
    mrca::protocol::TimedTarget* target() { return target_.get(); }

  private:
    std::unique_ptr<mrca::protocol::TimedTarget> target_;
    std::unique_ptr<mrca::blocks::VelocitySelector> selector_;
    std::unique_ptr<mrca::blocks::Cordic> cordic_;
};

// The traffic: groups of requests, each group sent back-to-back
// (transport_batch: each BEGIN_REQ right after the previous END_REQ), after a
// gap from the previous group's last response.
struct Group {
    sc_time gap;
    std::vector<mrca::protocol::AxisRequest> requests;
    sc_time end_resp_delay;      // the consumer's speed for this group
    bool complete_on_begin_resp = false;
};

std::vector<Group> random_traffic(const Case& c, uint64_t seed, std::size_t n) {
    std::mt19937_64 rng(seed);
    std::vector<Group> groups;
    std::size_t made = 0;
    while (made < n) {
        Group g;
        const std::size_t phase = 4 * made / n;  // four kinds of traffic, a quarter each
        std::size_t size = 1;
        switch (phase) {
            case 0:  // back-to-back batches, no gap
                size = 1 + rng() % 48;
                break;
            case 1:  // single requests with gaps: none (a zero-time reaction), off-edge, whole cycles, long idle
                switch (rng() % 4) {
                    case 0: break;
                    case 1: g.gap = sc_time::from_value(rng() % (3 * kPeriod.value())); break;
                    case 2: g.gap = kPeriod * static_cast<double>(1 + rng() % 20); break;
                    default: g.gap = kPeriod * static_cast<double>(1000 + rng() % 5000); break;
                }
                break;
            case 2:  // batches to a slow consumer (the response channel is the bottleneck)
                size = 1 + rng() % 16;
                g.end_resp_delay = sc_time::from_value(rng() % (4 * kPeriod.value()));
                // The TLM selector takes its next request after END_RESP, the
                // RTL one from the pins at once: they agree while responses
                // end within the cycle the RTL hands its result over (as the
                // controllers' do).
                if (c.block == mrca::axis::Unit::velocity_selector) g.end_resp_delay = std::min(g.end_resp_delay, kPeriod);
                g.gap = sc_time::from_value(rng() % (2 * kPeriod.value()));
                break;
            default:  // small batches after short gaps, responses completed on the return path
                size = 1 + rng() % 4;
                g.gap = sc_time::from_value((rng() % 3) * kPeriod.value() + (rng() % 2) * (rng() % kPeriod.value()));
                g.complete_on_begin_resp = true;
                break;
        }
        for (std::size_t i = 0; i < size && made < n; ++i, ++made)
            g.requests.push_back({random_request(c, rng), static_cast<uint16_t>(rng())});
        groups.push_back(std::move(g));
    }
    return groups;
}

// Sends the traffic through one initiator, keeps every response.
class Driver : public sc_core::sc_module {
  public:
    mrca::protocol::TimedInitiator port;
    Driver(const sc_core::sc_module_name& name, const std::vector<Group>& traffic, std::size_t response_bytes)
        : sc_module(name), port("port"), traffic_(traffic), response_bytes_(response_bytes) {
        SC_HAS_PROCESS(Driver);
        SC_THREAD(run);
    }
    std::vector<Bytes> responses;
    bool finished = false;

  private:
    void run() {
        for (const Group& g : traffic_) {
            if (g.gap > sc_core::SC_ZERO_TIME) wait(g.gap);
            port.set_end_resp_delay(g.end_resp_delay);
            port.set_complete_on_begin_resp(g.complete_on_begin_resp);
            for (Bytes& r : port.transport_batch(g.requests, response_bytes_)) responses.push_back(std::move(r));
        }
        finished = true;
    }
    const std::vector<Group>& traffic_;
    std::size_t response_bytes_;
};

std::string describe(const TransactionTiming& t) {
    std::ostringstream s;
    s << "arrival " << t.arrival << ", accept " << t.accept << ", ready " << t.ready << ", begin_resp "
      << t.begin_resp << ", tuser " << t.tuser << ", ok " << t.ok;
    return s.str();
}

void run_case(const Case& c, uint64_t default_seed) {
    const uint64_t seed = seed_or(default_seed);
    const mrca::golden::ControllerParams p = params_of(c);
    const mrca::protocol::UnitTiming timing = tlm_timing(c, p);
    const std::vector<Group> traffic = random_traffic(c, seed, kVectors);
    const std::size_t resp = mrca::axis::response_bytes(c.unit());

    mrca::rtl::RtlUnit rtl("rtl", kPeriod, mrca::rtl::make_pins(c.block, c.micro_architecture, p));
    TlmTwin tlm("tlm", c, p);
    Driver rtl_driver("rtl_driver", traffic, resp), tlm_driver("tlm_driver", traffic, resp);
    rtl_driver.port.socket.bind(rtl.socket);
    tlm_driver.port.socket.bind(tlm.socket());
    std::vector<TransactionTiming> rtl_t, tlm_t;
    rtl.set_observer([&](const TransactionTiming& t) { rtl_t.push_back(t); });
    tlm.set_observer([&](const TransactionTiming& t) { tlm_t.push_back(t); });

    sc_core::sc_start();

    const std::string what = c.title() + ", seed " + std::to_string(seed);
    ASSERT_TRUE(rtl_driver.finished && tlm_driver.finished) << what;
    ASSERT_EQ(rtl_driver.responses.size(), kVectors) << what;
    ASSERT_EQ(rtl_t.size(), kVectors) << what;
    ASSERT_EQ(tlm_t.size(), kVectors) << what;
    std::size_t index = 0;
    for (const Group& g : traffic) {
        for (const auto& r : g.requests) {
            const Bytes expected = golden_response(c, p, r.tdata.data(), r.tdata.size());
            const std::string vec = what + ", vector " + std::to_string(index) + " TDATA " +
                                    mrca::axis::tdata_hex(r.tdata.data(), r.tdata.size());
            ASSERT_EQ(rtl_driver.responses[index], expected)
                << vec << ": RTL " << mrca::axis::tdata_hex(rtl_driver.responses[index].data(), resp) << ", golden "
                << mrca::axis::tdata_hex(expected.data(), resp);
            ASSERT_EQ(tlm_driver.responses[index], expected) << vec;
            const TransactionTiming& a = rtl_t[index];
            const TransactionTiming& b = tlm_t[index];
            ASSERT_TRUE(a.arrival == b.arrival && a.accept == b.accept && a.ready == b.ready &&
                        a.begin_resp == b.begin_resp && a.tuser == b.tuser && a.ok == b.ok)
                << vec << "\n  RTL: " << describe(a) << "\n  TLM: " << describe(b);
            ++index;
        }
    }
    const mrca::rtl::RtlUnitStats rs = rtl.rtl_stats();
    // AXI4-Stream rules at the pins of both channels, every edge.
    EXPECT_EQ(rs.protocol_violations, 0u) << what;
    EXPECT_EQ(rtl.input_monitor().beats(), kVectors) << what;
    // The last result's handshake is the edge after it was taken, which an
    // idle transactor does not simulate: it is still on the pins.
    EXPECT_EQ(rtl.output_monitor().beats() + (rtl.pins().output_valid() ? 1 : 0), kVectors) << what;
    if (tlm.target() == nullptr) return;  // the selector: its timing is compared above
    const mrca::protocol::UnitStats ts = tlm.target()->stats();
    EXPECT_EQ(rs.unit.accepted, ts.accepted);
    EXPECT_EQ(rs.unit.completed, ts.completed);
    EXPECT_EQ(rs.unit.errors, 0u);
    EXPECT_EQ(rs.unit.total_wait, ts.total_wait);
    EXPECT_EQ(rs.unit.max_wait, ts.max_wait);
    // Busy: TimedTarget counts [accept, accept + max(L, II)), the RTL side
    // [accept, ready); equal for these units (II <= L).
    EXPECT_EQ(rs.unit.busy_cycles, ts.busy_cycles);
    // Clocked only while busy: at most L + 1 edges per transaction, and
    // far fewer than the elapsed cycles (the traffic has long idle gaps).
    const uint64_t elapsed = rtl.cycles(sc_core::sc_time_stamp());
    EXPECT_LE(rs.model_cycles, kVectors * (timing.latency + 1));
    EXPECT_LT(rs.model_cycles, elapsed / 4);
    EXPECT_EQ(rs.model_cycles + rs.skipped_cycles, rtl.cycles(rtl_t.back().ready) + 1);
    std::cout << what << ": " << kVectors << " vectors, " << rs.model_cycles << " model cycles of " << elapsed
              << " elapsed, " << rs.replays << " late arrivals replayed\n";
}

// Random back-pressure on the output channel (40 % of edges TREADY low):
// every result still equals the golden one, in order, and the AXI4-Stream
// monitors see TVALID held and TDATA/TUSER/TLAST stable while stalled on
// both channels, and TLAST on every beat. The timing is the RTL's here.
void run_back_pressure(const Case& c, uint64_t default_seed) {
    const uint64_t seed = seed_or(default_seed);
    const mrca::golden::ControllerParams p = params_of(c);
    constexpr std::size_t kN = 3000;
    const std::vector<Group> traffic = random_traffic(c, seed, kN);
    const std::size_t resp = mrca::axis::response_bytes(c.unit());
    mrca::rtl::RtlUnit rtl("rtl", kPeriod, mrca::rtl::make_pins(c.block, c.micro_architecture, p));
    rtl.set_output_stall(0.4, seed);
    Driver driver("driver", traffic, resp);
    driver.port.socket.bind(rtl.socket);
    sc_core::sc_start();
    const std::string what = c.title() + " with back-pressure, seed " + std::to_string(seed);
    ASSERT_TRUE(driver.finished) << what;
    ASSERT_EQ(driver.responses.size(), kN) << what;
    std::size_t index = 0;
    for (const Group& g : traffic)
        for (const auto& r : g.requests) {
            ASSERT_EQ(driver.responses[index], golden_response(c, p, r.tdata.data(), r.tdata.size()))
                << what << ", vector " << index << " TDATA " << mrca::axis::tdata_hex(r.tdata.data(), r.tdata.size());
            ++index;
        }
    const mrca::rtl::RtlUnitStats s = rtl.rtl_stats();
    EXPECT_EQ(s.protocol_violations, 0u) << what;
    for (const auto* m : {&rtl.input_monitor(), &rtl.output_monitor()})
        for (const std::string& v : m->violations()) ADD_FAILURE() << what << ": " << v;
    EXPECT_EQ(rtl.output_monitor().beats() + (rtl.pins().output_valid() ? 1 : 0), kN) << what;
    EXPECT_GT(rtl.output_monitor().stalled_edges(), kN / 4) << what << ": the back-pressure did stall results";
    EXPECT_GT(s.output_stalled_edges, 0u) << what;
}

// A few requests a millisecond apart: each costs exactly L + 1 edges (the
// accepting edge, then L up to the output), the idle time none.
void run_idle(const Case& c) {
    const mrca::golden::ControllerParams p = params_of(c);
    const mrca::protocol::UnitTiming timing = tlm_timing(c, p);
    std::mt19937_64 rng(7);
    std::vector<Group> traffic;
    constexpr std::size_t kRequests = 20;
    for (std::size_t i = 0; i < kRequests; ++i) {
        Group g;
        g.gap = sc_time(1, sc_core::SC_MS) + sc_time::from_value(rng() % kPeriod.value());
        g.requests.push_back({random_request(c, rng), static_cast<uint16_t>(i)});
        traffic.push_back(std::move(g));
    }
    const std::size_t resp = mrca::axis::response_bytes(c.unit());
    mrca::rtl::RtlUnit rtl("rtl", kPeriod, mrca::rtl::make_pins(c.block, c.micro_architecture, p));
    Driver driver("driver", traffic, resp);
    driver.port.socket.bind(rtl.socket);
    std::vector<TransactionTiming> t;
    rtl.set_observer([&](const TransactionTiming& x) { t.push_back(x); });
    sc_core::sc_start();
    ASSERT_TRUE(driver.finished);
    ASSERT_EQ(t.size(), kRequests);
    const mrca::rtl::RtlUnitStats s = rtl.rtl_stats();
    EXPECT_EQ(s.model_cycles, kRequests * (timing.latency + 1)) << c.title();
    EXPECT_GT(s.skipped_cycles, kRequests * 99000) << c.title();
    for (const TransactionTiming& x : t) EXPECT_EQ(rtl.cycles(x.ready - x.accept), timing.latency) << c.title();
    std::cout << c.title() << ": " << kRequests << " requests in " << sc_core::sc_time_stamp() << ", "
              << s.model_cycles << " model cycles, " << s.skipped_cycles << " skipped\n";
}

using mrca::golden::Policy;

TEST(UpdateUnit, IterativeMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::update_unit, "iterative", Policy::thesis}, 0x0b1d6e01);
}
TEST(UpdateUnit, PipelinedMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::update_unit, "pipelined", Policy::thesis}, 0x0b1d6e02);
}
TEST(UpdateUnit, IterativeRvoTFracBits8MatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::update_unit, "iterative", Policy::rvo}, 0x0b1d6e07);
}
TEST(UpdateUnit, PipelinedRvoTFracBits8MatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::update_unit, "pipelined", Policy::rvo}, 0x0b1d6e08);
}
TEST(CollisionUnit, IterativeThesisMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::collision_unit, "iterative", Policy::thesis}, 0x0b1d6e03);
}
TEST(CollisionUnit, IterativeRvoMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::collision_unit, "iterative", Policy::rvo}, 0x0b1d6e04);
}
TEST(CollisionUnit, PipelinedThesisMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::collision_unit, "pipelined", Policy::thesis}, 0x0b1d6e05);
}
TEST(CollisionUnit, PipelinedRvoMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::collision_unit, "pipelined", Policy::rvo}, 0x0b1d6e06);
}
TEST(Cordic, TranslateParallelMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::cordic_translate, "parallel", Policy::rvo}, 0x0b1d6e11);
}
TEST(Cordic, TranslateWordSerialMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::cordic_translate, "word_serial", Policy::rvo}, 0x0b1d6e12);
}
TEST(Cordic, RotateParallelJoinsBothChannelsMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::cordic_rotate, "parallel", Policy::rvo}, 0x0b1d6e13);
}
TEST(Cordic, RotateWordSerialJoinsBothChannelsMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::cordic_rotate, "word_serial", Policy::rvo}, 0x0b1d6e14);
}
TEST(VelocitySelector, RvoParallelCordicMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::velocity_selector, "parallel", Policy::rvo}, 0x0b1d6e15);
}
TEST(VelocitySelector, RvoWordSerialCordicMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::velocity_selector, "word_serial", Policy::rvo}, 0x0b1d6e16);
}
TEST(VelocitySelector, ThesisParallelCordicMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::velocity_selector, "parallel", Policy::thesis}, 0x0b1d6e17);
}
TEST(VelocitySelector, ThesisWordSerialCordicMatchesGoldenAndTlmTiming) {
    run_case({mrca::axis::Unit::velocity_selector, "word_serial", Policy::thesis}, 0x0b1d6e18);
}
TEST(BackPressure, UpdateUnitIterativeStaysExactAndFollowsAxiStream) {
    run_back_pressure({mrca::axis::Unit::update_unit, "iterative", Policy::rvo}, 0x0b1d6e21);
}
TEST(BackPressure, UpdateUnitPipelinedStaysExactAndFollowsAxiStream) {
    run_back_pressure({mrca::axis::Unit::update_unit, "pipelined", Policy::rvo}, 0x0b1d6e22);
}
TEST(BackPressure, CollisionUnitIterativeStaysExactAndFollowsAxiStream) {
    run_back_pressure({mrca::axis::Unit::collision_unit, "iterative", Policy::rvo}, 0x0b1d6e23);
}
TEST(BackPressure, CollisionUnitPipelinedStaysExactAndFollowsAxiStream) {
    run_back_pressure({mrca::axis::Unit::collision_unit, "pipelined", Policy::thesis}, 0x0b1d6e24);
}
TEST(BackPressure, CordicTranslateStaysExactAndFollowsAxiStream) {
    run_back_pressure({mrca::axis::Unit::cordic_translate, "parallel", Policy::rvo}, 0x0b1d6e25);
}
TEST(BackPressure, CordicRotateWordSerialStaysExactAndFollowsAxiStream) {
    run_back_pressure({mrca::axis::Unit::cordic_rotate, "word_serial", Policy::rvo}, 0x0b1d6e26);
}
TEST(BackPressure, VelocitySelectorRvoStaysExactAndFollowsAxiStream) {
    run_back_pressure({mrca::axis::Unit::velocity_selector, "parallel", Policy::rvo}, 0x0b1d6e27);
}
TEST(BackPressure, VelocitySelectorThesisStaysExactAndFollowsAxiStream) {
    run_back_pressure({mrca::axis::Unit::velocity_selector, "parallel", Policy::thesis}, 0x0b1d6e28);
}
TEST(UpdateUnit, IdleCostsNoCycles) { run_idle({mrca::axis::Unit::update_unit, "iterative", Policy::thesis}); }
TEST(CollisionUnit, IdleCostsNoCycles) { run_idle({mrca::axis::Unit::collision_unit, "pipelined", Policy::rvo}); }

TEST(Pins, UnbuiltVariantIsRefusedByName) {
    mrca::golden::ControllerParams p = mrca::golden::default_params(Policy::rvo);
    p.um.t_frac_bits = 4;
    EXPECT_THROW(mrca::rtl::make_pins(mrca::axis::Unit::update_unit, "iterative", p), std::invalid_argument);
    p = mrca::golden::default_params(Policy::rvo);
    EXPECT_THROW(mrca::rtl::make_pins(mrca::axis::Unit::collision_unit, "word_serial", p), std::invalid_argument);
}

}  // namespace
