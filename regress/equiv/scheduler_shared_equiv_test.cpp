// RTL scheduler with shared controllers and a state memory
// (rtl/src/scheduler_shared.v: C robot_controller instances, Shared = 1)
// against golden::accelerator_step, whole steps at the pins. The bench streams
// the step (one beat per robot, random gaps), plays every controller's five
// unit channels with the golden responders of unit_responders.hpp (random
// latencies and back-pressure in some profiles) and takes the commands
// stream. Per step it checks:
//   - the commands: one beat per robot in robot order, each equal to the
//     golden command bit for bit, TUSER the number of overflowed
//     predictions, TLAST on the last beat only;
//   - every controller's request beats (all five channels, in handshake
//     order) equal the golden calls of its robots c, c + C, ...: their
//     predictions as one batch (TUSER each robot), then each robot's
//     controller calls in turn (TUSER the robot), TDATA byte for byte; the
//     beats per channel type equal the golden step counters;
//   - docs/rtl_scheduler_shared.md timing, with R = ReadCycles: step TREADY
//     high exactly while idle; each controller's prediction batch valid from
//     just after A + 2 + R (A = the edge of the last step beat); after the
//     barrier (P + 1, P = the edge that took the last prediction) each robot
//     is decided R edges after the previous one's command (the barrier for
//     the first): its first request valid from just after that edge, a
//     reached robot's command at it; each CD batch's first beat valid from
//     just after the edge of the result before it + R; the first commands
//     beat valid from just after H, the edge of the last command;
//   - no request from a controller without robots, none outside a step.
// Failures name the model, N, the seed and the step; MRCA_EQUIV_SEED=<seed>
// replays another seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "Vscheduler_shared_n16c1r2.h"
#include "Vscheduler_shared_n16c16.h"
#include "Vscheduler_shared_n16c4.h"
#include "Vscheduler_shared_n16c4_mw.h"
#include "Vscheduler_shared_n16c4_nbr.h"
#include "Vscheduler_shared_n16c4_nf.h"
#include "Vscheduler_shared_n256c16.h"
#include "Vscheduler_shared_n256c16_nbr_l8.h"
#include "Vscheduler_shared_n256c16_nbr_l8_nf.h"
#include "Vscheduler_shared_n9c3_nbr_g2.h"
#include "Vscheduler_shared_thesis_n9c3.h"
#include "rtl/bridge/axis_monitor.hpp"
#include "step_bench.hpp"
#include "unit_responders.hpp"

