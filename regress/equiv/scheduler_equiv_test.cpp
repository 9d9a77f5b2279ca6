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
#include "unit_responders.hpp"

namespace {

namespace golden = mrca::golden;
namespace axis = mrca::axis;
namespace eq = mrca::equiv;
using axis::Bytes;
using golden::Policy;
using golden::RobotState;

constexpr std::size_t kNmax = 8;  // the models' NMax
constexpr std::size_t kStateBytes = mrca::system::kStateBytes;
constexpr std::size_t kCommandBytes = mrca::system::kCommandBytes;
constexpr uint64_t kStepWatchdog = 400000;  // cycles; a step longer than this is a hang

// splitmix64.
uint64_t mix(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}
uint64_t seed_or(uint64_t fallback) {
    const char* s = std::getenv("MRCA_EQUIV_SEED");
    return s != nullptr ? std::strtoull(s, nullptr, 0) : fallback;
}
std::string hex(uint64_t v) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(v));
    return buf;
}
std::string hex_bytes(const Bytes& b) { return axis::tdata_hex(b.data(), b.size()); }

// --- bytes and bits of (flattened) Verilated ports -------------------------------
template <class Sig>
uint8_t sig_byte(const Sig& s, std::size_t i) {
    if constexpr (std::is_integral_v<Sig>) return static_cast<uint8_t>(static_cast<uint64_t>(s) >> (8 * i));
    else return static_cast<uint8_t>(s[i / 4] >> (8 * (i % 4)));
}
template <class Sig>
void set_sig_byte(Sig& s, std::size_t i, uint8_t b) {
    if constexpr (std::is_integral_v<Sig>) {
        uint64_t v = static_cast<uint64_t>(s);
        v = (v & ~(uint64_t{0xff} << (8 * i))) | (uint64_t{b} << (8 * i));
        s = static_cast<Sig>(v);
    } else {
        const unsigned sh = 8 * (i % 4);
        s[i / 4] = (s[i / 4] & ~(0xffu << sh)) | (uint32_t{b} << sh);
    }
}
template <class Sig>
void get_slice(const Sig& s, std::size_t off, uint8_t* b, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) b[i] = sig_byte(s, off + i);
}
template <class Sig>
void put_slice(Sig& s, std::size_t off, const uint8_t* b, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) set_sig_byte(s, off + i, b[i]);
}
template <class Sig>
bool sig_bit(const Sig& s, std::size_t j) {
    return (static_cast<uint64_t>(s) >> j) & 1u;
}
template <class Sig>
void set_sig_bit(Sig& s, std::size_t j, bool v) {
    uint64_t x = static_cast<uint64_t>(s);
    x = (x & ~(uint64_t{1} << j)) | (uint64_t{v} << j);
    s = static_cast<Sig>(x);
}

// --- the golden step, recorded per robot -----------------------------------------
struct Op {
    std::size_t channel;  // eq::Channel
    Bytes request;
};

// golden::Datapath that records every call (request TDATA) of one robot and
// answers with the golden functions. CORDIC calls made inside a selector are
// the selector's own (the RTL selector holds its cores): counted, not recorded.
class RecordingDatapath final : public golden::Datapath {
  public:
    RecordingDatapath(const golden::ControllerParams& p, std::vector<Op>& log) : p_(p), cordic_(p.cordic), log_(log) {}

