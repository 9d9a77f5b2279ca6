// rtl/src/robot_controller.v against golden::robot_controller, at the pins.
//
// A bench plays the scheduler (states, reached, n_robots, start, the other
// robots' predictions arriving at random edges, all_predicted = AND of the
// pred_done's) and the five units (unit_responders.hpp: golden results after
// random or fixed latencies, random request back-pressure). Per step it
// checks, bit for bit:
//   - cmd == pack_commands(golden::robot_controller(...)), pred / pred_overflow
//     == the golden prediction;
//   - every request on every channel == what a recording golden Datapath saw
//     (same unit, same order, same TDATA; TUSER = Index), hence the same
//     operation counts per unit;
//   - the timing contract of docs/rtl_robot_controller.md: T1 (no TVALID while idle,
//     cmd held), T2 (prediction valid just after start), T3 (a batch's
//     beats back to back), T4 (the next batch valid just after the edge that
//     took the last result; result TREADY always high), T5 (pred_done just
//     after the prediction result, the first controller request or cmd_valid
//     just after the first edge with all_predicted), T6 (cmd_valid just after
//     the last result); with fixed latencies also the exact step length;
//   - AXI4-Stream rules on every request channel (rtl::AxisMonitor).
// A failure names policy, N, Index and the step's seed; MRCA_EQUIV_SEED=<seed>
// runs only that step in the random tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "regress/common/test_seed.hpp"
#include "Vrobot_controller_rvo_i0.h"
#include "Vrobot_controller_rvo_i2.h"
#include "Vrobot_controller_rvo_i7.h"
#include "Vrobot_controller_rvo_mw_i0.h"
#include "Vrobot_controller_rvo_mw_i2.h"
#include "Vrobot_controller_thesis_i0.h"
#include "Vrobot_controller_thesis_i2.h"
#include "regress/common/random_states.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/step_payload.hpp"
#include "unit_responders.hpp"

namespace {

using mrca::test::mix;
using mrca::test::hex;

namespace golden = mrca::golden;
namespace fixed = mrca::fixed;
namespace axis = mrca::axis;
using mrca::equiv::Bytes;
using mrca::equiv::ControllerPins;
using mrca::equiv::ControllerUnits;
using mrca::equiv::ResponderTiming;
using mrca::equiv::UnitParams;
using namespace mrca::equiv;  // channel ids

constexpr std::size_t kNmax = 8;

const char* policy_name(golden::Policy p) { return p == golden::Policy::thesis ? "thesis" : "rvo"; }

golden::ControllerParams params(golden::Policy policy) { return golden::default_params(policy); }

// The make-way models (-GMakeWay=1, the rest the rvo defaults).
golden::ControllerParams make_way_params() {
    golden::ControllerParams p = golden::default_params(golden::Policy::rvo);
    p.make_way.enabled = true;
    return p;
}

UnitParams unit_params(const golden::ControllerParams& p) {
    UnitParams u;
    u.um = p.um;
    u.cd = p.cd;
    u.vs = p.vs;
    u.cordic = p.cordic;
    return u;
}

// --------------------------------------------------------- recording datapath
// The golden units, recording every request as TDATA bytes per channel and
// every batch (channel, size) in call order. The selector's own CORDIC calls
// stay inside the selector (they are not controller traffic).
class RecordingDatapath final : public golden::Datapath {
  public:
    explicit RecordingDatapath(const golden::ControllerParams& p) : p_(p), cordic_(p.cordic) {}

    void update_units(const golden::UpdateUnitIn* in, golden::UpdateUnitOut* out, std::size_t n) override {
        for (std::size_t k = 0; k < n; ++k) {
            req[kUm].push_back(axis::pack(in[k]));
            out[k] = golden::update_unit(in[k], p_.um);
        }
        batches.push_back({kUm, n});
    }
    void collision_units(const golden::CollisionUnitIn* in, golden::CollisionUnitOut* out, std::size_t n) override {
        for (std::size_t k = 0; k < n; ++k) {
            req[kCd].push_back(axis::pack(in[k]));
            out[k] = golden::collision_unit(in[k], p_.cd);
        }
        batches.push_back({kCd, n});
    }
    void velocity_selectors(const golden::VelocitySelectorIn* in, golden::VelocitySelectorOut* out,
                            std::size_t n) override {
        for (std::size_t k = 0; k < n; ++k) {
            req[kVs].push_back(axis::pack(in[k]));
            golden::GoldenCordic own(p_.cordic);
            out[k] = golden::velocity_selector(in[k], p_.vs, own);
        }
        batches.push_back({kVs, n});
    }
    golden::CordicTranslateOut translate(fixed::Fix16_14 x, fixed::Fix16_14 y) override {
        req[kTranslate].push_back(axis::pack(axis::CordicTranslateIn{x, y}));
        batches.push_back({kTranslate, 1});
        return cordic_.translate(x, y);
    }
    golden::CordicRotateOut rotate(fixed::Fix16_14 x, fixed::Fix16_14 y, fixed::Fix16_13 phase) override {
        req[kRotate].push_back(axis::pack(axis::CordicRotateIn{x, y, phase}));
        batches.push_back({kRotate, 1});
        return cordic_.rotate(x, y, phase);
    }

    struct Batch {
        std::size_t channel, n;
    };
    std::vector<Bytes> req[kChannels];
    std::vector<Batch> batches;