namespace {

using namespace mrca::equiv::step_bench;  // its aliases: golden, axis, eq, Bytes, Policy, RobotState

constexpr std::size_t kStateBytes = mrca::system::kStateBytes;
constexpr std::size_t kCommandBytes = mrca::system::kCommandBytes;
constexpr uint64_t kStepWatchdog = 4000000;  // cycles; a step longer than this is a hang

// Each model's shape (rtl/variants.cmake): robots, controllers, read
// cycles, policy, and neighbour selection (k nearest within 2 m, 0: none;
// its distance lanes and grid bits).
template <class M>
struct Shape;
#define SHARED_SHAPE(M, n, c, r, pol, k, lanes, grid, next_free)                                           \
    template <>                                                                                            \
    struct Shape<M> {                                                                                      \
        static constexpr std::size_t kNmax = n, kControllers = c;                                          \
        static constexpr unsigned kRead = r, kNeighbours = k, kLanes = lanes, kGridBits = grid;            \
        static constexpr Policy kPolicy = pol;                                                             \
        static constexpr bool kNextFree = next_free;                                                       \
    };
SHARED_SHAPE(Vscheduler_shared_n16c4, 16, 4, 1, Policy::rvo, 0, 1, 0, false)
SHARED_SHAPE(Vscheduler_shared_n16c16, 16, 16, 1, Policy::rvo, 0, 1, 0, false)
SHARED_SHAPE(Vscheduler_shared_n16c1r2, 16, 1, 2, Policy::rvo, 0, 1, 0, false)
SHARED_SHAPE(Vscheduler_shared_thesis_n9c3, 9, 3, 1, Policy::thesis, 0, 1, 0, false)
SHARED_SHAPE(Vscheduler_shared_n256c16, 256, 16, 1, Policy::rvo, 0, 1, 0, false)
SHARED_SHAPE(Vscheduler_shared_n16c4_nbr, 16, 4, 1, Policy::rvo, 4, 1, 0, false)
SHARED_SHAPE(Vscheduler_shared_n9c3_nbr_g2, 9, 3, 1, Policy::rvo, 4, 1, 2, false)
SHARED_SHAPE(Vscheduler_shared_n256c16_nbr_l8, 256, 16, 1, Policy::rvo, 8, 8, 0, false)
SHARED_SHAPE(Vscheduler_shared_n16c4_nf, 16, 4, 1, Policy::rvo, 0, 1, 0, true)
SHARED_SHAPE(Vscheduler_shared_n256c16_nbr_l8_nf, 256, 16, 1, Policy::rvo, 8, 8, 0, true)
SHARED_SHAPE(Vscheduler_shared_n16c4_mw, 16, 4, 1, Policy::rvo, 0, 1, 0, false)
#undef SHARED_SHAPE
// Models built with MakeWay = 1 (golden make_way.enabled at its defaults).
template <class M>
struct MakeWayOn {
    static constexpr bool value = false;
};
template <>
struct MakeWayOn<Vscheduler_shared_n16c4_mw> {
    static constexpr bool value = true;
};

template <class M>
golden::ControllerParams shape_params() {
    golden::ControllerParams p = golden::default_params(Shape<M>::kPolicy);
    if (Shape<M>::kNeighbours != 0) {
        p.nbr.max_neighbours = Shape<M>::kNeighbours;
        p.nbr.limit_radius = true;
        p.nbr.radius = mrca::fixed::Q5_11::from_raw(4096);
    }
    p.make_way.enabled = MakeWayOn<M>::value;
    return p;
}


template <class M>
class Bench : public SlotBench<M, Bench<M>> {
    using Base = SlotBench<M, Bench<M>>;
    friend Base;  // drive_idle_inputs
    using Base::cmd_monitor_, Base::edge_, Base::in_flight_, Base::m_, Base::p_, Base::rng_, Base::traffic_,
        Base::units_, Base::fail, Base::u01, Base::drive_units, Base::sample_units;

  public:
    static constexpr std::size_t kC = Shape<M>::kControllers;
    static constexpr std::size_t kNmax = Shape<M>::kNmax;
    static constexpr unsigned kR = Shape<M>::kRead;
    using Base::ok, Base::reset;

    Bench(const char* name, uint64_t seed)
        : Base(name, shape_params<M>(), seed, 0x5a4ed, kC, "controller", true, &kFixed) {
        reset(4);
    }

    uint64_t steps() const { return steps_; }
    uint64_t cycles() const { return cycles_; }
    uint64_t beats() const { return beats_; }
    uint64_t last_latency() const { return last_latency_; }