    void update_units(const golden::UpdateUnitIn* in, golden::UpdateUnitOut* out, std::size_t n) override {
        for (std::size_t k = 0; k < n; ++k) {
            log_.push_back({eq::kUm, axis::pack(in[k])});
            out[k] = golden::update_unit(in[k], p_.um);
        }
    }
    void collision_units(const golden::CollisionUnitIn* in, golden::CollisionUnitOut* out, std::size_t n) override {
        for (std::size_t k = 0; k < n; ++k) {
            log_.push_back({eq::kCd, axis::pack(in[k])});
            out[k] = golden::collision_unit(in[k], p_.cd);
        }
    }
    void velocity_selectors(const golden::VelocitySelectorIn* in, golden::VelocitySelectorOut* out,
                            std::size_t n) override {
        for (std::size_t k = 0; k < n; ++k) {
            log_.push_back({eq::kVs, axis::pack(in[k])});
            ++inside_vs_;
            out[k] = golden::velocity_selector(in[k], p_.vs, *this);
            --inside_vs_;
        }
    }
    golden::CordicTranslateOut translate(mrca::fixed::Fix16_14 x, mrca::fixed::Fix16_14 y) override {
        if (inside_vs_ > 0) ++vs_cordic_;
        else log_.push_back({eq::kTranslate, axis::pack(axis::CordicTranslateIn{x, y})});
        return cordic_.translate(x, y);
    }
    golden::CordicRotateOut rotate(mrca::fixed::Fix16_14 x, mrca::fixed::Fix16_14 y,
                                   mrca::fixed::Fix16_13 phase) override {
        if (inside_vs_ > 0) ++vs_cordic_;
        else log_.push_back({eq::kRotate, axis::pack(axis::CordicRotateIn{x, y, phase})});
        return cordic_.rotate(x, y, phase);
    }
    uint64_t vs_cordic() const { return vs_cordic_; }

  private:
    const golden::ControllerParams& p_;
    golden::GoldenCordic cordic_;
    std::vector<Op>& log_;
    int inside_vs_ = 0;
    uint64_t vs_cordic_ = 0;
};

struct Expected {
    std::vector<std::vector<Op>> ops;  // per robot: prediction, then the controller's calls
    std::vector<bool> reached;
    Bytes commands;  // kNmax * kCommandBytes
    uint16_t tuser = 0;
    uint64_t per_channel[eq::kChannels] = {};
    golden::StepCounters counters;  // golden::accelerator_step's
    uint64_t vs_cordic = 0;
    std::vector<std::string> problems;  // the recording disagrees with accelerator_step
};

Expected expect(const std::vector<RobotState>& robots, const golden::ControllerParams& p) {
    Expected e;
    const std::size_t n = robots.size();
    e.ops.resize(n);
    e.reached = golden::check_targets(robots, p);
    const std::vector<golden::UpdateUnitIn> pin = golden::prediction_inputs(robots, e.reached, p);
    std::vector<golden::UpdateUnitOut> predicted(n);
    for (std::size_t i = 0; i < n; ++i) {
        e.ops[i].push_back({eq::kUm, axis::pack(pin[i])});
        predicted[i] = golden::update_unit(pin[i], p.um);
        e.tuser = static_cast<uint16_t>(e.tuser + predicted[i].overflow);
    }
    std::vector<golden::RobotCommand> cmds;
    for (std::size_t i = 0; i < n; ++i) {
        RecordingDatapath dp(p, e.ops[i]);
        cmds.push_back(golden::robot_controller(i, robots, predicted, e.reached, p, dp));
        e.vs_cordic += dp.vs_cordic();
    }
    for (const auto& log : e.ops)
        for (const Op& o : log) ++e.per_channel[o.channel];

    // The reference: the golden step on the golden datapath, its counters.
    const golden::StepResult ref = golden::accelerator_step(robots, p);
    e.counters = ref.counters;
    e.commands = mrca::system::pack_commands(ref.commands);
    if (mrca::system::pack_commands(cmds) != e.commands) e.problems.push_back("recorded commands differ");
    if (e.per_channel[eq::kUm] != ref.counters.um_ops) e.problems.push_back("um_ops");
    if (e.per_channel[eq::kCd] != ref.counters.cd_ops) e.problems.push_back("cd_ops");
    if (e.per_channel[eq::kVs] != ref.counters.vs_ops) e.problems.push_back("vs_ops");
    if (e.per_channel[eq::kTranslate] + e.per_channel[eq::kRotate] + e.vs_cordic != ref.counters.cordic_ops)
        e.problems.push_back("cordic_ops");
    uint64_t ovf = e.tuser;
    for (const golden::RobotCommand& c : ref.commands) ovf += c.overflow;
    if (ovf != ref.counters.overflows) e.problems.push_back("overflows");
    e.commands.resize(kNmax * kCommandBytes, 0);
    return e;
}

