// RTL scheduler (rtl/src/scheduler.v, NMax = 8 robot_controller instances)
// against golden::accelerator_step, whole steps at the pins. The bench drives
// s_axis_step, plays every unit channel of every robot with the golden
// responders of unit_responders.hpp (random latencies and request
// back-pressure in some traffic profiles) and takes m_axis_commands. Per step
// it checks:
//   - the commands beat equals pack_commands(golden commands) bit for bit
//     (robots >= n zero), TUSER the number of overflowed predictions;
//   - every robot's request beats (all five channels, in handshake order)
//     equal the golden Datapath calls of its prediction and controller, TDATA
//     byte for byte, TUSER = robot, TLAST = 1 (the responders' monitors);
//     so the beats per channel type equal the golden step counters (um_ops,
//     cd_ops, vs_ops; cordic_ops minus the selectors' own CORDIC calls);
//   - docs/rtl_scheduler.md timing: step TREADY high exactly while idle; the
//     prediction requests valid from just after A + 2 (A = step handshake;
//     A + n^2 + n + 4 with neighbour selection);
//     every non-reached robot's first request after the barrier valid from
//     just after P + 1 (P = the edge that took the last prediction); the
//     commands beat valid from just after H, the edge at which the last
//     existing controller's cmd_valid rose (a non-reached robot's last
//     result edge, a reached robot's P + 1), held stable until taken; no
//     request from a robot >= n or outside a step.
// Failures name the policy, N, the test seed and the step (its states are a
// function of both); MRCA_EQUIV_SEED=<seed> replays another seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "Vscheduler_rvo.h"
#include "Vscheduler_rvo_nbr.h"
#include "Vscheduler_rvo_nbr_g4.h"
#include "Vscheduler_rvo_nbr_l3.h"
#include "Vscheduler_rvo_tc3.h"
#include "Vscheduler_thesis.h"
#include "regress/common/random_states.hpp"
#include "rtl/bridge/axis_monitor.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/system/step_payload.hpp"
#include "step_bench.hpp"
#include "unit_responders.hpp"

namespace {

using namespace mrca::equiv::step_bench;  // its aliases: golden, axis, eq, Bytes, Policy, RobotState

constexpr std::size_t kNmax = 8;  // the models' NMax
constexpr std::size_t kStateBytes = mrca::system::kStateBytes;
constexpr std::size_t kCommandBytes = mrca::system::kCommandBytes;
constexpr uint64_t kStepWatchdog = 400000;  // cycles; a step longer than this is a hang

// The accepting edge A to the edge at which the controllers sample their
// start (docs/rtl_scheduler.md): A + 2 with a target checker per robot;
// A + 2 + ceil(n / K) with K shared checkers (each group's compare is
// registered); with neighbour selection the last list's edge, which comes
// later than either.
uint64_t start_edges(const std::vector<RobotState>& robots, const golden::ControllerParams& p, unsigned lanes,
                     unsigned grid_bits, unsigned checkers) {
    const std::size_t n = robots.size();
    const uint64_t checked = 2 + (checkers == 0 ? 0 : (n + checkers - 1) / checkers);
    return golden::selects_all(p.nbr) ? checked : std::max(checked, nbr_packet_edges(robots, p, lanes, grid_bits));
}

// Each model's parameters and its selection block's and target checkers'
// shape (below, after the models).
template <class M>
struct ModelParams;

// --- the bench ----------------------------------------------------------------------
template <class M>
class Bench : public SlotBench<M, Bench<M>> {
    using Base = SlotBench<M, Bench<M>>;
    friend Base;  // drive_idle_inputs
    using Base::cmd_monitor_, Base::edge_, Base::in_flight_, Base::m_, Base::p_, Base::rng_, Base::traffic_,
        Base::units_, Base::fail, Base::u01, Base::drive_units, Base::sample_units;

  public:
    using Base::ok, Base::reset;
    Bench(const char* name, const golden::ControllerParams& p, uint64_t seed)
        : Base(name, p, seed, 0xbe7c, kNmax, "robot", false, nullptr) {
        reset(4);
    }

