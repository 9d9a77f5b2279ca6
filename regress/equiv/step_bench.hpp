// Pieces shared by the whole-step benches at the pins (scheduler_equiv_test,
// scheduler_shared_equiv_test): seeds, bytes of flattened Verilated ports,
// the golden step recorded per robot (every Datapath call as request
// TDATA), the traffic profiles and the random step states.
#pragma once

#include <algorithm>
#include <memory>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "verilated.h"

#include "regress/common/random_states.hpp"
#include "regress/common/test_seed.hpp"
#include "rtl/bridge/axis_monitor.hpp"
#include "tlm/golden/neighbour_select.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/system/step_payload.hpp"
#include "unit_responders.hpp"

namespace mrca::equiv::step_bench {

using mrca::test::mix;
using mrca::test::seed_or;
using mrca::test::hex;

namespace golden = mrca::golden;
namespace axis = mrca::axis;
namespace eq = mrca::equiv;
using axis::Bytes;
using golden::Policy;
using golden::RobotState;

inline std::string hex_bytes(const Bytes& b) { return axis::tdata_hex(b.data(), b.size()); }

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

inline Expected expect(const std::vector<RobotState>& robots, const golden::ControllerParams& p) {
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
inline const Traffic kFixed{"fixed latencies", {{4, 4, 1.0}, {6, 6, 1.0}, {20, 20, 1.0}, {18, 18, 1.0}, {18, 18, 1.0}},
                     1.0, 0, false};
inline const Traffic kRandomLatency{"random latencies",
                             {{0, 12, 1.0}, {0, 12, 1.0}, {0, 40, 1.0}, {0, 25, 1.0}, {0, 25, 1.0}}, 1.0, 3, true};
inline const Traffic kBackPressure{"random latencies and back-pressure",
                            {{0, 12, 0.6}, {0, 12, 0.5}, {0, 40, 0.6}, {0, 25, 0.6}, {0, 25, 0.6}}, 0.4, 5, true};

struct StepStats {
    uint64_t steps = 0, cycles = 0, beats = 0;
    // Coverage of the golden commands: reached, avoided, fallback, biased,
    // overflow flags; steps with an overflowed prediction.
    uint64_t flags[5] = {}, pred_overflow_steps = 0, robots = 0;
};

// --- states ----------------------------------------------------------------------------
// Step k of a run: random interacting robots (random_states), and one step in
// eight each with int16 extremes (any16) in some robots' fields, some robots
// at or next to their targets (inside, on and just outside the tolerance),
// or every robot at its target.
inline std::vector<RobotState> step_states(uint64_t seed, uint64_t k, std::size_t n) {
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

inline const char* policy_name(Policy p) { return p == Policy::rvo ? "rvo" : "thesis"; }

// The accepting edge A to the edge that takes the last neighbour list, n
// robots through a block of L distance lanes (docs/rtl_neighbour_select.md:
// G = ceil(n / L) rows of n pairs, the last robot in lane n - 1 - (G - 1) L;
// one lane: n^2 + n + 4).
inline uint64_t nbr_packet_edges(std::size_t n, unsigned lanes) {
    const uint64_t groups = (n + lanes - 1) / lanes;
    return (n - 1) + 3 + groups * n + (n - 1 - (groups - 1) * lanes) + 2;
}
// The same for a step's robots; with the spatial grid (grid_bits > 0) it
// depends on where they are: (n - 1) + 3 + sum of (1 + c_i) + 2, c_i the
// robots in robot i's 3 x 3 cells (golden::grid_row_pairs).
inline uint64_t nbr_packet_edges(const std::vector<RobotState>& robots, const golden::ControllerParams& p, unsigned lanes,
                          unsigned grid_bits) {
    const std::size_t n = robots.size();
    if (grid_bits == 0) return nbr_packet_edges(n, lanes);
    std::vector<golden::NeighbourPosition> pos;
    for (const RobotState& r : robots) pos.push_back({r.x, r.y});
    uint64_t walk = 0;
    for (std::size_t c : golden::grid_row_pairs(pos, p.nbr, grid_bits)) walk += 1 + c;
    return (n - 1) + 3 + walk + 2;
}

// --- the controllers' channel slots of a Verilated scheduler ------------------------
// Slot c (a robot's controller, or a shared one) has five channel pairs on
// flattened ports: TDATA at byte c * W/8, TVALID/TREADY/TLAST at bit c,
// TUSER at bits [16c +: 16]. drive_slots puts every slot's responder
// outputs on the pins (junk result TDATA while TVALID is low, if asked);
// sample_slots hands every slot's request pins to its responders at an
// edge, calling fail() when a result is shown with result TREADY low (the
// controllers keep it high).
template <class Ready, class Valid, class Data, class User, class Last, class Rng>
void drive_slot(const eq::ChannelResponder& r, std::size_t c, bool junk, Rng& rng, Ready& req_ready, Valid& res_valid,
                Data& res_data, User& res_user, Last& res_last) {
    set_sig_bit(req_ready, c, r.req_ready());
    const bool v = r.res_valid();
    set_sig_bit(res_valid, c, v);
    const std::size_t nb = r.response_bytes();
    if (v) {
        put_slice(res_data, c * nb, r.res_data().data(), nb);
    } else if (junk) {
        for (std::size_t i = 0; i < nb; i += 8) {
            const uint64_t x = rng();
            for (std::size_t k = 0; k < 8 && i + k < nb; ++k)
                set_sig_byte(res_data, c * nb + i + k, static_cast<uint8_t>(x >> (8 * k)));
        }
    }
    const uint16_t u = r.res_user();
    set_sig_byte(res_user, 2 * c, static_cast<uint8_t>(u));
    set_sig_byte(res_user, 2 * c + 1, static_cast<uint8_t>(u >> 8));
    set_sig_bit(res_last, c, r.res_last());
}

template <class Valid, class Data, class User, class Last, class Ready, class Fail>
void clock_slot(eq::ChannelResponder& r, std::size_t c, uint64_t edge, const Valid& req_valid, const Data& req_data,
                const User& req_user, const Last& req_last, const Ready& res_ready, Fail&& fail) {
    uint8_t buf[64] = {};
    const std::size_t nb = r.request_bytes();
    eq::MasterPins p;
    p.req_valid = sig_bit(req_valid, c);
    if (p.req_valid) get_slice(req_data, c * nb, buf, nb);  // idle TDATA is nobody's business
    p.req_data = buf;
    p.req_user = static_cast<uint16_t>(sig_byte(req_user, 2 * c) | (sig_byte(req_user, 2 * c + 1) << 8));
    p.req_last = sig_bit(req_last, c);
    p.res_ready = sig_bit(res_ready, c);
    if (r.res_valid() && !p.res_ready) fail(r.name() + ": result TREADY low (the controller keeps it high)");
    r.clock(edge, p);
}

#define MRCA_STEP_BENCH_CHANNELS(X) \
    X(eq::kUm, um) X(eq::kCd, cd) X(eq::kVs, vs) X(eq::kTranslate, translate) X(eq::kRotate, rotate)

template <class M, class Rng>
void drive_slots(M& m, const std::vector<std::unique_ptr<eq::ControllerUnits>>& units, bool junk, Rng& rng) {
    for (std::size_t c = 0; c < units.size(); ++c) {
        const eq::ControllerUnits& u = *units[c];
#define MRCA_STEP_BENCH_DRIVE(k, ch)                                                                        \
    drive_slot(u[k], c, junk, rng, m.m_axis_##ch##_tready, m.s_axis_##ch##_tvalid, m.s_axis_##ch##_tdata,    \
               m.s_axis_##ch##_tuser, m.s_axis_##ch##_tlast);
        MRCA_STEP_BENCH_CHANNELS(MRCA_STEP_BENCH_DRIVE)
#undef MRCA_STEP_BENCH_DRIVE
    }
}

template <class M, class Fail>
void sample_slots(M& m, std::vector<std::unique_ptr<eq::ControllerUnits>>& units, uint64_t edge, Fail&& fail) {
    for (std::size_t c = 0; c < units.size(); ++c) {
        eq::ControllerUnits& u = *units[c];
#define MRCA_STEP_BENCH_SAMPLE(k, ch)                                                                       \
    clock_slot(u[k], c, edge, m.m_axis_##ch##_tvalid, m.m_axis_##ch##_tdata, m.m_axis_##ch##_tuser,          \
               m.m_axis_##ch##_tlast, m.s_axis_##ch##_tready, fail);
        MRCA_STEP_BENCH_CHANNELS(MRCA_STEP_BENCH_SAMPLE)
#undef MRCA_STEP_BENCH_SAMPLE
    }
}

// --- what both benches hold and do alike ------------------------------------------
// The Verilated model in a context whose registers (and memories) start
// random, so the reset must clear them; the generator; one set of unit
// responders per request slot (a robot of scheduler.v, a controller of
// scheduler_shared.v); the traffic; the edge count; the failures. D drives
// its step input while idle (drive_idle_inputs), so D's constructor resets.
template <class M, class D>
class SlotBench {
  public:
    const std::vector<std::string>& failures() const { return failures_; }
    bool ok() const { return failures_.empty(); }

    void set_traffic(const Traffic& t, uint64_t seed) {
        traffic_ = &t;
        traffic_seed_ = seed;
        for (std::size_t s = 0; s < units_.size(); ++s)
            for (std::size_t c = 0; c < eq::kChannels; ++c)
                (*units_[s])[c].configure(t.unit[c], mix(seed ^ mix(s * eq::kChannels + c)));
    }

    // Reset (aresetn low) for `cycles` edges; the units forget what they held.
    void reset(unsigned cycles) {
        m_->aresetn = 0;
        for (unsigned i = 0; i < cycles; ++i) {
            static_cast<D*>(this)->drive_idle_inputs();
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
        cmd_monitor_ = std::make_unique<mrca::rtl::AxisMonitor>("m_axis_commands", packets_);
    }

  protected:
    // slots: responder sets, named "<slot_name> <index> "; packets: the
    // commands come as a packet of beats (the monitor checks TLAST).
    SlotBench(const char* name, const golden::ControllerParams& p, uint64_t seed, uint64_t salt, std::size_t slots,
              const char* slot_name, bool packets, const Traffic* traffic)
        : name_(name), p_(p), slots_(slots), slot_name_(slot_name), packets_(packets), traffic_(traffic) {
        p_.normalise();
        up_.um = p_.um;
        up_.cd = p_.cd;
        up_.vs = p_.vs;
        up_.cordic = p_.cordic;
        ctx_ = std::make_unique<VerilatedContext>();
        ctx_->randReset(2);
        ctx_->randSeed(static_cast<int>(seed & 0x7fffffff));
        m_ = std::make_unique<M>(ctx_.get(), name);
        rng_.seed(mix(seed ^ salt));
        new_units();
    }

    void fail(const std::string& s) {
        if (failures_.size() < 12) failures_.push_back(s);
    }
    double u01() { return static_cast<double>(rng_() >> 11) / 9007199254740992.0; }
    void drive_units() { drive_slots(*m_, units_, traffic_->junk, rng_); }
    void sample_units(uint64_t edge) {
        sample_slots(*m_, units_, edge, [this](const std::string& what) { fail(what); });
    }

    const char* name_;
    golden::ControllerParams p_;
    eq::UnitParams up_;
    std::unique_ptr<VerilatedContext> ctx_;
    std::unique_ptr<M> m_;
    std::mt19937_64 rng_;
    std::vector<std::unique_ptr<eq::ControllerUnits>> units_;
    std::unique_ptr<mrca::rtl::AxisMonitor> cmd_monitor_;
    std::size_t slots_;
    const char* slot_name_;
    bool packets_;
    const Traffic* traffic_;
    uint64_t traffic_seed_ = 0;
    uint64_t edge_ = 0;
    bool in_flight_ = false;
    std::vector<std::string> failures_;

  private:
    void new_units() {
        units_.clear();
        for (std::size_t s = 0; s < slots_; ++s)
            units_.push_back(std::make_unique<eq::ControllerUnits>(up_, std::string(slot_name_) + " " +
                                                                            std::to_string(s) + " "));
    }
};

}  // namespace mrca::equiv::step_bench