// --- traffic ------------------------------------------------------------------------
struct Traffic {
    const char* name;
    eq::ResponderTiming unit[eq::kChannels];  // um cd vs translate rotate
    double cmd_ready;                         // commands TREADY per cycle
    unsigned max_gap;                         // idle cycles before a step is offered: 0..max_gap
    bool junk;                                // random result TDATA while TVALID is low
};
// Fixed: latencies like the RTL units' (pipelined UM 4, CD 6, rvo selector
// 20, CORDIC 18), every TREADY high, steps back to back. The random profiles
// draw each result's latency (0 included) and each cycle's TREADY.
const Traffic kFixed{"fixed latencies", {{4, 4, 1.0}, {6, 6, 1.0}, {20, 20, 1.0}, {18, 18, 1.0}, {18, 18, 1.0}},
                     1.0, 0, false};
const Traffic kRandomLatency{"random latencies",
                             {{0, 12, 1.0}, {0, 12, 1.0}, {0, 40, 1.0}, {0, 25, 1.0}, {0, 25, 1.0}}, 1.0, 3, true};
const Traffic kBackPressure{"random latencies and back-pressure",
                            {{0, 12, 0.6}, {0, 12, 0.5}, {0, 40, 0.6}, {0, 25, 0.6}, {0, 25, 0.6}}, 0.4, 5, true};

struct StepStats {
    uint64_t steps = 0, cycles = 0, beats = 0;
    // Coverage of the golden commands: reached, avoided, fallback, biased,
    // overflow flags; steps with an overflowed prediction.
    uint64_t flags[5] = {}, pred_overflow_steps = 0, robots = 0;
};

// The accepting edge A to the edge that takes the last neighbour list, n
// robots through a block of L distance lanes (docs/rtl_neighbour_select.md:
// G = ceil(n / L) rows of n pairs, the last robot in lane n - 1 - (G - 1) L;
// one lane: n^2 + n + 4).
uint64_t nbr_packet_edges(std::size_t n, unsigned lanes) {
    const uint64_t groups = (n + lanes - 1) / lanes;
    return (n - 1) + 3 + groups * n + (n - 1 - (groups - 1) * lanes) + 2;
}
// The same for a step's robots; with the spatial grid (grid_bits > 0) it
// depends on where they are: (n - 1) + 3 + sum of (1 + c_i) + 2, c_i the
// robots in robot i's 3 x 3 cells (golden::grid_row_pairs).
uint64_t nbr_packet_edges(const std::vector<RobotState>& robots, const golden::ControllerParams& p, unsigned lanes,
                          unsigned grid_bits) {
    const std::size_t n = robots.size();
    if (grid_bits == 0) return nbr_packet_edges(n, lanes);
    std::vector<golden::NeighbourPosition> pos;
    for (const RobotState& r : robots) pos.push_back({r.x, r.y});
    uint64_t walk = 0;
    for (std::size_t c : golden::grid_row_pairs(pos, p.nbr, grid_bits)) walk += 1 + c;
    return (n - 1) + 3 + walk + 2;
}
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
class Bench {
  public:
    Bench(const char* name, const golden::ControllerParams& p, uint64_t seed) : name_(name), p_(p) {
        p_.normalise();
        up_.um = p_.um;
        up_.cd = p_.cd;
        up_.vs = p_.vs;
        up_.cordic = p_.cordic;
        ctx_ = std::make_unique<VerilatedContext>();
        ctx_->randReset(2);  // registers start random: the reset must clear them
        ctx_->randSeed(static_cast<int>(seed & 0x7fffffff));
        m_ = std::make_unique<M>(ctx_.get(), name);
        rng_.seed(mix(seed ^ 0xbe7c));
        new_units();
        reset(4);
    }

    const std::vector<std::string>& failures() const { return failures_; }
    bool ok() const { return failures_.empty(); }
    const StepStats& stats() const { return stats_; }