    const StepStats& stats() const { return stats_; }

    // One step: offer it (after a gap), run it to its commands handshake,
    // check everything. tuser = n_robots as sent (robots.size() unless a
    // refused step is wanted). abort_after: pull aresetn after that many
    // cycles from the offer instead (the step is then not checked).
    // Returns false on a failure.
    bool step(const std::vector<RobotState>& robots, const std::string& what, long tuser = -1,
              long abort_after = -1) {
        const std::size_t n = robots.size();
        const uint16_t n_sent = static_cast<uint16_t>(tuser < 0 ? static_cast<long>(n) : tuser);
        const bool refused = n_sent == 0 || n_sent > kNmax;
        const std::string at = what + ": ";

        Bytes tdata(kNmax * kStateBytes);
        for (uint8_t& b : tdata) b = static_cast<uint8_t>(rng_());  // slots >= n: junk
        const Bytes packed = mrca::system::pack_states(robots);
        std::copy(packed.begin(), packed.end(), tdata.begin());
        Expected e;
        if (!refused) {
            e = expect(robots, p_);
            for (const std::string& s : e.problems) fail(at + "golden recording disagrees with accelerator_step: " + s);
            e.commands.resize(kNmax * kCommandBytes, 0);
        } else {
            e.commands.assign(kNmax * kCommandBytes, 0);
            e.tuser = 0xFFFF;
        }
        for (auto& u : units_) u->clear_logs();

        const unsigned gap = traffic_->max_gap == 0 ? 0 : static_cast<unsigned>(rng_() % (traffic_->max_gap + 1));
        const uint64_t offer_edge = edge_ + gap;  // TVALID from just after this edge
        const uint64_t start = edge_;
        uint64_t accept = 0, first_cmd_valid = 0, cmd_edge = 0;
        Bytes cmd_data;
        uint16_t cmd_user = 0;
        bool accepted = false, done = false;

        while (!done) {
            if (edge_ - start > kStepWatchdog) {
                fail(at + "no commands beat within " + std::to_string(kStepWatchdog) + " cycles");
                return false;
            }
            if (abort_after >= 0 && edge_ - start >= static_cast<uint64_t>(abort_after)) {
                reset(1 + static_cast<unsigned>(rng_() % 3));
                return ok();
            }
            // Low phase: every input for this cycle.
            const bool offering = !accepted && edge_ >= offer_edge;
            m_->s_axis_step_tvalid = offering;
            if (offering) {
                put_slice(m_->s_axis_step_tdata, 0, tdata.data(), tdata.size());
                m_->s_axis_step_tuser = n_sent;
                m_->s_axis_step_tlast = 1;
            } else {
                junk_step();
            }
            const bool cmd_ready = traffic_->cmd_ready >= 1.0 || u01() < traffic_->cmd_ready;
            m_->m_axis_commands_tready = cmd_ready;
            drive_units();
            m_->aclk = 0;
            m_->eval();

            // Sample the outputs just before the edge.
            const uint64_t next = edge_ + 1;
            auto here = [&]() {
                return at + "edge " + std::to_string(next) + " (step accepted at " +
                       (accepted ? std::to_string(accept) : std::string("-")) + "): ";
            };
            if (static_cast<bool>(m_->s_axis_step_tready) != !in_flight_)
                fail(here() + "s_axis_step_tready " + std::to_string(m_->s_axis_step_tready) +
                     (in_flight_ ? " during a step" : " while idle"));
            const bool cv = m_->m_axis_commands_tvalid;
            // Requests only from existing robots, only until the commands are valid.
            check_request_valids(here, accepted && !refused && !cv && first_cmd_valid == 0 ? n : 0);
            Bytes cd(kNmax * kCommandBytes);
            get_slice(m_->m_axis_commands_tdata, 0, cd.data(), cd.size());
            const uint16_t cu = m_->m_axis_commands_tuser;
            cmd_monitor_->sample(next, cv, cmd_ready, cd.data(), cd.size(), cu, m_->m_axis_commands_tlast);
            if (cv && !in_flight_) fail(here() + "m_axis_commands_tvalid while idle");
            if (cv && first_cmd_valid == 0) {
                first_cmd_valid = next;
                cmd_data = cd;
                cmd_user = cu;
            }
            const bool step_hs = offering && m_->s_axis_step_tready;
            const bool cmd_hs = cv && cmd_ready && in_flight_;
            sample_units(next);

            m_->aclk = 1;
            m_->eval();
            edge_ = next;
            ++stats_.cycles;
            if (step_hs) {
                accepted = true;
                in_flight_ = true;
                accept = edge_;
            }
            if (cmd_hs) {
                cmd_edge = edge_;
                in_flight_ = false;
                done = true;
            }
            if (!ok()) return false;
        }
        ++stats_.steps;

        // The commands beat.
        if (cmd_data != e.commands)
            fail(at + "commands\n  rtl    " + hex_bytes(cmd_data) + "\n  golden " + hex_bytes(e.commands) +
                 describe_commands(cmd_data, e.commands, n));
        if (cmd_user != e.tuser)
            fail(at + "commands TUSER " + std::to_string(cmd_user) + ", golden " + std::to_string(e.tuser));
        for (const std::string& v : cmd_monitor_->violations()) fail(at + v);

        if (refused) {
            if (first_cmd_valid != accept + 1)
                fail(at + "refused step: commands first sampled valid at edge " + std::to_string(first_cmd_valid) +
                     ", want " + std::to_string(accept + 1) + " (accepted at " + std::to_string(accept) + ")");
            last_accept_ = accept;
            last_cmd_edge_ = cmd_edge;
            last_first_cmd_valid_ = first_cmd_valid;
            return ok();
        }

        // Each robot's request stream against its golden calls, and the timing.
        uint64_t per_channel[eq::kChannels] = {};
        uint64_t pred_taken = 0;  // P: the edge that took the last prediction
        std::vector<std::vector<const eq::BeatRecord*>> beats(n);
        std::vector<std::vector<std::size_t>> beat_ch(n);
        for (std::size_t j = 0; j < n; ++j) {
            std::vector<std::pair<const eq::BeatRecord*, std::size_t>> all;
            for (std::size_t c = 0; c < eq::kChannels; ++c) {
                for (const eq::BeatRecord& b : (*units_[j])[c].log()) all.push_back({&b, c});
                per_channel[c] += (*units_[j])[c].log().size();
            }
            std::sort(all.begin(), all.end(),
                      [](const auto& a, const auto& b) { return a.first->accept_edge < b.first->accept_edge; });
            for (const auto& [b, c] : all) {
                beats[j].push_back(b);
                beat_ch[j].push_back(c);
            }
            const std::string rj = at + "robot " + std::to_string(j) + ": ";
            const std::vector<Op>& want = e.ops[j];
            for (std::size_t k = 0; k < std::max(want.size(), beats[j].size()); ++k) {
                if (k >= beats[j].size()) {
                    fail(rj + "request " + std::to_string(k) + " (" + eq::channel_name(want[k].channel) +
                         ") never sent; " + std::to_string(beats[j].size()) + " of " + std::to_string(want.size()));
                    break;
                }
                if (k >= want.size()) {
                    fail(rj + "extra request " + std::to_string(k) + " on " + eq::channel_name(beat_ch[j][k]));
                    break;
                }
                if (beat_ch[j][k] != want[k].channel || beats[j][k]->request != want[k].request) {
                    fail(rj + "request " + std::to_string(k) + ": rtl " + eq::channel_name(beat_ch[j][k]) + " " +
                         hex_bytes(beats[j][k]->request) + ", golden " + eq::channel_name(want[k].channel) + " " +
                         hex_bytes(want[k].request));
                    break;
                }
                if (beats[j][k]->user != j)
                    fail(rj + "request " + std::to_string(k) + " TUSER " + std::to_string(beats[j][k]->user));
            }
            if (!beats[j].empty()) pred_taken = std::max(pred_taken, beats[j][0]->result_edge);
            for (std::size_t c = 0; c < eq::kChannels; ++c)
                for (const std::string& v : (*units_[j])[c].monitor().violations()) fail(rj + v);
        }
        for (std::size_t c = 0; c < eq::kChannels; ++c)
            if (per_channel[c] != e.per_channel[c])
                fail(at + eq::channel_name(c) + " beats " + std::to_string(per_channel[c]) + ", golden " +
                     std::to_string(e.per_channel[c]));
        if (per_channel[eq::kUm] != e.counters.um_ops || per_channel[eq::kCd] != e.counters.cd_ops ||
            per_channel[eq::kVs] != e.counters.vs_ops ||
            per_channel[eq::kTranslate] + per_channel[eq::kRotate] != e.counters.cordic_ops - e.vs_cordic)
            fail(at + "beats per unit type differ from the golden step counters");
        if (!ok()) return false;

        // Timing (docs/rtl_scheduler.md).
        uint64_t h = 0;  // the edge at which the last cmd_valid rose
        for (std::size_t j = 0; j < n; ++j) {
            const std::string rj = at + "robot " + std::to_string(j) + ": ";
            // T2 + scheduler: start at A + 2 (shared target checkers: A + 2
            // + ceil(n / K); with neighbour selection at the last list's
            // edge, A + n^2 + n + 4), prediction valid from just after it.
            const uint64_t to_start = start_edges(robots, p_, ModelParams<M>::kLanes, ModelParams<M>::kGridBits,
                                                  ModelParams<M>::kTargetCheckers);
            if (beats[j][0]->valid_edge != accept + to_start + 1)
                fail(rj + "prediction request first sampled valid at edge " +
                     std::to_string(beats[j][0]->valid_edge) + ", want " + std::to_string(accept + to_start + 1) +
                     " (valid from just after A + " + std::to_string(to_start) + ", A = " + std::to_string(accept) + ")");
            if (e.reached[j]) {
                h = std::max(h, pred_taken + 1);
            } else {
                // T5: all_predicted high from just after P; sampled at P + 1.
                if (beats[j].size() > 1 && beats[j][1]->valid_edge != pred_taken + 2)
                    fail(rj + "first request after the barrier first sampled valid at edge " +
                         std::to_string(beats[j][1]->valid_edge) + ", want " + std::to_string(pred_taken + 2) +
                         " (valid from just after P + 1, P = " + std::to_string(pred_taken) + ")");
                uint64_t last = 0;
                for (const eq::BeatRecord* b : beats[j]) last = std::max(last, b->result_edge);
                h = std::max(h, last);
            }
        }
        if (first_cmd_valid != h + 1)
            fail(at + "commands first sampled valid at edge " + std::to_string(first_cmd_valid) + ", want " +
                 std::to_string(h + 1) + " (valid from just after the last cmd_valid edge " + std::to_string(h) + ")");
        for (uint64_t c : per_channel) stats_.beats += c;
        for (std::size_t j = 0; j < n; ++j)
            for (unsigned f = 0; f < 5; ++f) stats_.flags[f] += (e.commands[j * kCommandBytes + 8] >> f) & 1u;
        stats_.robots += n;
        stats_.pred_overflow_steps += e.tuser > 0;
        last_accept_ = accept;
        last_cmd_edge_ = cmd_edge;
        last_first_cmd_valid_ = first_cmd_valid;
        return ok();
    }