  private:
    golden::ControllerParams p_;
    golden::GoldenCordic cordic_;
};

// ------------------------------------------------------------------ the bench
struct StepOptions {
    ResponderTiming timing;
    unsigned max_pred_delay = 40;  // others' predictions arrive 0..max edges after start
    unsigned idle_before = 0;      // idle cycles before start (states scrambled)
    bool check_exact_length = false;  // fixed latency, no back-pressure: exact cycle count
};

struct StepStats {
    uint64_t cycles = 0;
    golden::RobotCommand cmd;
    std::size_t ops[kChannels] = {};
};

template <class V>
class Bench {
  public:
    Bench(const golden::ControllerParams& p, std::size_t index)
        : p_(p), index_(index), units_(unit_params(p)), m_((Verilated::randReset(2), std::make_unique<V>())) {
        m_->aresetn = 0;
        m_->start = 0;
        m_->n_robots = 1;
        m_->all_predicted = 0;
        for (int k = 0; k < 3; ++k) cycle();
        m_->aresetn = 1;
        cycle();
    }
    ~Bench() { m_->final(); }

    // Runs one step; returns "" or the first failure.
    std::string step(const std::vector<golden::RobotState>& robots, const StepOptions& opt, uint64_t seed,
                     StepStats* stats = nullptr) {
        std::mt19937_64 rng(seed);
        const std::size_t n = robots.size();
        units_.configure(opt.timing, mix(seed ^ 0x55));
        units_.clear_logs();

        // Golden: target checker, predictions, then this robot's controller.
        const std::vector<bool> reached = golden::check_targets(robots, p_);
        const std::vector<golden::UpdateUnitIn> pin = golden::prediction_inputs(robots, reached, p_);
        std::vector<golden::UpdateUnitOut> predicted(n);
        for (std::size_t j = 0; j < n; ++j) predicted[j] = golden::update_unit(pin[j], p_.um);
        const bool exists = index_ < n;
        RecordingDatapath rec(p_);
        golden::RobotCommand want;
        if (exists) {
            golden::UpdateUnitOut own;
            rec.update_units(&pin[index_], &own, 1);
            want = golden::robot_controller(index_, robots, predicted, reached, p_, rec);
        }

        // Idle cycles before the step: states scrambled, nothing may move (T1).
        const bool had_cmd = m_->cmd_valid;
        const Bytes cmd_before = get_bytes(m_->cmd, 10);
        for (unsigned k = 0; k < opt.idle_before; ++k) {
            scramble(rng);
            cycle();
            if (any_request_valid()) return "T1: request TVALID while idle";
            if (bool(m_->cmd_valid) != had_cmd || get_bytes(m_->cmd, 10) != cmd_before)
                return "cmd not held while idle";
        }

        // The step's inputs: states, reached (junk beyond n), n_robots, start.
        Bytes st = mrca::system::pack_states(robots);
        st.resize(kNmax * mrca::system::kStateBytes);
        for (std::size_t b = n * mrca::system::kStateBytes; b < st.size(); ++b) st[b] = static_cast<uint8_t>(rng());
        put_bytes(m_->states, st.data(), st.size());
        uint32_t rbits = static_cast<uint32_t>(rng()) & 0xFF & ~((1u << n) - 1);
        for (std::size_t j = 0; j < n; ++j) rbits |= uint32_t{reached[j]} << j;
        m_->reached = static_cast<uint8_t>(rbits);
        m_->n_robots = static_cast<uint8_t>(n);
        // Predictions of the others arrive at random edges; junk before.
        std::vector<uint64_t> pred_at(kNmax, 0);
        Bytes pr(kNmax * 8);
        for (auto& b : pr) b = static_cast<uint8_t>(rng());
        for (std::size_t j = 0; j < n; ++j) pred_at[j] = rng() % (opt.max_pred_delay + 1);

        const uint64_t s_edge = edge_ + 1;  // the edge that samples start
        m_->start = 1;
        uint64_t pred_done_edge = 0, barrier_edge = 0, cmd_edge = 0;
        bool tready_low = false;
        const uint64_t timeout = s_edge + 400000;
        for (;;) {
            // Inputs of this cycle (before edge edge_ + 1).
            const uint64_t e = edge_ + 1;
            bool others = true;
            for (std::size_t j = 0; j < n; ++j) {
                if (j == index_) continue;
                const bool done = e > s_edge + pred_at[j];
                others &= done;
                if (done) {
                    const Bytes b = axis::pack(predicted[j]);
                    std::copy(b.begin(), b.begin() + 8, pr.begin() + static_cast<long>(8 * j));
                }
            }
            if (index_ < kNmax) {
                const uint64_t own = m_->pred;
                for (int k = 0; k < 8; ++k) pr[8 * index_ + k] = static_cast<uint8_t>(own >> (8 * k));
            }
            put_bytes(m_->predicted, pr.data(), pr.size());
            const bool allp = others && (exists ? bool(m_->pred_done) : true);
            m_->all_predicted = allp;
            ControllerPins<V>::drive(*m_, units_);
            m_->aclk = 0;
            m_->eval();
            // Samples before edge e.
            if (e > s_edge) {
                if (m_->pred_done && pred_done_edge == 0) pred_done_edge = e;
                if (pred_done_edge != 0 && allp && barrier_edge == 0) barrier_edge = e;
                if (m_->cmd_valid && cmd_edge == 0) cmd_edge = e;
            }
            tready_low |= !ControllerPins<V>::sample(*m_, units_, e);
            m_->aclk = 1;
            m_->eval();
            ++edge_;
            m_->start = 0;
            if (cmd_edge != 0 || (!exists && e > s_edge + 60)) break;
            if (e > timeout) return "timeout: no cmd_valid";
        }
        // A few idle cycles: the step is over, nothing outstanding, cmd held.
        const Bytes got_cmd = get_bytes(m_->cmd, 10);
        for (int k = 0; k < 3; ++k) {
            cycle();
            if (any_request_valid()) return "T1: request TVALID after cmd_valid";
        }
        if (tready_low) return "T4: a result TREADY was low";
        if (units_.violations() != 0) return "AXI4-Stream: " + units_.violation_messages().front();
        if (units_.outstanding() != 0) return "results still outstanding after cmd_valid";

        if (!exists) {
            for (std::size_t c = 0; c < kChannels; ++c)
                if (!units_[c].log().empty()) return "robot beyond n_robots issued a request";
            if (m_->pred_done || m_->cmd_valid) return "robot beyond n_robots raised pred_done/cmd_valid";
            return "";
        }

        // Command and prediction, bit for bit.
        const Bytes want_cmd = mrca::system::pack_commands({want});
        if (got_cmd != want_cmd || get_bytes(m_->cmd, 10) != want_cmd)
            return "cmd " + axis::tdata_hex(got_cmd.data(), 10) + " != golden " +
                   axis::tdata_hex(want_cmd.data(), 10);
        const Bytes want_pred = axis::pack(predicted[index_]);
        if (get_bytes(m_->pred, 8) != Bytes(want_pred.begin(), want_pred.begin() + 8) ||
            bool(m_->pred_overflow) != predicted[index_].overflow)
            return "pred != golden prediction";

        // Requests: same units, order, TDATA, TUSER = Index.
        for (std::size_t c = 0; c < kChannels; ++c) {
            const auto& log = units_[c].log();
            if (log.size() != rec.req[c].size())
                return std::string(channel_name(c)) + ": " + std::to_string(log.size()) + " requests, golden " +
                       std::to_string(rec.req[c].size());
            for (std::size_t k = 0; k < log.size(); ++k) {
                if (log[k].request != rec.req[c][k])
                    return std::string(channel_name(c)) + " request " + std::to_string(k) + ": " +
                           axis::tdata_hex(log[k].request.data(), log[k].request.size()) + " != golden " +
                           axis::tdata_hex(rec.req[c][k].data(), rec.req[c][k].size());
                if (log[k].user != index_) return std::string(channel_name(c)) + ": TUSER != Index";
            }
        }

        // Timing contract, batch by batch.
        std::size_t cur[kChannels] = {};
        const auto& um = units_[kUm].log();
        if (um[0].valid_edge != s_edge + 1) return "T2: prediction not valid just after start";
        const uint64_t h_pred = um[0].result_edge;
        if (pred_done_edge != h_pred + 1) return "T5: pred_done not just after the prediction result";
        uint64_t h = barrier_edge;
        cur[kUm] = 1;
        for (std::size_t b = 1; b < rec.batches.size(); ++b) {
            const auto& bt = rec.batches[b];
            const auto& log = units_[bt.channel].log();
            const std::size_t first = cur[bt.channel];
            const std::string where = "batch " + std::to_string(b) + " (" + channel_name(bt.channel) + ")";
            if (log[first].valid_edge != h + 1)
                return (b == 1 ? "T5: " : "T4: ") + where + " valid at edge " + std::to_string(log[first].valid_edge) +
                       ", expected " + std::to_string(h + 1);
            for (std::size_t k = first + 1; k < first + bt.n; ++k)
                if (log[k].valid_edge != log[k - 1].accept_edge + 1) return "T3: " + where + " beats not back to back";
            h = log[first + bt.n - 1].result_edge;
            cur[bt.channel] += bt.n;
        }
        if (cmd_edge != h + 1) return "T6: cmd_valid at edge " + std::to_string(cmd_edge) + ", expected " +
                                      std::to_string(h + 1);
        if (opt.check_exact_length) {
            // Fixed latency L, TREADY always high: a batch of n beats takes
            // n + L + 1 edges after the previous one's last result.
            const uint64_t L = opt.timing.min_latency;
            uint64_t t = s_edge + L + 2;  // prediction result taken
            if (h_pred != t) return "exact: prediction result at " + std::to_string(h_pred);
            t = barrier_edge;
            for (std::size_t b = 1; b < rec.batches.size(); ++b) t += rec.batches[b].n + L + 1;
            if (cmd_edge != t + 1) return "exact: step length";
        }
        if (stats != nullptr) {
            stats->cycles = cmd_edge - s_edge;
            stats->cmd = want;
            for (std::size_t c = 0; c < kChannels; ++c) stats->ops[c] = units_[c].log().size();
        }
        return "";
    }