    void set_traffic(const Traffic& t, uint64_t seed) {
        traffic_ = &t;
        traffic_seed_ = seed;
        for (std::size_t j = 0; j < kNmax; ++j)
            for (std::size_t c = 0; c < eq::kChannels; ++c)
                (*units_[j])[c].configure(t.unit[c], mix(seed ^ mix(j * eq::kChannels + c)));
    }

    // Reset (aresetn low) for `cycles` edges; the units forget what they held.
    void reset(unsigned cycles) {
        m_->aresetn = 0;
        for (unsigned i = 0; i < cycles; ++i) {
            drive_idle_inputs();
            m_->aclk = 0;
            m_->eval();
            m_->aclk = 1;
            m_->eval();
            ++edge_;
        }
        m_->aresetn = 1;
        new_units();
        if (traffic_ != nullptr) set_traffic(*traffic_, mix(traffic_seed_ + edge_));
        in_flight_ = false;
        cmd_monitor_ = std::make_unique<mrca::rtl::AxisMonitor>("m_axis_commands");
    }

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
    void fail(const std::string& s) {
        if (failures_.size() < 12) failures_.push_back(s);
    }
    double u01() { return static_cast<double>(rng_() >> 11) / 9007199254740992.0; }

    void new_units() {
        units_.clear();
        for (std::size_t j = 0; j < kNmax; ++j)
            units_.push_back(std::make_unique<eq::ControllerUnits>(up_, "robot " + std::to_string(j) + " "));
    }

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

    // One channel pair of robot j: the responder's outputs onto the flattened ports.
    template <class Ready, class Valid, class Data, class User, class Last>
    void drive_one(const eq::ChannelResponder& r, std::size_t j, Ready& req_ready, Valid& res_valid, Data& res_data,
                   User& res_user, Last& res_last) {
        set_sig_bit(req_ready, j, r.req_ready());
        const bool v = r.res_valid();
        set_sig_bit(res_valid, j, v);
        const std::size_t nb = r.response_bytes();
        if (v) {
            put_slice(res_data, j * nb, r.res_data().data(), nb);
        } else if (traffic_->junk) {
            for (std::size_t i = 0; i < nb; i += 8) {
                const uint64_t x = rng_();
                for (std::size_t k = 0; k < 8 && i + k < nb; ++k)
                    set_sig_byte(res_data, j * nb + i + k, static_cast<uint8_t>(x >> (8 * k)));
            }
        }
        const uint16_t u = r.res_user();
        set_sig_byte(res_user, 2 * j, static_cast<uint8_t>(u));
        set_sig_byte(res_user, 2 * j + 1, static_cast<uint8_t>(u >> 8));
        set_sig_bit(res_last, j, r.res_last());
    }
    template <class Valid, class Data, class User, class Last, class Ready>
    void clock_one(eq::ChannelResponder& r, std::size_t j, uint64_t edge, const Valid& req_valid,
                   const Data& req_data, const User& req_user, const Last& req_last, const Ready& res_ready) {
        uint8_t buf[64] = {};
        const std::size_t nb = r.request_bytes();
        eq::MasterPins p;
        p.req_valid = sig_bit(req_valid, j);
        if (p.req_valid) get_slice(req_data, j * nb, buf, nb);  // idle TDATA is nobody's business
        p.req_data = buf;
        p.req_user = static_cast<uint16_t>(sig_byte(req_user, 2 * j) | (sig_byte(req_user, 2 * j + 1) << 8));
        p.req_last = sig_bit(req_last, j);
        p.res_ready = sig_bit(res_ready, j);
        if (r.res_valid() && !p.res_ready) fail(r.name() + ": result TREADY low (the controller keeps it high)");
        r.clock(edge, p);
    }

#define SCH_CHANNELS(X)                                                                                    \
    X(eq::kUm, um)                                                                                         \
    X(eq::kCd, cd) X(eq::kVs, vs) X(eq::kTranslate, translate) X(eq::kRotate, rotate)