    uint64_t last_accept() const { return last_accept_; }
    uint64_t last_cmd_edge() const { return last_cmd_edge_; }
    uint64_t last_first_cmd_valid() const { return last_first_cmd_valid_; }
    // The beats robot j sent on channel c in the last step.
    const std::vector<eq::BeatRecord>& log(std::size_t j, std::size_t c) const { return (*units_[j])[c].log(); }

  private:
    void junk_step() {
        for (std::size_t i = 0; i < kNmax * kStateBytes; i += 8) {
            const uint64_t r = rng_();
            for (std::size_t k = 0; k < 8 && i + k < kNmax * kStateBytes; ++k)
                set_sig_byte(m_->s_axis_step_tdata, i + k, static_cast<uint8_t>(r >> (8 * k)));
        }
        m_->s_axis_step_tuser = static_cast<uint16_t>(rng_());
        m_->s_axis_step_tlast = static_cast<uint8_t>(rng_() & 1);
    }

    void drive_idle_inputs() {
        m_->s_axis_step_tvalid = 0;
        m_->m_axis_commands_tready = 0;
        junk_step();
        m_->m_axis_um_tready = 0;
        m_->s_axis_um_tvalid = 0;
        m_->m_axis_cd_tready = 0;
        m_->s_axis_cd_tvalid = 0;
        m_->m_axis_vs_tready = 0;
        m_->s_axis_vs_tvalid = 0;
        m_->m_axis_translate_tready = 0;
        m_->s_axis_translate_tvalid = 0;
        m_->m_axis_rotate_tready = 0;
        m_->s_axis_rotate_tvalid = 0;
    }

