// Every TLM block against the golden model, and its timing against its
// configuration: >= 10,000 seeded random vectors per block and
// micro-architecture, back-to-back (END_REQ every II cycles) and with random
// gaps; BEGIN_RESP `latency` cycles after acceptance. Each block is built
// with the timing the architecture gives its micro-architecture (what a run
// uses), and the expected cycles are typed in from docs/timing.md, so a
// wrong default latency or II fails here.
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <vector>

#include <systemc>

#include "tlm/blocks/collision_unit.hpp"
#include "tlm/blocks/cordic.hpp"
#include "tlm/blocks/update_unit.hpp"
#include "tlm/blocks/velocity_selector.hpp"
#include "tlm/protocol/protocol_checker.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm_bench.hpp"

using namespace mrca;
using mrca::test::Runner;
using protocol::TimedInitiator;
using protocol::TimedTarget;
using protocol::TransactionTiming;
using protocol::UnitTiming;
using sc_core::sc_time;

namespace {

const sc_time kT(10, sc_core::SC_NS);
constexpr int kVectors = 10000;

UnitTiming timing(unsigned latency, unsigned ii) { return UnitTiming{kT, latency, ii}; }

// The timing the architecture configures for a block's micro-architecture
// (default CORDIC parameters: 16 iterations).
UnitTiming configured(const char* block, const char* micro_architecture) {
    system::UnitConfig u;
    u.micro_architecture = micro_architecture;
    system::apply_micro_architecture(block, u, golden::CordicParams{});
    return timing(u.latency, u.ii);
}

fixed::Q5_11 q(int v) { return fixed::Q5_11::from_raw(static_cast<int16_t>(v)); }

int uniform(std::mt19937_64& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

golden::CollisionUnitIn random_pair(std::mt19937_64& rng) {
    golden::CollisionUnitIn in;
    for (fixed::Q5_11* v : {&in.x1, &in.y1, &in.vx1, &in.vy1, &in.x2, &in.y2, &in.vx2, &in.vy2})
        *v = q(uniform(rng, INT16_MIN, INT16_MAX));
    in.r2 = fixed::Q10_22::from_raw(static_cast<uint32_t>(std::uniform_int_distribution<uint32_t>()(rng)));
    return in;
}

// Records every transaction the unit saw.
std::vector<TransactionTiming>& watch(TimedTarget& unit, std::vector<TransactionTiming>& log) {
    unit.set_observer([&log](const TransactionTiming& t) { log.push_back(t); });
    return log;
}

// Back-to-back: accept(n+1) = accept(n) + II; ready = accept + latency.
void expect_back_to_back(const std::vector<TransactionTiming>& log, unsigned latency, unsigned ii, const char* what) {
    ASSERT_FALSE(log.empty());
    for (std::size_t n = 0; n < log.size(); ++n) {
        ASSERT_EQ(log[n].ready - log[n].accept, kT * latency) << what << " transaction " << n;
        if (n > 0) {
            ASSERT_EQ(log[n].accept - log[n - 1].accept, kT * ii) << what << " transaction " << n;
        }
    }
}

// With gaps: accepted at the first clock edge at or after arrival.
void expect_on_arrival(const std::vector<TransactionTiming>& log, unsigned latency, const char* what) {
    for (std::size_t n = 0; n < log.size(); ++n) {
        const auto p = kT.value();
        const sc_time edge = sc_time::from_value((log[n].arrival.value() + p - 1) / p * p);
        ASSERT_EQ(log[n].accept, edge) << what << " transaction " << n;
        ASSERT_EQ(log[n].ready - log[n].accept, kT * latency) << what << " transaction " << n;
    }
}

// Sends `n` vectors back-to-back, then `n / 10` with random gaps, through a
// protocol checker; compares each result with the golden function.
template <class In, class Out, class Unit>
void run_block(Unit& unit, TimedTarget& channel, unsigned latency, unsigned ii, std::function<In(std::mt19937_64&)> gen,
               std::function<Out(const In&)> golden_fn, std::function<bool(const Out&, const Out&)> same,
               const char* what, uint64_t seed) {
    (void)unit;
    TimedInitiator init("init");
    protocol::ProtocolChecker check("check");
    init.socket.bind(check.target_socket);
    check.initiator_socket.bind(channel.socket);
    std::vector<TransactionTiming> log;
    watch(channel, log);
    bool finished = false;
    Runner runner("runner", [&] {
        std::mt19937_64 rng(seed);
        std::vector<In> in(kVectors);
        for (In& v : in) v = gen(rng);
        std::vector<Out> out(kVectors);
        init.call_batch(in.data(), out.data(), in.size(), 7);
        for (int k = 0; k < kVectors; ++k)
            ASSERT_TRUE(same(out[k], golden_fn(in[k]))) << what << " seed " << seed << " vector " << k;
        expect_back_to_back(log, latency, ii, what);
        log.clear();
        for (int k = 0; k < kVectors / 10; ++k) {
            wait(kT * uniform(rng, 0, 30) + sc_time(uniform(rng, 0, 9), sc_core::SC_NS));
            const In v = gen(rng);
            ASSERT_TRUE(same(init.call(v, 3), golden_fn(v))) << what << " seed " << seed << " gap vector " << k;
        }
        expect_on_arrival(log, latency, what);
        finished = true;
    });
    sc_core::sc_start();
    EXPECT_TRUE(finished) << what << ": the test thread did not finish (deadlock?)";
    EXPECT_TRUE(check.violations().empty()) << what << ": " << (check.violations().empty() ? "" : check.violations().front());
}

bool same_um(const golden::UpdateUnitOut& a, const golden::UpdateUnitOut& b) {
    return a.xnew == b.xnew && a.ynew == b.ynew && a.vxnew == b.vxnew && a.vynew == b.vynew && a.overflow == b.overflow;
}
bool same_cd(const golden::CollisionUnitOut& a, const golden::CollisionUnitOut& b) {
    return a.r_sq == b.r_sq && a.vab_sq == b.vab_sq && a.dot == b.dot && a.dot_sq == b.dot_sq && a.lhs == b.lhs &&
           a.rhs == b.rhs && a.in_cone == b.in_cone && a.overlap == b.overlap && a.approaching == b.approaching &&
           a.within_horizon == b.within_horizon && a.collision == b.collision;
}

void update_unit_case(const char* uarch, unsigned latency, unsigned ii, const char* what) {
    blocks::UpdateUnit um("um", configured("update_unit", uarch), golden::UpdateUnitParams{});
    run_block<golden::UpdateUnitIn, golden::UpdateUnitOut>(
        um, um, latency, ii, [](std::mt19937_64& r) { return test::random_update_in(r); },
        [](const golden::UpdateUnitIn& in) { return golden::update_unit(in); }, same_um, what, 101);
}

void collision_unit_case(const char* uarch, unsigned latency, unsigned ii, golden::Policy policy, const char* what) {
    golden::CollisionUnitParams p;
    p.policy = policy;
    blocks::CollisionUnit cd("cd", configured("collision_unit", uarch), p);
    run_block<golden::CollisionUnitIn, golden::CollisionUnitOut>(
        cd, cd, latency, ii, random_pair, [p](const golden::CollisionUnitIn& in) { return golden::collision_unit(in, p); },
        same_cd, what, 202);
}

}  // namespace

TEST(UpdateUnitBlock, IterativeMatchesGoldenWithLatency8AndII8) {
    update_unit_case("iterative", 8, 8, "update_unit iterative");
}
TEST(UpdateUnitBlock, PipelinedMatchesGoldenWithLatency4AndII1) {
    update_unit_case("pipelined", 4, 1, "update_unit pipelined");
}

TEST(CollisionUnitBlock, IterativeThesisMatchesGoldenWithLatency10AndII10) {
    collision_unit_case("iterative", 10, 10, golden::Policy::thesis, "collision_unit iterative thesis");
}
TEST(CollisionUnitBlock, PipelinedRvoMatchesGoldenWithLatency6AndII1) {
    collision_unit_case("pipelined", 6, 1, golden::Policy::rvo, "collision_unit pipelined rvo");
}

namespace {

void cordic_case(bool rotate, const char* uarch, unsigned latency, unsigned ii, const char* what) {
    const golden::CordicParams p;
    blocks::Cordic c("cordic", configured("cordic", uarch), p);
    TimedInitiator idle("idle");  // the other channel has no traffic here
    idle.socket.bind(rotate ? c.translate.socket : c.rotate.socket);
    auto xy = [](std::mt19937_64& r) { return fixed::Fix16_14::from_raw(static_cast<int16_t>(uniform(r, -16384, 16384))); };
    if (!rotate) {
        run_block<axis::CordicTranslateIn, golden::CordicTranslateOut>(
            c, c.translate, latency, ii, [&](std::mt19937_64& r) { return axis::CordicTranslateIn{xy(r), xy(r)}; },
            [p](const axis::CordicTranslateIn& in) { return golden::cordic_translate(in.x, in.y, p); },
            [](const golden::CordicTranslateOut& a, const golden::CordicTranslateOut& b) {
                return a.magnitude == b.magnitude && a.phase == b.phase && a.overflow == b.overflow;
            },
            what, 303);
    } else {
        run_block<axis::CordicRotateIn, golden::CordicRotateOut>(
            c, c.rotate, latency, ii,
            [&](std::mt19937_64& r) {
                return axis::CordicRotateIn{xy(r), xy(r),
                                            fixed::Fix16_13::from_raw(static_cast<int16_t>(uniform(r, -25736, 25736)))};
            },
            [p](const axis::CordicRotateIn& in) { return golden::cordic_rotate(in.x, in.y, in.phase, p); },
            [](const golden::CordicRotateOut& a, const golden::CordicRotateOut& b) {
                return a.x == b.x && a.y == b.y && a.overflow == b.overflow;
            },
            what, 404);
    }
}

}  // namespace

TEST(CordicBlock, ParallelTranslateMatchesGoldenWithLatencyIterationsPlus2AndII1) {
    cordic_case(false, "parallel", 18, 1, "cordic translate parallel");
}
TEST(CordicBlock, WordSerialRotateMatchesGoldenWithLatencyIterationsPlus2AndIIIterations) {
    cordic_case(true, "word_serial", 18, 16, "cordic rotate word-serial");
}

namespace {

// The selector's latency is its own cycles plus its CORDIC round trips; it
// takes the next selection from one cycle after the previous response.
void velocity_selector_case(golden::Policy policy, const char* what) {
    golden::VelocitySelectorParams p;
    p.policy = policy;
    const golden::CordicParams cp;
    const unsigned own = 2, cordic_latency = 18;  // fsm; parallel CORDIC at 16 iterations
    blocks::Cordic cordic("cordic", configured("cordic", "parallel"), cp);
    blocks::VelocitySelector vs("vs", configured("velocity_selector", "fsm"), p);
    vs.translate.socket.bind(cordic.translate.socket);
    vs.rotate.socket.bind(cordic.rotate.socket);
    TimedInitiator init("init");
    protocol::ProtocolChecker check("check");
    init.socket.bind(check.target_socket);
    check.initiator_socket.bind(vs.socket);
    const std::size_t table = golden::rvo_candidate_rom(p.rvo).size();
    bool finished = false;
    Runner runner("runner", [&] {
        std::mt19937_64 rng(505);
        golden::GoldenCordic ref(cp);
        for (int k = 0; k < kVectors; ++k) {
            golden::VelocitySelectorIn in;
            in.vx = q(uniform(rng, -2048, 2048));
            in.vy = q(uniform(rng, -2048, 2048));
            in.speed = fixed::Fix16_14::from_raw(static_cast<int16_t>(uniform(rng, 0, 16384)));
            in.phase = fixed::Fix16_13::from_raw(static_cast<int16_t>(uniform(rng, -25736, 25736)));
            in.index = static_cast<uint16_t>(uniform(rng, 0, static_cast<int>(table)));
            const sc_time t0 = sc_core::sc_time_stamp();
            const golden::VelocitySelectorOut got = init.call(in, 1);
            const sc_time took = sc_core::sc_time_stamp() - t0;
            const golden::VelocitySelectorOut want = golden::velocity_selector(in, p, ref);
            ASSERT_TRUE(got.vx == want.vx && got.vy == want.vy && got.overflow == want.overflow && got.valid == want.valid)
                << what << " seed 505 vector " << k;
            // thesis: translate + rotate; rvo: one rotate, none for "stop" or past the table.
            unsigned calls = 2;
            if (policy == golden::Policy::rvo)
                calls = (in.index >= table || golden::rvo_candidate_rom(p.rvo)[in.index].speed_num == 0) ? 0 : 1;
            // Back to back: the FSM is free one cycle after its previous
            // response (the cycle the RTL hands the result over).
            const unsigned recovery = k > 0 ? 1 : 0;
            ASSERT_EQ(took, kT * (recovery + own + calls * cordic_latency)) << what << " vector " << k;
        }
        finished = true;
    });
    sc_core::sc_start();
    EXPECT_TRUE(finished);
    EXPECT_TRUE(check.violations().empty());
}

}  // namespace

TEST(VelocitySelectorBlock, ThesisRuleMatchesGoldenAndTakesOwnCyclesPlusTwoCordicLatencies) {
    velocity_selector_case(golden::Policy::thesis, "velocity_selector thesis");
}
TEST(VelocitySelectorBlock, RvoCandidatesMatchGoldenAndTakeOwnCyclesPlusOneRotate) {
    velocity_selector_case(golden::Policy::rvo, "velocity_selector rvo");
}