  private:
    void cycle() {
        ControllerPins<V>::drive(*m_, units_);
        m_->aclk = 0;
        m_->eval();
        ControllerPins<V>::sample(*m_, units_, edge_ + 1);
        m_->aclk = 1;
        m_->eval();
        ++edge_;
    }
    bool any_request_valid() const {
        return m_->m_axis_um_tvalid || m_->m_axis_cd_tvalid || m_->m_axis_vs_tvalid ||
               m_->m_axis_translate_tvalid || m_->m_axis_rotate_tvalid;
    }
    void scramble(std::mt19937_64& rng) {
        Bytes b(kNmax * mrca::system::kStateBytes);
        for (auto& x : b) x = static_cast<uint8_t>(rng());
        put_bytes(m_->states, b.data(), b.size());
        m_->reached = static_cast<uint8_t>(rng());
        m_->n_robots = static_cast<uint8_t>(1 + rng() % kNmax);
        m_->all_predicted = rng() & 1;
    }

    golden::ControllerParams p_;
    std::size_t index_;
    ControllerUnits units_;
    std::unique_ptr<V> m_;
    uint64_t edge_ = 0;
};

// --------------------------------------------------------------- step kinds
enum class Kind { crowded, extremes, on_top, surrounded, all_reached, single, make_way };

std::vector<golden::RobotState> make_states(std::mt19937_64& rng, std::size_t n, Kind kind,
                                            std::size_t centre_index = 0) {
    using mrca::test::any16;
    std::vector<golden::RobotState> s;
    switch (kind) {
        case Kind::crowded:
        case Kind::single: {
            s = mrca::test::random_states(rng, n, mrca::test::uniform(rng, 0.2, 1.5));
            // Now and then a robot at its target or two robots very close.
            for (auto& r : s)
                if (rng() % 10 == 0) { r.tx = r.x; r.ty = r.y; }
            if (n > 1 && rng() % 4 == 0) {
                const std::size_t a = rng() % n, b = rng() % n;
                s[a].x = fixed::Q5_11::from_raw(static_cast<int16_t>(s[b].x.raw() + int(rng() % 200) - 100));
                s[a].y = fixed::Q5_11::from_raw(static_cast<int16_t>(s[b].y.raw() + int(rng() % 200) - 100));
            }
            break;
        }
        case Kind::extremes: {
            s.resize(n);
            for (auto& r : s) {
                for (fixed::Q5_11* f : {&r.x, &r.y, &r.vx, &r.vy, &r.ax, &r.ay, &r.tx, &r.ty})
                    *f = fixed::Q5_11::from_raw(any16(rng));
                switch (rng() % 4) {
                    case 0: r.free_steps = 0xFFFF; break;  // saturates at +1
                    case 1: r.free_steps = static_cast<uint16_t>(any16(rng)); break;
                    default: r.free_steps = static_cast<uint16_t>(rng() % 12); break;
                }
            }
            break;
        }
        case Kind::on_top: {
            s = mrca::test::random_states(rng, n, 0.5);
            for (auto& r : s) {
                r.x = s[0].x;
                r.y = s[0].y;
            }
            break;
        }
        case Kind::surrounded: {
            // Robot `centre` (the one under test) stands still; the others
            // are close around it (0.05..0.25 m), driving at it: every
            // candidate, the stop included, collides.
            s = mrca::test::random_states(rng, n, 0.5);
            const std::size_t centre = centre_index < n ? centre_index : 0;
            s[centre].vx = s[centre].vy = s[centre].ax = s[centre].ay = fixed::Q5_11{};
            for (std::size_t j = 0; j < n; ++j) {
                if (j == centre) continue;
                const double a = mrca::test::uniform(rng, -3.14159, 3.14159);
                const double d = mrca::test::uniform(rng, 0.05, 0.25);
                const double sp = mrca::test::uniform(rng, 0.1, 0.4);
                s[j].x = mrca::test::metres(s[centre].x.to_real() + d * std::cos(a));
                s[j].y = mrca::test::metres(s[centre].y.to_real() + d * std::sin(a));
                s[j].vx = mrca::test::metres(-sp * std::cos(a));
                s[j].vy = mrca::test::metres(-sp * std::sin(a));
            }
            break;
        }
        case Kind::make_way: {
            // Robot `centre` (the one under test) is at its target; most
            // others are close by (0.15..0.7 m), heading past it (their
            // target beyond it, up to 0.4 m off its line), half of them on a
            // detour (free_steps 5..14), now and then one at its target:
            // make way triggers often, on either side, and sometimes not.
            s = mrca::test::random_states(rng, n, 0.4);
            const std::size_t centre = centre_index < n ? centre_index : 0;
            golden::RobotState& me = s[centre];
            me.tx = fixed::Q5_11::from_raw(static_cast<int16_t>(me.x.raw() + int(rng() % 101) - 50));
            me.ty = fixed::Q5_11::from_raw(static_cast<int16_t>(me.y.raw() + int(rng() % 101) - 50));
            me.free_steps = static_cast<uint16_t>(rng() % 16);
            if (rng() % 2) me.vx = me.vy = me.ax = me.ay = fixed::Q5_11{};
            const double cx = me.x.to_real(), cy = me.y.to_real();
            for (std::size_t j = 0; j < n; ++j) {
                if (j == centre || rng() % 5 == 0) continue;  // some stay random
                golden::RobotState& r = s[j];
                const double a = mrca::test::uniform(rng, -3.14159, 3.14159);
                const double d = mrca::test::uniform(rng, 0.15, 0.7);
                const double ux = -std::cos(a), uy = -std::sin(a);  // towards me
                const double beyond = mrca::test::uniform(rng, 0.1, 1.5);
                const double off = mrca::test::uniform(rng, -0.4, 0.4);
                r.x = mrca::test::metres(cx + d * std::cos(a));
                r.y = mrca::test::metres(cy + d * std::sin(a));
                r.tx = mrca::test::metres(cx + beyond * ux - off * uy);
                r.ty = mrca::test::metres(cy + beyond * uy + off * ux);
                r.free_steps = static_cast<uint16_t>(rng() % 2 ? 5 + rng() % 10 : rng() % 5);
                if (rng() % 8 == 0) { r.tx = r.x; r.ty = r.y; }  // at its target: never in whose way
            }
            break;
        }
        case Kind::all_reached: {
            s = mrca::test::random_states(rng, n, 1.0);
            for (auto& r : s) {
                r.tx = fixed::Q5_11::from_raw(static_cast<int16_t>(r.x.raw() + int(rng() % 101) - 50));
                r.ty = fixed::Q5_11::from_raw(static_cast<int16_t>(r.y.raw() + int(rng() % 101) - 50));
                r.free_steps = static_cast<uint16_t>(rng());
            }
            break;
        }
    }
    return s;
}

// Per-step timing: sometimes the real units' latencies, sometimes random
// latencies and back-pressure.
StepOptions random_options(std::mt19937_64& rng) {
    StepOptions o;
    switch (rng() % 4) {
        case 0: o.timing = {0, 0, 1.0}; break;
        case 1: o.timing = {1, 6, 0.6}; break;
        case 2: o.timing = {0, 20, 0.3}; break;
        default: o.timing = {4, 18, 1.0}; break;
    }
    o.max_pred_delay = static_cast<unsigned>(rng() % 30);
    o.idle_before = static_cast<unsigned>(rng() % 3);
    return o;
}

struct Coverage {
    std::size_t steps = 0, avoided = 0, fallback = 0, biased = 0, overflow = 0, reached = 0, made_way = 0;
    std::size_t backed = 0;  // rvo: commands whose candidate heads a quarter turn or more off the preferred
    uint64_t cycles = 0;
    std::size_t ops[kChannels] = {};
    void add(const StepStats& s) {
        ++steps;
        avoided += s.cmd.avoided;
        fallback += s.cmd.fallback;
        biased += s.cmd.biased;
        overflow += s.cmd.overflow;
        reached += s.cmd.reached;
        made_way += s.cmd.made_way;
        cycles += s.cycles;
        for (std::size_t c = 0; c < kChannels; ++c) ops[c] += s.ops[c];
    }
    std::string str() const {
        std::ostringstream o;
        o << steps << " steps, " << cycles << " cycles; avoided " << avoided << ", fallback " << fallback
          << ", biased " << biased << ", overflow " << overflow << ", reached " << reached << ", made_way "
          << made_way << ", backed " << backed << "; ops um " << ops[kUm]
          << " cd " << ops[kCd] << " vs " << ops[kVs] << " translate " << ops[kTranslate] << " rotate "
          << ops[kRotate];
        return o.str();
    }
};

// Runs `steps` steps of `kind` with N robots on one model (back to back, no
// reset in between). MRCA_EQUIV_SEED=<step seed> runs only that step.
template <class V>
Coverage run_steps_with(const golden::ControllerParams& p, std::size_t index, std::size_t n, Kind kind,
                        std::size_t steps, uint64_t base_seed, bool random_timing = true) {
    const golden::Policy policy = p.policy;
    Bench<V> bench(p, index);
    Coverage cov;
    const char* replay = std::getenv("MRCA_EQUIV_SEED");
    if (replay != nullptr) steps = 1;
    for (std::size_t k = 0; k < steps; ++k) {
        const uint64_t seed = replay != nullptr ? std::strtoull(replay, nullptr, 0) : mix(base_seed + k);
        std::mt19937_64 rng(seed);
        const std::vector<golden::RobotState> robots = make_states(rng, n, kind, index);
        StepOptions opt = random_timing ? random_options(rng) : StepOptions{};
        StepStats st;
        const std::string err = bench.step(robots, opt, seed, &st);
        if (!err.empty()) {
            ADD_FAILURE() << "policy " << policy_name(policy) << ", N " << n << ", robot index " << index
                          << ", step " << k << ", seed " << hex(seed) << " (MRCA_EQUIV_SEED=" << hex(seed)
                          << "): " << err;
            return cov;
        }
        cov.add(st);
        if (policy == golden::Policy::rvo && st.cmd.avoided && !st.cmd.fallback && !st.cmd.reached) {
            cov.backed += golden::rvo_candidate_rom(p.vs.rvo)[st.cmd.iterations].backs_off() ? 1 : 0;
        }
    }
    std::printf("[ %s%s N=%zu Index=%zu ] %s\n", policy_name(policy), p.make_way.enabled ? " make_way" : "", n,
                index, cov.str().c_str());
    return cov;
}
template <class V>
Coverage run_steps(golden::Policy policy, std::size_t index, std::size_t n, Kind kind, std::size_t steps,
                   uint64_t base_seed, bool random_timing = true) {
    return run_steps_with<V>(params(policy), index, n, kind, steps, base_seed, random_timing);
}

// ------------------------------------------------------------------ defaults
std::string rtl_text() {
    std::ifstream f(ROBOT_CONTROLLER_RTL);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

long long rtl_default(const std::string& text, const std::string& name) {
    const std::regex re("parameter\\s+(?:integer|\\[31:0\\])\\s+" + name + "\\s*=\\s*(?:32'd)?(-?[0-9]+)");
    std::smatch m;
    if (!std::regex_search(text, m, re)) return -999999;
    return std::stoll(m[1]);
}

TEST(Rvo, ParameterDefaultsEqualGoldenDefaultsIncludingRvoTableSize) {
    const std::string text = rtl_text();
    ASSERT_FALSE(text.empty()) << ROBOT_CONTROLLER_RTL;
    const golden::ControllerParams p = params(golden::Policy::rvo);
    EXPECT_EQ(rtl_default(text, "RvoTable"), static_cast<long long>(golden::rvo_candidate_rom(p.vs.rvo).size()));
    EXPECT_EQ(rtl_default(text, "NMax"), 8);
    EXPECT_EQ(rtl_default(text, "Policy"), 1);
    EXPECT_EQ(rtl_default(text, "T"), p.t);
    EXPECT_EQ(rtl_default(text, "R2"), p.r2.raw());
    EXPECT_EQ(rtl_default(text, "R2Reached"), p.r2_reached.raw());
    EXPECT_EQ(rtl_default(text, "NearR2"), p.near_r2.raw());
    EXPECT_EQ(rtl_default(text, "FreeStepsK"), p.free_steps_k);
    EXPECT_EQ(rtl_default(text, "MaxIterations"), p.max_iterations);
    EXPECT_EQ(rtl_default(text, "RightHandRule"), p.right_hand_rule ? 1 : 0);
    EXPECT_EQ(rtl_default(text, "VMax"), p.planner.v_max.raw());
    EXPECT_EQ(rtl_default(text, "GainQ8_8"), p.planner.gain_q8_8);
    EXPECT_EQ(rtl_default(text, "Bias"), p.planner.bias.raw());
    EXPECT_EQ(p.candidates_per_batch, 1u);
    // The thesis models are verilated with the thesis' T / R2 / R2Reached / RightHandRule.
    const golden::ControllerParams q = params(golden::Policy::thesis);
    EXPECT_EQ(q.t, 1);
    EXPECT_EQ(q.r2.raw(), 0x318FCu);
    EXPECT_EQ(q.r2_reached.raw(), 0x318FCu);
    EXPECT_FALSE(q.right_hand_rule);
    EXPECT_EQ(q.um.t_frac_bits, 0u);
    EXPECT_EQ(p.um.t_frac_bits, 8u);
}

using golden::Policy;

// Random crowded steps, random latencies and back-pressure.
TEST(Rvo, CommandsEqualGoldenOver1000RandomStepsN2) {
    const Coverage c = run_steps<Vrobot_controller_rvo_i0>(Policy::rvo, 0, 2, Kind::crowded, 1000, 0x1000);
    EXPECT_GT(c.avoided, 0u);
}
TEST(Rvo, CommandsEqualGoldenOver1000RandomStepsN3) {
    const Coverage c = run_steps<Vrobot_controller_rvo_i2>(Policy::rvo, 2, 3, Kind::crowded, 1000, 0x2000);
    EXPECT_GT(c.avoided, 0u);
    EXPECT_GT(c.biased, 0u);
}
TEST(Rvo, CommandsEqualGoldenOver1000RandomStepsN8) {
    const Coverage c = run_steps<Vrobot_controller_rvo_i2>(Policy::rvo, 2, 8, Kind::crowded, 1000, 0x3000);
    EXPECT_GT(c.avoided, 0u);
    EXPECT_GT(c.biased, 0u);
    EXPECT_GT(c.reached, 0u);
}
TEST(Rvo, CommandsEqualGoldenOver300RandomStepsN8LastIndex) {
    run_steps<Vrobot_controller_rvo_i7>(Policy::rvo, 7, 8, Kind::crowded, 300, 0x3800);
}
TEST(Thesis, CommandsEqualGoldenOver1000RandomStepsN2) {
    const Coverage c = run_steps<Vrobot_controller_thesis_i0>(Policy::thesis, 0, 2, Kind::crowded, 1000, 0x4000);
    EXPECT_GT(c.avoided, 0u);
}
TEST(Thesis, CommandsEqualGoldenOver1000RandomStepsN3) {
    const Coverage c = run_steps<Vrobot_controller_thesis_i2>(Policy::thesis, 2, 3, Kind::crowded, 1000, 0x5000);
    EXPECT_GT(c.avoided, 0u);
}
TEST(Thesis, CommandsEqualGoldenOver1000RandomStepsN8) {
    const Coverage c = run_steps<Vrobot_controller_thesis_i2>(Policy::thesis, 2, 8, Kind::crowded, 1000, 0x6000);
    EXPECT_GT(c.avoided, 0u);
    EXPECT_GT(c.reached, 0u);
}

// int16 extremes in every state field: saturation and overflow paths.
TEST(Rvo, CommandsEqualGoldenWithInt16ExtremeStates) {
    Coverage c;
    for (std::size_t n : {1, 2, 3, 8}) {
        const Coverage k = run_steps<Vrobot_controller_rvo_i0>(Policy::rvo, 0, n, Kind::extremes, 300, 0x7000 + n * 0x100);
        c.overflow += k.overflow;
    }
    EXPECT_GT(c.overflow, 0u);
}
TEST(Thesis, CommandsEqualGoldenWithInt16ExtremeStates) {
    Coverage c;
    for (std::size_t n : {1, 2, 3, 8}) {
        const Coverage k =
            run_steps<Vrobot_controller_thesis_i0>(Policy::thesis, 0, n, Kind::extremes, 300, 0x8000 + n * 0x100);
        c.overflow += k.overflow;
    }
    EXPECT_GT(c.overflow, 0u);
}

// n_robots = 1: planner (and UM) only, no collision checks.
TEST(Rvo, SingleRobotPlansAndCommitsWithoutCollisionChecks) {
    const Coverage c = run_steps<Vrobot_controller_rvo_i0>(Policy::rvo, 0, 1, Kind::single, 200, 0x9000);
    EXPECT_EQ(c.ops[kCd], 0u);
    EXPECT_EQ(c.ops[kVs], 0u);
}
TEST(Thesis, SingleRobotCommitsWithoutCollisionChecks) {
    const Coverage c = run_steps<Vrobot_controller_thesis_i0>(Policy::thesis, 0, 1, Kind::single, 200, 0x9100);
    EXPECT_EQ(c.ops[kCd], 0u);
    EXPECT_EQ(c.ops[kVs], 0u);
}

// Every robot at its target: prediction standing still, idle command.
TEST(Rvo, AllReachedPredictStandingStillAndReportIdleCommands) {
    for (std::size_t n : {2, 8}) {
        const Coverage c = run_steps<Vrobot_controller_rvo_i0>(Policy::rvo, 0, n, Kind::all_reached, 100, 0xA000 + n);
        EXPECT_EQ(c.reached, c.steps);
        EXPECT_EQ(c.ops[kUm], c.steps);  // the prediction only
    }
}
TEST(Thesis, AllReachedPredictStandingStillAndReportIdleCommands) {
    for (std::size_t n : {3, 8}) {
        const Coverage c =
            run_steps<Vrobot_controller_thesis_i2>(Policy::thesis, 2, n, Kind::all_reached, 100, 0xA100 + n);
        EXPECT_EQ(c.reached, c.steps);
        EXPECT_EQ(c.ops[kUm], c.steps);
    }
}

// Robots on top of each other (relative position 0: the rvo collision unit
// sees no approach), and robots crowding a standing one: fallback after the
// whole table (limit - 1 iterations, stop included).
TEST(Rvo, RobotsOnTopOfEachOtherAndSurroundedFallBackAfterTheWholeTable) {
    const golden::ControllerParams p = params(Policy::rvo);
    const std::size_t limit =
        std::min<std::size_t>(golden::rvo_candidate_rom(p.vs.rvo).size(), std::size_t{p.max_iterations} + 1);
    for (std::size_t n : {3, 8}) {
        run_steps<Vrobot_controller_rvo_i2>(Policy::rvo, 2, n, Kind::on_top, 60, 0xB000 + n);
        const Coverage c = run_steps<Vrobot_controller_rvo_i2>(Policy::rvo, 2, n, Kind::surrounded, 60, 0xB100 + n);
        EXPECT_GT(c.fallback, n == 8 ? 30u : 0u);
        EXPECT_GE(c.ops[kVs], c.fallback * (limit - 1));
    }
}
TEST(Thesis, RobotsOnTopOfEachOtherFallBackAfterMaxIterations) {
    const golden::ControllerParams p = params(Policy::thesis);
    Bench<Vrobot_controller_thesis_i0> bench(p, 0);
    std::size_t fallbacks = 0;
    for (std::size_t n : {2, 3, 8}) {
        for (std::size_t k = 0; k < 40; ++k) {
            const uint64_t seed = mix(0xC000 + n * 100 + k);
            std::mt19937_64 rng(seed);
            const auto robots = make_states(rng, n, k % 2 ? Kind::on_top : Kind::surrounded);
            StepStats st;
            const std::string err = bench.step(robots, random_options(rng), seed, &st);
            ASSERT_EQ(err, "") << "policy thesis, N " << n << ", robot index 0, seed " << hex(seed);
            if (st.cmd.fallback) {
                ++fallbacks;
                EXPECT_EQ(st.cmd.iterations, p.max_iterations) << "seed " << hex(seed);
                EXPECT_EQ(st.ops[kVs], p.max_iterations) << "seed " << hex(seed);
            }
        }
    }
    EXPECT_GT(fallbacks, 60u);
}

// Fixed latencies, TREADY always high: the exact cycle count of T2..T6.
template <class V>
void exact_timing_with(const golden::ControllerParams& p, std::size_t index, uint64_t base,
                       std::initializer_list<Kind> kinds, Coverage* cov = nullptr) {
    const golden::Policy policy = p.policy;
    Bench<V> bench(p, index);
    for (unsigned L : {0u, 1u, 7u, 18u}) {
        for (std::size_t n : {1, 2, 3, 8}) {
            if (index >= n) continue;
            for (Kind kind : kinds) {
                for (std::size_t k = 0; k < 10; ++k) {
                    const uint64_t seed = mix(base + L * 1000 + n * 100 + static_cast<uint64_t>(kind) * 10 + k);
                    std::mt19937_64 rng(seed);
                    const auto robots = make_states(rng, n, kind, index);
                    StepOptions o;
                    o.timing = {L, L, 1.0};
                    o.max_pred_delay = static_cast<unsigned>(rng() % 5);
                    o.idle_before = static_cast<unsigned>(rng() % 2);
                    o.check_exact_length = true;
                    StepStats st;
                    const std::string err = bench.step(robots, o, seed, &st);
                    ASSERT_EQ(err, "") << "policy " << policy_name(policy) << ", N " << n << ", robot index "
                                       << index << ", latency " << L << ", seed " << hex(seed);
                    if (cov != nullptr) cov->add(st);
                }
            }
        }
    }
}
template <class V>
void exact_timing(Policy policy, std::size_t index, uint64_t base) {
    exact_timing_with<V>(params(policy), index, base, {Kind::crowded, Kind::all_reached, Kind::surrounded});
}
TEST(Rvo, TimingContractT2ToT6ExactWithFixedLatencies) {
    exact_timing<Vrobot_controller_rvo_i0>(Policy::rvo, 0, 0xD000);
    exact_timing<Vrobot_controller_rvo_i2>(Policy::rvo, 2, 0xD100);
}
TEST(Thesis, TimingContractT2ToT6ExactWithFixedLatencies) {
    exact_timing<Vrobot_controller_thesis_i0>(Policy::thesis, 0, 0xE000);
    exact_timing<Vrobot_controller_thesis_i2>(Policy::thesis, 2, 0xE100);
}

// A controller whose robot does not exist in this step stays idle.
TEST(Rvo, RobotBeyondNRobotsStaysIdle) {
    const golden::ControllerParams p = params(Policy::rvo);
    Bench<Vrobot_controller_rvo_i2> bench(p, 2);
    for (std::size_t k = 0; k < 20; ++k) {
        const uint64_t seed = mix(0xF000 + k);
        std::mt19937_64 rng(seed);
        const std::size_t n = 1 + k % 2;
        ASSERT_EQ(bench.step(make_states(rng, n, Kind::crowded), random_options(rng), seed), "")
            << "N " << n << ", seed " << hex(seed);
        // ...and works again afterwards.
        ASSERT_EQ(bench.step(make_states(rng, 3, Kind::crowded), random_options(rng), seed), "")
            << "N 3 after N " << n << ", seed " << hex(seed);
    }
}

// ------------------------------------------------------------------ make way
TEST(MakeWay, ParameterDefaultsEqualGoldenMakeWayDefaults) {
    const std::string text = rtl_text();
    const golden::MakeWayParams mw;
    EXPECT_EQ(rtl_default(text, "MakeWay"), mw.enabled ? 1 : 0);
    EXPECT_EQ(rtl_default(text, "MakeWayReachR2"), mw.reach_r2.raw());
    EXPECT_EQ(rtl_default(text, "MakeWayLineR2"), mw.line_r2.raw());
    EXPECT_EQ(rtl_default(text, "MakeWayOffset"), mw.offset.raw());
}

// The robot under test at its target among detouring robots heading past
// it: the sensing batch, the side call, the translate of the other's line,
// the rotate and the candidate search, bit for bit; a good share of the
// steps must make way (else the test proves nothing), some must not.
TEST(MakeWay, ReachedRobotStepsAsideForDetouringRobotsAsGoldenOver1000RandomSteps) {
    const golden::ControllerParams p = make_way_params();
    Coverage c;
    const Coverage a = run_steps_with<Vrobot_controller_rvo_mw_i0>(p, 0, 2, Kind::make_way, 300, 0x11000);
    const Coverage b = run_steps_with<Vrobot_controller_rvo_mw_i2>(p, 2, 3, Kind::make_way, 300, 0x12000);
    const Coverage d = run_steps_with<Vrobot_controller_rvo_mw_i2>(p, 2, 8, Kind::make_way, 400, 0x13000);
    for (const Coverage* k : {&a, &b, &d}) {
        EXPECT_GT(k->made_way, k->steps / 5) << "too few make-way commands: " << k->str();
        EXPECT_GT(k->reached, k->steps / 20) << "too few idle commands: " << k->str();
        c.avoided += k->avoided;
    }
    EXPECT_GT(c.avoided, 0u);
}

// The ordinary random steps with make way on: a robot that has not reached
// searches as without it, and counts a backing-off step as waited (some
// steps must back off, else the count is not checked); a reached one idles
// or makes way.
TEST(MakeWay, CommandsEqualGoldenOver1000RandomCrowdedStepsN8) {
    const Coverage c = run_steps_with<Vrobot_controller_rvo_mw_i2>(make_way_params(), 2, 8, Kind::crowded, 1000, 0x14000);
    EXPECT_GT(c.backed, c.steps / 100) << c.str();
}
TEST(MakeWay, CommandsEqualGoldenWithInt16ExtremeStates) {
    for (std::size_t n : {1, 2, 8})
        run_steps_with<Vrobot_controller_rvo_mw_i0>(make_way_params(), 0, n, Kind::extremes, 200, 0x15000 + n * 0x100);
}
TEST(MakeWay, AllReachedSenseThenIdleWithoutMakingWay) {
    const Coverage c =
        run_steps_with<Vrobot_controller_rvo_mw_i0>(make_way_params(), 0, 8, Kind::all_reached, 100, 0x16000);
    EXPECT_EQ(c.reached, c.steps);
    EXPECT_EQ(c.made_way, 0u);
    EXPECT_EQ(c.ops[kCd], c.steps * 7);  // the sensing batch only
}
// n_robots = 1: no one to make way for, the idle command at once.
TEST(MakeWay, SingleReachedRobotIdlesWithoutSensing) {
    const Coverage c =
        run_steps_with<Vrobot_controller_rvo_mw_i0>(make_way_params(), 0, 1, Kind::all_reached, 50, 0x17000);
    EXPECT_EQ(c.reached, c.steps);
    EXPECT_EQ(c.ops[kCd], 0u);
}

// Fixed latencies, TREADY always high: make way's batches follow T4/T6 to
// the cycle (sensing after the barrier, the side call, translate, rotate,
// the candidates).
TEST(MakeWay, TimingContractExactWithFixedLatencies) {
    Coverage c;
    exact_timing_with<Vrobot_controller_rvo_mw_i0>(make_way_params(), 0, 0x18000,
                                                   {Kind::make_way, Kind::all_reached, Kind::crowded}, &c);
    exact_timing_with<Vrobot_controller_rvo_mw_i2>(make_way_params(), 2, 0x18100, {Kind::make_way}, &c);
    EXPECT_GT(c.made_way, c.steps / 8) << c.str();
    std::printf("[ make_way exact timing ] %s\n", c.str().c_str());
}

}  // namespace