    void drive_units() {
        M& m = *m_;
        for (std::size_t j = 0; j < kNmax; ++j) {
            const eq::ControllerUnits& u = *units_[j];
#define SCH_DRIVE(c, ch)                                                                                   \
    drive_one(u[c], j, m.m_axis_##ch##_tready, m.s_axis_##ch##_tvalid, m.s_axis_##ch##_tdata,             \
              m.s_axis_##ch##_tuser, m.s_axis_##ch##_tlast);
            SCH_CHANNELS(SCH_DRIVE)
#undef SCH_DRIVE
        }
    }
    void sample_units(uint64_t edge) {
        M& m = *m_;
        for (std::size_t j = 0; j < kNmax; ++j) {
            eq::ControllerUnits& u = *units_[j];
#define SCH_SAMPLE(c, ch)                                                                                  \
    clock_one(u[c], j, edge, m.m_axis_##ch##_tvalid, m.m_axis_##ch##_tdata, m.m_axis_##ch##_tuser,        \
              m.m_axis_##ch##_tlast, m.s_axis_##ch##_tready);
            SCH_CHANNELS(SCH_SAMPLE)
#undef SCH_SAMPLE
        }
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

    const char* name_;
    golden::ControllerParams p_;
    eq::UnitParams up_;
    std::unique_ptr<VerilatedContext> ctx_;
    std::unique_ptr<M> m_;
    std::mt19937_64 rng_;
    std::vector<std::unique_ptr<eq::ControllerUnits>> units_;
    std::unique_ptr<mrca::rtl::AxisMonitor> cmd_monitor_;
    const Traffic* traffic_ = nullptr;
    uint64_t traffic_seed_ = 0;
    uint64_t edge_ = 0;
    bool in_flight_ = false;
    uint64_t last_accept_ = 0, last_cmd_edge_ = 0, last_first_cmd_valid_ = 0;
    StepStats stats_;
    std::vector<std::string> failures_;
};

// --- states ----------------------------------------------------------------------------
// Step k of a run: random interacting robots (random_states), and one step in
// eight each with int16 extremes (any16) in some robots' fields, some robots
// at or next to their targets (inside, on and just outside the tolerance),
// or every robot at its target.
std::vector<RobotState> step_states(uint64_t seed, uint64_t k, std::size_t n) {
    std::mt19937_64 r(mix(seed ^ mix(k)));
    std::vector<RobotState> s = mrca::test::random_states(r, n);
    using mrca::fixed::Q5_11;
    auto near_target = [&](RobotState& x) {
        // (dx, dy) with dx^2 + dy^2 against 102^2 = 10404: inside, on, outside.
        static const int d[][2] = {{0, 0}, {102, 0}, {0, -102}, {-72, 72}, {72, -73}, {103, 0},
                                   {-101, -14}, {1, 102}, {30, -40}, {-102, 1}};
        const auto& o = d[r() % (sizeof d / sizeof d[0])];
        x.tx = Q5_11::from_raw(static_cast<int16_t>(x.x.raw() + o[0]));
        x.ty = Q5_11::from_raw(static_cast<int16_t>(x.y.raw() + o[1]));
    };
    switch (r() % 8) {
        case 0:
            for (RobotState& x : s) {
                if (r() % 2) continue;
                Q5_11* f[] = {&x.x, &x.y, &x.vx, &x.vy, &x.ax, &x.ay, &x.tx, &x.ty};
                for (Q5_11* q : f)
                    if (r() % 2) *q = Q5_11::from_raw(mrca::test::any16(r));
                if (r() % 4 == 0) x.free_steps = static_cast<uint16_t>(mrca::test::any16(r));
            }
            break;
        case 1:
            for (RobotState& x : s)
                if (r() % 2) near_target(x);
            break;
        case 2:
            for (RobotState& x : s) {
                x.tx = x.x;
                x.ty = x.y;
            }
            break;
        default:
            break;
    }
    return s;
}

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
const char* policy_name(Policy p) { return p == Policy::rvo ? "rvo" : "thesis"; }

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