    // No request TVALID from a robot that does not exist in this step (slots
    // >= n_exist) or outside a step.
    template <class Here>
    void check_request_valids(const Here& here, std::size_t n_exist) {
        const M& m = *m_;
        const uint64_t v = uint64_t{m.m_axis_um_tvalid} | m.m_axis_cd_tvalid | m.m_axis_vs_tvalid |
                           m.m_axis_translate_tvalid | m.m_axis_rotate_tvalid;
        const uint64_t allowed = in_flight_ ? (n_exist >= 64 ? ~0ull : (1ull << n_exist) - 1) : 0;
        if ((v & ~allowed) != 0)
            fail(here() + "request TVALID " + hex(v) + " from robots outside the step (allowed " + hex(allowed) + ")");
    }

    static std::string describe_commands(const Bytes& rtl, const Bytes& want, std::size_t n) {
        std::string s;
        for (std::size_t j = 0; j < kNmax; ++j) {
            const Bytes a(rtl.begin() + static_cast<long>(j * kCommandBytes),
                          rtl.begin() + static_cast<long>((j + 1) * kCommandBytes));
            const Bytes b(want.begin() + static_cast<long>(j * kCommandBytes),
                          want.begin() + static_cast<long>((j + 1) * kCommandBytes));
            if (a == b) continue;
            const auto ca = mrca::system::unpack_commands(a.data(), a.size())[0];
            const auto cb = mrca::system::unpack_commands(b.data(), b.size())[0];
            char buf[300];
            std::snprintf(buf, sizeof buf,
                          "\n  robot %zu%s: rtl v=(%d,%d) it=%u fs=%u flags=%02x, golden v=(%d,%d) it=%u fs=%u "
                          "flags=%02x",
                          j, j >= n ? " (does not exist)" : "", ca.vx.raw(), ca.vy.raw(), ca.iterations,
                          ca.free_steps, a[8], cb.vx.raw(), cb.vy.raw(), cb.iterations, cb.free_steps, b[8]);
            s += buf;
        }
        return s;
    }