    // One step: stream its beats (tuser = n_robots on every beat; beats =
    // how many to send, robots.size() unless a refused step is wanted), run
    // it to the last commands handshake, check everything. abort_after:
    // pull aresetn that many cycles after the first offer (not checked).
    bool step(const std::vector<RobotState>& robots, const std::string& what, long tuser = -1, long beats = -1,
              long abort_after = -1) {
        const std::size_t n = robots.size();
        const uint16_t n_sent = static_cast<uint16_t>(tuser < 0 ? static_cast<long>(n) : tuser);
        const std::size_t n_beats = beats < 0 ? n : static_cast<std::size_t>(beats);
        const bool refused = n_sent == 0 || n_sent > kNmax || n_beats != n_sent;
        const std::string at = what + ": ";
        const Bytes packed = mrca::system::pack_states(robots);

        Expected e;
        if (!refused) {
            e = expect(robots, p_);
            for (const std::string& s : e.problems) fail(at + "golden recording disagrees with accelerator_step: " + s);
        }
        for (auto& u : units_) u->clear_logs();

        const uint64_t start = edge_;
        std::size_t sent = 0;
        uint64_t accept = 0, first_cmd_valid = 0, h_cmd = 0;
        std::vector<Bytes> cmds;
        std::vector<uint16_t> users;
        std::vector<bool> lasts;
        bool done = false;
        unsigned gap = next_gap();
        while (!done) {
            if (edge_ - start > kStepWatchdog) {
                fail(at + "no last commands beat within " + std::to_string(kStepWatchdog) + " cycles");
                return false;
            }
            if (abort_after >= 0 && edge_ - start >= static_cast<uint64_t>(abort_after)) {
                reset(1 + static_cast<unsigned>(rng_() % 3));
                return ok();
            }
            // Low phase: every input of this cycle.
            const bool offering = sent < n_beats && gap == 0;
            m_->s_axis_step_tvalid = offering;
            if (offering) {
                Bytes beat(kStateBytes);
                for (uint8_t& b : beat) b = static_cast<uint8_t>(rng_());  // beats past n: junk
                if (sent < n) std::copy(packed.begin() + static_cast<long>(sent * kStateBytes),
                                        packed.begin() + static_cast<long>((sent + 1) * kStateBytes), beat.begin());
                eq::put_bytes(m_->s_axis_step_tdata, beat.data(), beat.size());
                m_->s_axis_step_tuser = n_sent;
                m_->s_axis_step_tlast = sent + 1 == n_beats;
            } else {
                junk_step();
            }
            const bool cmd_ready = traffic_->cmd_ready >= 1.0 || u01() < traffic_->cmd_ready;
            m_->m_axis_commands_tready = cmd_ready;
            drive_units();
            m_->aclk = 0;
            m_->eval();

            const uint64_t next = edge_ + 1;
            auto here = [&]() { return at + "edge " + std::to_string(next) + ": "; };
            const bool idle = !in_flight_;
            if (static_cast<bool>(m_->s_axis_step_tready) != idle)
                fail(here() + "s_axis_step_tready " + std::to_string(m_->s_axis_step_tready) +
                     (idle ? " while idle" : " during a step"));
            const bool cv = m_->m_axis_commands_tvalid;
            const Bytes cd = eq::get_bytes(m_->m_axis_commands_tdata, kCommandBytes);
            const uint16_t cu = m_->m_axis_commands_tuser;
            const bool cl = m_->m_axis_commands_tlast;
            cmd_monitor_->sample(next, cv, cmd_ready, cd.data(), cd.size(), cu, cl);
            if (cv && !in_flight_) fail(here() + "m_axis_commands_tvalid while idle");
            if (cv && first_cmd_valid == 0) first_cmd_valid = next;
            check_request_valids(here, in_flight_ && !refused && cmds.empty() && !cv ? n : 0);
            const bool step_hs = offering && m_->s_axis_step_tready;
            const bool cmd_hs = cv && cmd_ready && in_flight_;
            sample_units(next);

            m_->aclk = 1;
            m_->eval();
            edge_ = next;
            ++cycles_;
            if (gap > 0) --gap;
            if (step_hs) {
                ++sent;
                gap = next_gap();
                if (sent == n_beats) {
                    in_flight_ = true;
                    accept = edge_;
                }
            }
            if (cmd_hs) {
                cmds.push_back(cd);
                users.push_back(cu);
                lasts.push_back(cl);
                if (cl) {
                    in_flight_ = false;
                    done = true;
                    h_cmd = edge_;
                }
            }
            if (!ok()) return false;
        }
        ++steps_;
        for (const std::string& v : cmd_monitor_->violations()) fail(at + v);

        if (refused) {
            if (cmds.size() != 1 || cmds[0] != Bytes(kCommandBytes, 0) || users[0] != 0xFFFF)
                fail(at + "refused step: want one all-zero commands beat with TUSER 0xFFFF, got " +
                     std::to_string(cmds.size()) + " beats, TUSER " + std::to_string(users.empty() ? 0 : users[0]));
            if (first_cmd_valid != accept + 1)
                fail(at + "refused step: commands valid at edge " + std::to_string(first_cmd_valid) + ", want " +
                     std::to_string(accept + 1));
            last_cmd_edge_ = h_cmd;
            return ok();
        }

        // The commands stream.
        if (cmds.size() != n) fail(at + std::to_string(cmds.size()) + " commands beats for " + std::to_string(n) + " robots");
        for (std::size_t j = 0; j < std::min(n, cmds.size()); ++j) {
            const Bytes want(e.commands.begin() + static_cast<long>(j * kCommandBytes),
                             e.commands.begin() + static_cast<long>((j + 1) * kCommandBytes));
            if (cmds[j] != want)
                fail(at + "robot " + std::to_string(j) + " command rtl " + hex_bytes(cmds[j]) + ", golden " +
                     hex_bytes(want));
            if (users[j] != e.tuser)
                fail(at + "commands beat " + std::to_string(j) + " TUSER " + std::to_string(users[j]) + ", golden " +
                     std::to_string(e.tuser));
            if (lasts[j] != (j + 1 == n)) fail(at + "commands beat " + std::to_string(j) + " TLAST " + std::to_string(lasts[j]));
        }

        // Each controller's request stream against its robots' golden calls.
        uint64_t per_channel[eq::kChannels] = {};
        uint64_t pred_taken = 0;  // P
        struct Beat {
            const eq::BeatRecord* b;
            std::size_t channel, robot;
        };
        std::vector<std::vector<Beat>> seq(kC);
        std::vector<unsigned> ran(n, 0);  // next_free: the controllers that ran each robot
        for (std::size_t c = 0; c < kC; ++c) {
            std::vector<std::pair<const eq::BeatRecord*, std::size_t>> all;
            for (std::size_t ch = 0; ch < eq::kChannels; ++ch) {
                for (const eq::BeatRecord& b : (*units_[c])[ch].log()) all.push_back({&b, ch});
                per_channel[ch] += (*units_[c])[ch].log().size();
            }
            std::stable_sort(all.begin(), all.end(),
                             [](const auto& a, const auto& b) { return a.first->accept_edge < b.first->accept_edge; });
            const std::string rc = at + "controller " + std::to_string(c) + ": ";
            // The golden order: the predictions, then each robot's calls:
            // robots c, c + C, ... or (next_free) the robots whose requests
            // this controller sent, in the order they came.
            std::vector<std::pair<const Op*, std::size_t>> want;
            std::vector<std::size_t> mine;
            for (std::size_t r = c; r < n; r += kC) want.push_back({&e.ops[r][0], r});
            if (!Shape<M>::kNextFree) {
                for (std::size_t r = c; r < n; r += kC) mine.push_back(r);
            } else {
                for (std::size_t k = want.size(); k < all.size(); ++k) {
                    const std::size_t r = all[k].first->user;
                    if (mine.empty() || mine.back() != r) mine.push_back(r);
                }
                for (std::size_t r : mine) {
                    if (r >= n || ran[r]++ != 0) fail(rc + "robot " + std::to_string(r) + " run twice, or does not exist");
                    if (r < n && e.ops[r].size() == 1) fail(rc + "robot " + std::to_string(r) + " at its target sent requests");
                }
            }
            for (std::size_t r : mine)
                if (r < n)
                    for (std::size_t k = 1; k < e.ops[r].size(); ++k) want.push_back({&e.ops[r][k], r});
            for (std::size_t k = 0; k < std::max(want.size(), all.size()); ++k) {
                if (k >= all.size()) {
                    fail(rc + "request " + std::to_string(k) + " (robot " + std::to_string(want[k].second) + " " +
                         eq::channel_name(want[k].first->channel) + ") never sent");
                    break;
                }
                if (k >= want.size()) {
                    fail(rc + "extra request " + std::to_string(k) + " on " + eq::channel_name(all[k].second));
                    break;
                }
                const Op& o = *want[k].first;
                if (all[k].second != o.channel || all[k].first->request != o.request) {
                    fail(rc + "request " + std::to_string(k) + " (robot " + std::to_string(want[k].second) + "): rtl " +
                         eq::channel_name(all[k].second) + " " + hex_bytes(all[k].first->request) + ", golden " +
                         eq::channel_name(o.channel) + " " + hex_bytes(o.request));
                    break;
                }
                if (all[k].first->user != want[k].second)
                    fail(rc + "request " + std::to_string(k) + " TUSER " + std::to_string(all[k].first->user) +
                         ", robot " + std::to_string(want[k].second));
                seq[c].push_back({all[k].first, all[k].second, want[k].second});
            }
            for (std::size_t ch = 0; ch < eq::kChannels; ++ch)
                for (const std::string& v : (*units_[c])[ch].monitor().violations()) fail(rc + v);
        }
        if (Shape<M>::kNextFree)
            for (std::size_t r = 0; r < n; ++r)
                if (ran[r] == 0 && e.ops[r].size() > 1) fail(at + "robot " + std::to_string(r) + " never ran");
        for (std::size_t ch = 0; ch < eq::kChannels; ++ch)
            if (per_channel[ch] != e.per_channel[ch])
                fail(at + eq::channel_name(ch) + " beats " + std::to_string(per_channel[ch]) + ", golden " +
                     std::to_string(e.per_channel[ch]));
        if (!ok()) return false;

        // Timing. The controllers start at A + 2, or at the edge that takes the
        // last neighbour list (the block's packet, docs/rtl_neighbour_select.md).
        const uint64_t to_start =
            Shape<M>::kNeighbours == 0 ? 2 : nbr_packet_edges(robots, p_, Shape<M>::kLanes, Shape<M>::kGridBits);
        for (std::size_t c = 0; c < std::min(kC, n); ++c)
            for (std::size_t r = c; r < n; r += kC) pred_taken = std::max(pred_taken, seq[c][(r - c) / kC].b->result_edge);
        uint64_t h = 0;
        for (std::size_t c = 0; c < std::min(kC, n); ++c) {
            // next_free: the grants' edges are the TLM's (regress/scenarios/rtl_swap_test.py
            // compares them there); here the prediction batch only.
            if (Shape<M>::kNextFree) {
                if (seq[c][0].b->valid_edge != accept + to_start + kR + 1)
                    fail(at + "controller " + std::to_string(c) + ": prediction batch first valid at edge " +
                         std::to_string(seq[c][0].b->valid_edge));
                continue;
            }
            const std::string rc = at + "controller " + std::to_string(c) + ": ";
            if (seq[c][0].b->valid_edge != accept + to_start + kR + 1)
                fail(rc + "prediction batch first valid at edge " + std::to_string(seq[c][0].b->valid_edge) +
                     ", want A + " + std::to_string(to_start) + " + R + 1 = " + std::to_string(accept + to_start + kR + 1));
            std::size_t k = (n - c + kC - 1) / kC;  // past the predictions
            uint64_t t = pred_taken + 1;            // the barrier
            for (std::size_t r = c; r < n; r += kC) {
                const uint64_t decided = t + kR;
                // Make way: a reached robot's calls start with a CD batch,
                // which waits R more (its words are read again).
                const bool makes_calls = !e.reached[r] || (MakeWayOn<M>::value && n > 1);
                if (!makes_calls) {
                    t = decided;
                    continue;
                }
                const std::string rr = rc + "robot " + std::to_string(r) + ": ";
                uint64_t prev_result = 0;
                bool first = true;
                const uint64_t first_valid = decided + (e.reached[r] ? kR : 0) + 1;
                for (; k < seq[c].size() && seq[c][k].robot == r; ++k) {
                    const Beat& b = seq[c][k];
                    if (first && b.b->valid_edge != first_valid)
                        fail(rr + "first request valid at edge " + std::to_string(b.b->valid_edge) + ", want " +
                             std::to_string(first_valid) + " (R after " + std::to_string(t) + ")");
                    const bool batch_start = b.channel == eq::kCd && (first || seq[c][k - 1].channel != eq::kCd);
                    if (batch_start && !first && b.b->valid_edge != prev_result + kR + 1)
                        fail(rr + "CD batch first valid at edge " + std::to_string(b.b->valid_edge) + ", want " +
                             std::to_string(prev_result + kR + 1));
                    prev_result = std::max(prev_result, b.b->result_edge);
                    first = false;
                }
                t = prev_result;
            }
            h = std::max(h, t);
        }
        if (!Shape<M>::kNextFree && first_cmd_valid != h + 1)
            fail(at + "commands first valid at edge " + std::to_string(first_cmd_valid) + ", want " +
                 std::to_string(h + 1) + " (just after the last command's edge)");
        for (uint64_t x : per_channel) beats_ += x;
        last_latency_ = first_cmd_valid - 1 - accept;
        last_cmd_edge_ = h_cmd;
        return ok();
    }