    uint64_t last_accept_ = 0, last_cmd_edge_ = 0, last_first_cmd_valid_ = 0;
    StepStats stats_;
};

// Each model's parameters: the policy's defaults; rvo_nbr also selects the
// 4 nearest robots within 2 m (rtl/variants.cmake).
template <class M>
struct ModelParams {
    static golden::ControllerParams get(Policy policy) { return golden::default_params(policy); }
    static constexpr bool kSelects = false;
    static constexpr unsigned kLanes = 1;
    static constexpr unsigned kGridBits = 0;
    static constexpr unsigned kTargetCheckers = 0;
};
template <>
struct ModelParams<Vscheduler_rvo_nbr> {
    static golden::ControllerParams get(Policy policy) {
        golden::ControllerParams p = golden::default_params(policy);
        p.nbr.max_neighbours = 4;
        p.nbr.limit_radius = true;
        p.nbr.radius = mrca::fixed::Q5_11::from_raw(4096);
        return p;
    }
    static constexpr bool kSelects = true;
    static constexpr unsigned kLanes = 1;
    static constexpr unsigned kGridBits = 0;
    static constexpr unsigned kTargetCheckers = 0;
};
// rvo_nbr_l3: the same selection through a block of 3 distance lanes.
template <>
struct ModelParams<Vscheduler_rvo_nbr_l3> : ModelParams<Vscheduler_rvo_nbr> {
    static constexpr unsigned kLanes = 3;
};
// rvo_nbr_g4: the same selection through the spatial grid (16 x 16 cells).
template <>
struct ModelParams<Vscheduler_rvo_nbr_g4> : ModelParams<Vscheduler_rvo_nbr> {
    static constexpr unsigned kGridBits = 4;
};
// rvo_tc3: three target checkers shared by the 8 robots.
template <>
struct ModelParams<Vscheduler_rvo_tc3> : ModelParams<Vscheduler_rvo> {
    static constexpr unsigned kTargetCheckers = 3;
};
// The edges the neighbour-selection packet or shared target checkers add
// before the controllers start: A + n^2 + n + 4 instead of A + 2 with one
// lane, A + 2 + ceil(n / K) with K checkers (docs/rtl_scheduler.md).
template <class M>
uint64_t extra_start_edges(const std::vector<RobotState>& robots, Policy policy) {
    return start_edges(robots, ModelParams<M>::get(policy), ModelParams<M>::kLanes, ModelParams<M>::kGridBits,
                       ModelParams<M>::kTargetCheckers) - 2;
}

template <class M>
void report(const Bench<M>& b, const char* label) {
    for (const std::string& f : b.failures()) ADD_FAILURE() << f;
    const StepStats& s = b.stats();
    auto u = [](uint64_t v) { return static_cast<unsigned long long>(v); };
    std::printf("  %s: %llu steps, %llu cycles, %llu unit beats; of %llu commands: %llu reached, %llu avoided, "
                "%llu fallback, %llu biased, %llu overflow; %llu steps with an overflowed prediction\n",
                label, u(s.steps), u(s.cycles), u(s.beats), u(s.robots), u(s.flags[0]), u(s.flags[1]),
                u(s.flags[2]), u(s.flags[3]), u(s.flags[4]), u(s.pred_overflow_steps));
}

// Whole-step equivalence: `count` random steps of n robots, back to back in
// one simulation, the traffic profile cycling per step (fixed latencies,
// random latencies, random latencies and back-pressure).
template <class M>
void run_random(Policy policy, std::size_t n, uint64_t count, uint64_t seed) {
    seed = seed_or(seed);
    const std::string name = std::string(policy_name(policy)) + " N=" + std::to_string(n) + " seed " + hex(seed);
    Bench<M> b(policy_name(policy), ModelParams<M>::get(policy), seed);
    const Traffic* profiles[] = {&kFixed, &kRandomLatency, &kBackPressure};
    for (uint64_t k = 0; k < count && b.ok(); ++k) {
        const Traffic& t = *profiles[k % 3];
        b.set_traffic(t, mix(seed + k));
        b.step(step_states(seed, k, n), name + " step " + std::to_string(k) + " (" + t.name + ")");
    }
    report(b, name.c_str());
}

constexpr uint64_t kSteps = 1000;

#define SCH_POLICY_TESTS(Suite, Model, policy, seed)                                                       \
    TEST(Suite, RandomN2) { run_random<Model>(policy, 2, kSteps, (seed) + 2); }                            \
    TEST(Suite, RandomN3) { run_random<Model>(policy, 3, kSteps, (seed) + 3); }                            \
    TEST(Suite, RandomN8) { run_random<Model>(policy, 8, kSteps, (seed) + 8); }                            \
    TEST(Suite, RandomN1) { run_random<Model>(policy, 1, 200, (seed) + 1); }                               \
    TEST(Suite, MixedN) { mixed_n<Model>(policy, (seed) + 9); }                                            \
    TEST(Suite, FixedTiming) { fixed_timing<Model>(policy, (seed) + 10); }                                 \
    TEST(Suite, ResetMidStep) { reset_mid_step<Model>(policy, (seed) + 11); }                              \
    TEST(Suite, RefusedSteps) { refused_steps<Model>(policy, (seed) + 12); }

// Steps of every n in 1..NMax in random order in one simulation: the slots
// of a smaller step keep the stale flags of a larger one, which must not count.
template <class M>
void mixed_n(Policy policy, uint64_t seed) {
    seed = seed_or(seed);
    const std::string name = std::string(policy_name(policy)) + " mixed N seed " + hex(seed);
    Bench<M> b(policy_name(policy), ModelParams<M>::get(policy), seed);
    std::mt19937_64 r(seed);
    const Traffic* profiles[] = {&kFixed, &kRandomLatency, &kBackPressure};
    for (uint64_t k = 0; k < 300 && b.ok(); ++k) {
        const std::size_t n = 1 + r() % kNmax;
        b.set_traffic(*profiles[k % 3], mix(seed + k));
        b.step(step_states(seed, k, n), name + " step " + std::to_string(k) + " N=" + std::to_string(n));
    }
    report(b, name.c_str());
}

// Fixed latencies L (every unit), no back-pressure: the absolute cycle counts
// of docs/rtl_scheduler.md for steps whose path is known, and back-to-back
// steps (the next accepted at the edge after the commands handshake).
template <class M>
void fixed_timing(Policy policy, uint64_t seed) {
    seed = seed_or(seed);
    const unsigned L = 5;
    const Traffic t{"fixed L = 5", {{L, L, 1.0}, {L, L, 1.0}, {L, L, 1.0}, {L, L, 1.0}, {L, L, 1.0}}, 1.0, 0, false};
    Bench<M> b(policy_name(policy), ModelParams<M>::get(policy), seed);
    b.set_traffic(t, seed);
    using mrca::fixed::Q5_11;
    auto at_target = [](std::size_t n) {
        std::vector<RobotState> s(n);
        for (std::size_t j = 0; j < n; ++j) {
            s[j].x = s[j].tx = Q5_11::from_raw(static_cast<int16_t>(4096 * j - 8192));
            s[j].y = s[j].ty = Q5_11::from_raw(static_cast<int16_t>(-2048 * j));
            s[j].vx = Q5_11::from_raw(300);
            s[j].free_steps = static_cast<uint16_t>(j);
        }
        return s;
    };
    const std::string p = policy_name(policy);
    for (std::size_t n : {std::size_t{1}, kNmax, std::size_t{3}}) {
        // Every robot at its target: prediction (handshake A + 3, result
        // taken A + 4 + L = P), barrier sampled at P + 1, cmd_valid from just
        // after it: commands first sampled valid at A + 6 + L.
        b.step(at_target(n), p + " all at target N=" + std::to_string(n));
        EXPECT_EQ(b.last_first_cmd_valid(), b.last_accept() + 6 + L + extra_start_edges<M>(at_target(n), policy))
            << p << " all at target N=" << n;
        const uint64_t prev = b.last_cmd_edge();
        b.step(at_target(n), p + " all at target again N=" + std::to_string(n));
        EXPECT_EQ(b.last_accept(), prev + 1) << p << ": back-to-back step not accepted at the next edge";
    }
    // One robot away from its target, alone: rvo: prediction, translate,
    // rotate (no other robot: no right-hand-rule batch), candidate UM, commit:
    // each request one edge after the result before it, each result L + 1
    // after its request, so first valid at A + 6 + L + 3 (L + 2).
    // Thesis (free_steps < K): prediction, candidate UM: A + 6 + L + (L + 2).
    std::vector<RobotState> one(1);
    one[0].tx = Q5_11::from_raw(1000);
    one[0].ty = Q5_11::from_raw(-700);
    one[0].vx = Q5_11::from_raw(100);
    b.step(one, p + " one robot");
    const uint64_t want =
        b.last_accept() + 6 + L + (policy == Policy::rvo ? 3 : 1) * (L + 2) + extra_start_edges<M>(one, policy);
    EXPECT_EQ(b.last_first_cmd_valid(), want) << p << " one robot";
    // Random steps at fixed latency, back to back.
    for (uint64_t k = 0; k < 100 && b.ok(); ++k) {
        const uint64_t prev = b.last_cmd_edge();
        b.step(step_states(seed, k, kNmax), p + " fixed-latency step " + std::to_string(k));
        EXPECT_EQ(b.last_accept(), prev + 1) << p << " step " << k << ": not back to back";
    }
    report(b, (p + " fixed timing").c_str());
}

// aresetn pulled at a random cycle of a step (including the target checker's
// cycles and the offer itself); the next steps must be exact again.
template <class M>
void reset_mid_step(Policy policy, uint64_t seed) {
    seed = seed_or(seed);
    const std::string name = std::string(policy_name(policy)) + " reset seed " + hex(seed);
    Bench<M> b(policy_name(policy), ModelParams<M>::get(policy), seed);
    std::mt19937_64 r(seed);
    const Traffic* profiles[] = {&kFixed, &kRandomLatency, &kBackPressure};
    for (uint64_t k = 0; k < 120 && b.ok(); ++k) {
        const std::size_t n = 1 + r() % kNmax;
        b.set_traffic(*profiles[k % 3], mix(seed + k));
        const auto s = step_states(seed, k, n);
        const std::string what = name + " step " + std::to_string(k) + " N=" + std::to_string(n);
        if (k % 2 == 0) {
            const long abort_after = (k % 8 == 0) ? static_cast<long>(r() % 4) : static_cast<long>(r() % 300);
            b.step(s, what + " (reset after " + std::to_string(abort_after) + " cycles)", -1, abort_after);
        } else {
            b.step(s, what);
        }
    }
    report(b, name.c_str());
}

// n_robots 0 or > NMax: accepted, no controller starts, the commands beat is
// valid from just after the accepting edge with zero TDATA and TUSER 0xFFFF;
// normal steps before and after are exact.
template <class M>
void refused_steps(Policy policy, uint64_t seed) {
    seed = seed_or(seed);
    const std::string name = std::string(policy_name(policy)) + " refused seed " + hex(seed);
    Bench<M> b(policy_name(policy), ModelParams<M>::get(policy), seed);
    const Traffic* profiles[] = {&kFixed, &kBackPressure};
    const long bad[] = {0, static_cast<long>(kNmax) + 1, 255, 256, 0x8000, 0xFFFF};
    for (uint64_t k = 0; k < 24 && b.ok(); ++k) {
        b.set_traffic(*profiles[k % 2], mix(seed + k));
        const std::size_t n = 1 + k % kNmax;
        const auto s = step_states(seed, k, n);
        b.step(s, name + " step " + std::to_string(k) + " N=" + std::to_string(n));
        const long t = bad[k % 6];
        b.step(s, name + " refused step " + std::to_string(k) + " n_robots=" + std::to_string(t), t);
    }
    report(b, name.c_str());
}

SCH_POLICY_TESTS(Rvo, Vscheduler_rvo, Policy::rvo, 0x5c4ed00)
SCH_POLICY_TESTS(Thesis, Vscheduler_thesis, Policy::thesis, 0x7e5155c0)
SCH_POLICY_TESTS(RvoNeighbours, Vscheduler_rvo_nbr, Policy::rvo, 0x4eb5e1ec)
SCH_POLICY_TESTS(RvoNeighboursThreeLanes, Vscheduler_rvo_nbr_l3, Policy::rvo, 0x4eb5e13c)
SCH_POLICY_TESTS(RvoNeighboursGrid, Vscheduler_rvo_nbr_g4, Policy::rvo, 0x4eb5e16c)
SCH_POLICY_TESTS(RvoSharedTargetCheckers, Vscheduler_rvo_tc3, Policy::rvo, 0x7c3c4ec3)

}  // namespace