  private:
    unsigned next_gap() {
        return traffic_->max_gap == 0 ? 0 : static_cast<unsigned>(rng_() % (traffic_->max_gap + 1));
    }
    void junk_step() {
        Bytes b(kStateBytes);
        for (uint8_t& x : b) x = static_cast<uint8_t>(rng_());
        eq::put_bytes(m_->s_axis_step_tdata, b.data(), b.size());
        m_->s_axis_step_tuser = static_cast<uint16_t>(rng_());
        m_->s_axis_step_tlast = static_cast<uint8_t>(rng_() & 1);
    }
    void drive_idle_inputs() {
        m_->s_axis_step_tvalid = 0;
        m_->m_axis_commands_tready = 0;
        junk_step();
        M& m = *m_;
#define SHS_IDLE(k, ch) set_all(m.m_axis_##ch##_tready, false); set_all(m.s_axis_##ch##_tvalid, false);
        MRCA_STEP_BENCH_CHANNELS(SHS_IDLE)
#undef SHS_IDLE
    }
    template <class Sig>
    static void set_all(Sig& s, bool v) {
        for (std::size_t c = 0; c < kC; ++c) set_sig_bit(s, c, v);
    }

    // Requests only from controllers that have robots (c < n_exist), only in a step.
    template <class Here>
    void check_request_valids(const Here& here, std::size_t n_exist) {
        M& m = *m_;
        for (std::size_t c = 0; c < kC; ++c) {
            const bool v = sig_bit(m.m_axis_um_tvalid, c) || sig_bit(m.m_axis_cd_tvalid, c) ||
                           sig_bit(m.m_axis_vs_tvalid, c) || sig_bit(m.m_axis_translate_tvalid, c) ||
                           sig_bit(m.m_axis_rotate_tvalid, c);
            if (v && !(in_flight_ && c < n_exist))
                fail(here() + "request TVALID from controller " + std::to_string(c) + " outside its robots' step");
        }
    }

    uint64_t steps_ = 0, cycles_ = 0, beats_ = 0, last_latency_ = 0, last_cmd_edge_ = 0;
};

template <class M>
void report(const Bench<M>& b, const std::string& label) {
    for (const std::string& f : b.failures()) ADD_FAILURE() << f;
    std::printf("  %s: %llu steps, %llu cycles, %llu unit beats\n", label.c_str(),
                static_cast<unsigned long long>(b.steps()), static_cast<unsigned long long>(b.cycles()),
                static_cast<unsigned long long>(b.beats()));
}

const Traffic* const kProfiles[] = {&kFixed, &kRandomLatency, &kBackPressure};

// `count` random steps of n robots back to back, the traffic cycling.
template <class M>
void run_random(std::size_t n, uint64_t count, uint64_t seed) {
    seed = seed_or(seed);
    const std::string name = std::string(policy_name(Shape<M>::kPolicy)) + " C=" +
                             std::to_string(Shape<M>::kControllers) + " N=" + std::to_string(n) + " seed " + hex(seed);
    Bench<M> b(name.c_str(), seed);
    for (uint64_t k = 0; k < count && b.ok(); ++k) {
        const Traffic& t = *kProfiles[k % 3];
        b.set_traffic(t, mix(seed + k));
        b.step(step_states(seed, k, n), name + " step " + std::to_string(k) + " (" + t.name + ")");
    }
    report(b, name);
}

// Step k with make way's work: a third of the robots parked at their
// targets 1.6 m apart, each other one 0.15..0.7 m from one of them heading
// past it (its target 0.1..1.5 m beyond, up to 0.4 m off the line), half of
// those on a detour (free_steps 5..14).
std::vector<RobotState> make_way_states(uint64_t seed, uint64_t k, std::size_t n) {
    std::mt19937_64 r(mix(seed ^ mix(k)));
    std::vector<RobotState> s = mrca::test::random_states(r, n);
    const std::size_t parked = std::max<std::size_t>(1, n / 3);
    for (std::size_t i = 0; i < n; ++i) {
        RobotState& x = s[i];
        if (i < parked) {
            x.x = mrca::test::metres(1.6 * static_cast<double>(i) - 1.6);
            x.y = mrca::test::metres(mrca::test::uniform(r, -0.3, 0.3));
            x.tx = mrca::fixed::Q5_11::from_raw(static_cast<int16_t>(x.x.raw() + int(r() % 101) - 50));
            x.ty = mrca::fixed::Q5_11::from_raw(static_cast<int16_t>(x.y.raw() + int(r() % 101) - 50));
            if (r() % 2) x.vx = x.vy = x.ax = x.ay = mrca::fixed::Q5_11{};
            continue;
        }
        const RobotState& c = s[r() % parked];
        const double a = mrca::test::uniform(r, -3.14159, 3.14159), d = mrca::test::uniform(r, 0.15, 0.7);
        const double ux = -std::cos(a), uy = -std::sin(a);
        const double beyond = mrca::test::uniform(r, 0.1, 1.5), off = mrca::test::uniform(r, -0.4, 0.4);
        x.x = mrca::test::metres(c.x.to_real() - d * ux);
        x.y = mrca::test::metres(c.y.to_real() - d * uy);
        x.tx = mrca::test::metres(c.x.to_real() + beyond * ux - off * uy);
        x.ty = mrca::test::metres(c.y.to_real() + beyond * uy + off * ux);
        x.free_steps = static_cast<uint16_t>(r() % 2 ? 5 + r() % 10 : r() % 5);
    }
    // Shuffled: the parked robots land on every controller.
    std::shuffle(s.begin(), s.end(), r);
    return s;
}

// `count` make-way steps of n robots; a good share of the commands must
// make way (else the test proves nothing).
template <class M>
void run_make_way(std::size_t n, uint64_t count, uint64_t seed) {
    seed = seed_or(seed);
    const std::string name = "rvo make_way C=" + std::to_string(Shape<M>::kControllers) + " N=" + std::to_string(n) +
                             " seed " + hex(seed);
    Bench<M> b(name.c_str(), seed);
    uint64_t made = 0, commands = 0;
    for (uint64_t k = 0; k < count && b.ok(); ++k) {
        const Traffic& t = *kProfiles[k % 3];
        b.set_traffic(t, mix(seed + k));
        const std::vector<RobotState> s = make_way_states(seed, k, n);
        b.step(s, name + " step " + std::to_string(k) + " (" + t.name + ")");
        for (const golden::RobotCommand& c : golden::accelerator_step(s, shape_params<M>()).commands) {
            made += c.made_way;
            ++commands;
        }
    }
    report(b, name);
    std::printf("  %s: %llu of %llu commands made way\n", name.c_str(), static_cast<unsigned long long>(made),
                static_cast<unsigned long long>(commands));
    EXPECT_GT(made, commands / 12) << name << ": " << made << " of " << commands << " commands made way";
}

// Every n in 1..NMax in random order: fewer robots than controllers, and the
// banks' stale words of a larger step, must not count.
template <class M>
void mixed_n(uint64_t seed, uint64_t count) {
    seed = seed_or(seed);
    const std::string name = std::string(policy_name(Shape<M>::kPolicy)) + " mixed N seed " + hex(seed);
    Bench<M> b(name.c_str(), seed);
    std::mt19937_64 r(seed);
    for (uint64_t k = 0; k < count && b.ok(); ++k) {
        const std::size_t n = 1 + r() % Shape<M>::kNmax;
        b.set_traffic(*kProfiles[k % 3], mix(seed + k));
        b.step(step_states(seed, k, n), name + " step " + std::to_string(k) + " N=" + std::to_string(n));
    }
    report(b, name);
}

// Refused steps (n_robots 0 or above NMax, or a beat count other than
// n_robots) between good ones, and aresetn pulled mid-step: the next steps
// are exact again.
template <class M>
void refused_and_reset(uint64_t seed) {
    seed = seed_or(seed);
    const std::string name = std::string(policy_name(Shape<M>::kPolicy)) + " refused/reset seed " + hex(seed);
    Bench<M> b(name.c_str(), seed);
    std::mt19937_64 r(seed);
    const std::size_t nmax = Shape<M>::kNmax;
    for (uint64_t k = 0; k < 30 && b.ok(); ++k) {
        b.set_traffic(*kProfiles[k % 3], mix(seed + k));
        const std::size_t n = 1 + r() % nmax;
        const auto s = step_states(seed, k, n);
        const std::string what = name + " step " + std::to_string(k) + " N=" + std::to_string(n);
        b.step(s, what);
        switch (k % 5) {
            case 0: b.step(s, what + " n_robots 0", 0); break;
            case 1: b.step(s, what + " n_robots NMax + 1", static_cast<long>(nmax + 1)); break;
            case 2: b.step(s, what + " one beat short", -1, static_cast<long>(n) - 1 == 0 ? 2 : static_cast<long>(n) - 1); break;
            case 3: b.step(s, what + " one beat too many", -1, static_cast<long>(n) + 1); break;
            default: b.step(s, what + " reset mid-step", -1, -1, static_cast<long>(r() % 200)); break;
        }
    }
    report(b, name);
}

TEST(SharedRvoC4, RandomN16MatchesGoldenCommandsAndReadTiming) { run_random<Vscheduler_shared_n16c4>(16, 300, 0x5ca4ed01); }
TEST(SharedRvoC4, RandomN5FewerRobotsThanMultipleOfC) { run_random<Vscheduler_shared_n16c4>(5, 300, 0x5ca4ed02); }
TEST(SharedRvoC4, MixedNStaleBanksDoNotCount) { mixed_n<Vscheduler_shared_n16c4>(0x5ca4ed03, 300); }
TEST(SharedRvoC4, RefusedStepsAndResetRecover) { refused_and_reset<Vscheduler_shared_n16c4>(0x5ca4ed04); }
TEST(SharedRvoMakeWayC4, ParkedRobotsStepAsideForDetouringOnesN16) { run_make_way<Vscheduler_shared_n16c4_mw>(16, 300, 0x3a4e3a01); }
TEST(SharedRvoMakeWayC4, ParkedRobotsStepAsideN5FewerRobotsThanMultipleOfC) { run_make_way<Vscheduler_shared_n16c4_mw>(5, 300, 0x3a4e3a02); }
TEST(SharedRvoMakeWayC4, RandomN16MatchesGoldenWithMakeWayOn) { run_random<Vscheduler_shared_n16c4_mw>(16, 200, 0x3a4e3a03); }
TEST(SharedRvoMakeWayC4, MixedN) { mixed_n<Vscheduler_shared_n16c4_mw>(0x3a4e3a04, 200); }
TEST(SharedRvoC16, OneRobotPerControllerRandomN16) { run_random<Vscheduler_shared_n16c16>(16, 300, 0x5ca4ed11); }
TEST(SharedRvoC16, MixedNIdleControllersStaySilent) { mixed_n<Vscheduler_shared_n16c16>(0x5ca4ed12, 200); }
TEST(SharedRvoC1R2, OneControllerTwoCycleReadRandomN16) { run_random<Vscheduler_shared_n16c1r2>(16, 150, 0x5ca4ed21); }
TEST(SharedRvoC1R2, MixedN) { mixed_n<Vscheduler_shared_n16c1r2>(0x5ca4ed22, 150); }
TEST(SharedThesisC3, RandomN9UnevenBanks) { run_random<Vscheduler_shared_thesis_n9c3>(9, 300, 0x7e5c3001); }
TEST(SharedThesisC3, MixedN) { mixed_n<Vscheduler_shared_thesis_n9c3>(0x7e5c3002, 200); }
TEST(SharedThesisC3, RefusedStepsAndResetRecover) { refused_and_reset<Vscheduler_shared_thesis_n9c3>(0x7e5c3003); }
TEST(SharedRvoN256C16, Random256RobotsOnSixteenControllers) { run_random<Vscheduler_shared_n256c16>(256, 6, 0x25616001); }
TEST(SharedRvoNeighboursC4, RandomN16FourNearestWithinTwoMetres) { run_random<Vscheduler_shared_n16c4_nbr>(16, 300, 0x4eb5c401); }
TEST(SharedRvoNeighboursC4, MixedNListsOfEveryLength) { mixed_n<Vscheduler_shared_n16c4_nbr>(0x4eb5c402, 300); }
TEST(SharedRvoNeighboursC4, RefusedStepsAndResetRecover) { refused_and_reset<Vscheduler_shared_n16c4_nbr>(0x4eb5c403); }
TEST(SharedRvoNeighboursGridC3, RandomN9SpatialGrid) { run_random<Vscheduler_shared_n9c3_nbr_g2>(9, 300, 0x4eb5c301); }
TEST(SharedRvoNeighboursGridC3, MixedN) { mixed_n<Vscheduler_shared_n9c3_nbr_g2>(0x4eb5c302, 200); }
TEST(SharedRvoNeighboursN256C16, Random256RobotsEightNearestEightLanes) {
    run_random<Vscheduler_shared_n256c16_nbr_l8>(256, 40, 0x25616801);
}
TEST(SharedRvoNextFreeC4, RandomN16EveryRobotRunOnceByTheControllerItWentTo) {
    run_random<Vscheduler_shared_n16c4_nf>(16, 300, 0x4e7f4001);
}
TEST(SharedRvoNextFreeC4, MixedN) { mixed_n<Vscheduler_shared_n16c4_nf>(0x4e7f4002, 300); }
TEST(SharedRvoNextFreeC4, RefusedStepsAndResetRecover) { refused_and_reset<Vscheduler_shared_n16c4_nf>(0x4e7f4003); }
TEST(SharedRvoNextFreeN256C16, Swarm256SixteenControllersNextFree) {
    run_random<Vscheduler_shared_n256c16_nbr_l8_nf>(256, 20, 0x4e7f2561);
}

}  // namespace
