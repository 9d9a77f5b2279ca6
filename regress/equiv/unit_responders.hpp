// The units at the pins, for testing AXI4-Stream masters (robot_controller,
// scheduler): one ChannelResponder per request/result channel pair plays a
// unit. It takes request beats (TDATA bytes, byte 0 = TDATA[7:0]), computes
// the golden result (axis pack/unpack + the golden block functions), and
// returns the results in order after a latency, with optional random request
// back-pressure (TREADY low). It checks the master's request channel with
// rtl::AxisMonitor (TVALID held until TREADY, TDATA/TUSER/TLAST stable while
// stalled, TLAST on every beat) and records every beat with its edges, so a
// test can compare the request stream with a golden Datapath's and check
// cycle contracts.
//
// No SystemC, no Verilator: the caller samples its model's pins once per
// rising edge (just before it) and hands them over; put_bytes / get_bytes
// move TDATA between byte vectors and Verilated signals (integers or VlWide).
//
// Timing of a responder with latency L (>= 0): a request accepted at edge k
// gives a result whose TVALID is high from just after edge k + L (so it can
// transfer at edge k + L + 1 at the earliest), and never before the previous
// result has transferred (in order, one result register).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rtl/bridge/axis_monitor.hpp"
#include "tlm/golden/collision_unit.hpp"
#include "tlm/golden/cordic.hpp"
#include "tlm/golden/update_unit.hpp"
#include "tlm/golden/velocity_selector.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::equiv {

using axis::Bytes;

// --- TDATA bytes <-> Verilated signals --------------------------------------
// A Verilated port of up to 64 bits is an integer, a wider one a VlWide
// (32-bit words, word 0 lowest). n = bytes of the channel.
template <class Sig>
void put_bytes(Sig& sig, const uint8_t* b, std::size_t n) {
    if constexpr (std::is_integral_v<Sig>) {
        uint64_t v = 0;
        for (std::size_t i = 0; i < n; ++i) v |= uint64_t{b[i]} << (8 * i);
        sig = static_cast<Sig>(v);
    } else {
        for (std::size_t w = 0; w * 4 < n; ++w) {
            uint32_t v = 0;
            for (std::size_t i = 0; i < 4 && w * 4 + i < n; ++i) v |= uint32_t{b[w * 4 + i]} << (8 * i);
            sig[w] = v;
        }
    }
}

template <class Sig>
void get_bytes(const Sig& sig, uint8_t* b, std::size_t n) {
    if constexpr (std::is_integral_v<Sig>) {
        const uint64_t v = static_cast<uint64_t>(sig);
        for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<uint8_t>(v >> (8 * i));
    } else {
        for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<uint8_t>(sig[i / 4] >> (8 * (i % 4)));
    }
}

template <class Sig>
Bytes get_bytes(const Sig& sig, std::size_t n) {
    Bytes b(n);
    get_bytes(sig, b.data(), n);
    return b;
}

// --- golden results per channel ------------------------------------------------
// request bytes -> response bytes.
using UnitFn = std::function<Bytes(const uint8_t* req, std::size_t n)>;

inline UnitFn update_unit_fn(golden::UpdateUnitParams p) {
    return [p](const uint8_t* d, std::size_t n) {
        return axis::pack(golden::update_unit(axis::unpack_update_unit_in(d, n), p));
    };
}
inline UnitFn collision_unit_fn(golden::CollisionUnitParams p) {
    return [p](const uint8_t* d, std::size_t n) {
        return axis::pack(golden::collision_unit(axis::unpack_collision_unit_in(d, n), p));
    };
}
// The selector owns its CORDIC (as the RTL velocity_selector does).
inline UnitFn velocity_selector_fn(golden::VelocitySelectorParams p, golden::CordicParams c) {
    return [p, c](const uint8_t* d, std::size_t n) {
        golden::GoldenCordic cordic(c);
        return axis::pack(golden::velocity_selector(axis::unpack_velocity_selector_in(d, n), p, cordic));
    };
}
inline UnitFn cordic_translate_fn(golden::CordicParams c) {
    return [c](const uint8_t* d, std::size_t n) {
        const axis::CordicTranslateIn in = axis::unpack_cordic_translate_in(d, n);
        return axis::pack(golden::cordic_translate(in.x, in.y, c));
    };
}
// One beat: x, y (s_axis_cartesian) then phase (s_axis_phase), 6 bytes.
inline UnitFn cordic_rotate_fn(golden::CordicParams c) {
    return [c](const uint8_t* d, std::size_t n) {
        const axis::CordicRotateIn in = axis::unpack_cordic_rotate_in(d, n);
        return axis::pack(golden::cordic_rotate(in.x, in.y, in.phase, c));
    };
}

// --- timing of one responder ----------------------------------------------------
struct ResponderTiming {
    unsigned min_latency = 1;  // per result, uniform in [min, max]
    unsigned max_latency = 1;
    double ready_probability = 1.0;  // request TREADY high in a cycle
};

// What the master drives on one channel pair, sampled just before an edge.
struct MasterPins {
    bool req_valid = false;
    const uint8_t* req_data = nullptr;  // request bytes (the channel's width)
    uint16_t req_user = 0;
    bool req_last = false;
    bool res_ready = false;
};

// One beat through a responder.
struct BeatRecord {
    Bytes request;
    uint16_t user = 0;
    uint64_t valid_edge = 0;   // first edge at which the beat was sampled valid
    uint64_t accept_edge = 0;  // request handshake
    uint64_t result_edge = 0;  // result handshake (0 while pending)
};

class ChannelResponder {
  public:
    ChannelResponder(std::string name, axis::Unit unit, UnitFn fn, ResponderTiming timing = {}, uint64_t seed = 1)
        : name_(std::move(name)),
          req_bytes_(axis::request_bytes(unit)),
          res_bytes_(axis::response_bytes(unit)),
          fn_(std::move(fn)),
          timing_(timing),
          rng_(seed),
          monitor_(name_ + " request") {
        choose_ready();
    }

    // New latency / back-pressure / seed (between runs).
    void configure(ResponderTiming timing, uint64_t seed) {
        timing_ = timing;
        rng_.seed(seed);
        choose_ready();
    }

    // What the responder drives in the current cycle.
    bool req_ready() const { return ready_; }
    bool res_valid() const { return !queue_.empty() && queue_.front().due <= last_edge_; }
    const Bytes& res_data() const { return res_valid() ? queue_.front().data : idle_; }
    uint16_t res_user() const { return res_valid() ? queue_.front().user : 0; }
    bool res_last() const { return res_valid(); }
    std::size_t request_bytes() const { return req_bytes_; }
    std::size_t response_bytes() const { return res_bytes_; }

    // The master's pins just before edge `edge` (edges count up by one per
    // call); the responder acts at that edge.
    void clock(uint64_t edge, const MasterPins& m) {
        monitor_.sample(edge, m.req_valid, ready_, m.req_data, req_bytes_, m.req_user, m.req_last);
        if (m.req_valid && !stalled_) valid_since_ = edge;
        if (res_valid() && m.res_ready) {
            if (queue_.front().beat < log_.size()) log_[queue_.front().beat].result_edge = edge;
            queue_.pop_front();
        }
        stalled_ = m.req_valid && !ready_;
        if (m.req_valid && ready_) {
            BeatRecord r;
            r.request.assign(m.req_data, m.req_data + req_bytes_);
            r.user = m.req_user;
            r.valid_edge = valid_since_;
            r.accept_edge = edge;
            Pending p;
            p.data = fn_(r.request.data(), req_bytes_);
            p.user = m.req_user;
            p.beat = log_.size();
            p.due = edge + latency();
            log_.push_back(std::move(r));
            queue_.push_back(std::move(p));
        }
        last_edge_ = edge;
        choose_ready();
    }

    const std::string& name() const { return name_; }
    const std::vector<BeatRecord>& log() const { return log_; }
    std::size_t outstanding() const { return queue_.size(); }
    const rtl::AxisMonitor& monitor() const { return monitor_; }
    // Forget the log (between steps); the monitor keeps counting.
    void clear_log() { log_.clear(); for (Pending& p : queue_) p.beat = SIZE_MAX; }

  private:
    struct Pending {
        Bytes data;
        uint16_t user = 0;
        std::size_t beat = 0;
        uint64_t due = 0;
    };

    unsigned latency() {
        if (timing_.max_latency <= timing_.min_latency) return timing_.min_latency;
        return timing_.min_latency + static_cast<unsigned>(rng_() % (timing_.max_latency - timing_.min_latency + 1));
    }
    void choose_ready() {
        ready_ = timing_.ready_probability >= 1.0 ||
                 static_cast<double>(rng_() >> 11) / 9007199254740992.0 < timing_.ready_probability;
    }

    std::string name_;
    std::size_t req_bytes_, res_bytes_;
    UnitFn fn_;
    ResponderTiming timing_;
    std::mt19937_64 rng_;
    rtl::AxisMonitor monitor_;
    bool ready_ = true;
    bool stalled_ = false;
    uint64_t valid_since_ = 0;
    uint64_t last_edge_ = 0;
    std::deque<Pending> queue_;
    std::vector<BeatRecord> log_;
    Bytes idle_;
};

// The five units of one controller, in the order of its channels.
enum Channel : std::size_t { kUm = 0, kCd, kVs, kTranslate, kRotate, kChannels };
inline const char* channel_name(std::size_t c) {
    static const char* names[] = {"um", "cd", "vs", "translate", "rotate"};
    return c < kChannels ? names[c] : "?";
}

struct UnitParams {
    golden::UpdateUnitParams um;
    golden::CollisionUnitParams cd;
    golden::VelocitySelectorParams vs;
    golden::CordicParams cordic;
};

class ControllerUnits {
  public:
    ControllerUnits(const UnitParams& p, const std::string& prefix = "")
        : ch_{ChannelResponder(prefix + "um", axis::Unit::update_unit, update_unit_fn(p.um)),
              ChannelResponder(prefix + "cd", axis::Unit::collision_unit, collision_unit_fn(p.cd)),
              ChannelResponder(prefix + "vs", axis::Unit::velocity_selector, velocity_selector_fn(p.vs, p.cordic)),
              ChannelResponder(prefix + "translate", axis::Unit::cordic_translate, cordic_translate_fn(p.cordic)),
              ChannelResponder(prefix + "rotate", axis::Unit::cordic_rotate, cordic_rotate_fn(p.cordic))} {}

    ChannelResponder& operator[](std::size_t c) { return ch_[c]; }
    const ChannelResponder& operator[](std::size_t c) const { return ch_[c]; }

    // Same timing on every channel, each channel its own random stream.
    void configure(ResponderTiming t, uint64_t seed) {
        for (std::size_t c = 0; c < kChannels; ++c) ch_[c].configure(t, seed * 0x9E3779B97F4A7C15ull + c);
    }
    void clear_logs() {
        for (ChannelResponder& c : ch_) c.clear_log();
    }
    std::size_t outstanding() const {
        std::size_t n = 0;
        for (const ChannelResponder& c : ch_) n += c.outstanding();
        return n;
    }
    uint64_t violations() const {
        uint64_t n = 0;
        for (const ChannelResponder& c : ch_) n += c.monitor().violation_count();
        return n;
    }
    std::vector<std::string> violation_messages() const {
        std::vector<std::string> v;
        for (const ChannelResponder& c : ch_)
            v.insert(v.end(), c.monitor().violations().begin(), c.monitor().violations().end());
        return v;
    }

  private:
    ChannelResponder ch_[kChannels];
};

// Binds a Verilated model's five channel pairs (robot_controller port names,
// or any model with the same m_axis_<ch>_* / s_axis_<ch>_* names) to units:
// drive() before eval of the low phase, sample() after it, before the edge.
template <class Model>
struct ControllerPins {
    static void drive(Model& m, const ControllerUnits& u) {
        drive_one(u[kUm], m.m_axis_um_tready, m.s_axis_um_tvalid, m.s_axis_um_tdata, m.s_axis_um_tuser,
                  m.s_axis_um_tlast);
        drive_one(u[kCd], m.m_axis_cd_tready, m.s_axis_cd_tvalid, m.s_axis_cd_tdata, m.s_axis_cd_tuser,
                  m.s_axis_cd_tlast);
        drive_one(u[kVs], m.m_axis_vs_tready, m.s_axis_vs_tvalid, m.s_axis_vs_tdata, m.s_axis_vs_tuser,
                  m.s_axis_vs_tlast);
        drive_one(u[kTranslate], m.m_axis_translate_tready, m.s_axis_translate_tvalid, m.s_axis_translate_tdata,
                  m.s_axis_translate_tuser, m.s_axis_translate_tlast);
        drive_one(u[kRotate], m.m_axis_rotate_tready, m.s_axis_rotate_tvalid, m.s_axis_rotate_tdata,
                  m.s_axis_rotate_tuser, m.s_axis_rotate_tlast);
    }
    // Returns false if some result TREADY was low (the controller keeps it high).
    static bool sample(Model& m, ControllerUnits& u, uint64_t edge) {
        bool ready = true;
        ready &= clock_one(u[kUm], edge, m.m_axis_um_tvalid, m.m_axis_um_tdata, m.m_axis_um_tuser,
                           m.m_axis_um_tlast, m.s_axis_um_tready);
        ready &= clock_one(u[kCd], edge, m.m_axis_cd_tvalid, m.m_axis_cd_tdata, m.m_axis_cd_tuser,
                           m.m_axis_cd_tlast, m.s_axis_cd_tready);
        ready &= clock_one(u[kVs], edge, m.m_axis_vs_tvalid, m.m_axis_vs_tdata, m.m_axis_vs_tuser,
                           m.m_axis_vs_tlast, m.s_axis_vs_tready);
        ready &= clock_one(u[kTranslate], edge, m.m_axis_translate_tvalid, m.m_axis_translate_tdata,
                           m.m_axis_translate_tuser, m.m_axis_translate_tlast, m.s_axis_translate_tready);
        ready &= clock_one(u[kRotate], edge, m.m_axis_rotate_tvalid, m.m_axis_rotate_tdata,
                           m.m_axis_rotate_tuser, m.m_axis_rotate_tlast, m.s_axis_rotate_tready);
        return ready;
    }

    template <class Ready, class Valid, class Data, class User, class Last>
    static void drive_one(const ChannelResponder& r, Ready& req_ready, Valid& res_valid, Data& res_data,
                          User& res_user, Last& res_last) {
        req_ready = r.req_ready();
        res_valid = r.res_valid();
        if (r.res_valid()) put_bytes(res_data, r.res_data().data(), r.response_bytes());
        res_user = r.res_user();
        res_last = r.res_last();
    }
    template <class Valid, class Data, class User, class Last, class Ready>
    static bool clock_one(ChannelResponder& r, uint64_t edge, const Valid& req_valid, const Data& req_data,
                          const User& req_user, const Last& req_last, const Ready& res_ready) {
        uint8_t buf[64];
        get_bytes(req_data, buf, r.request_bytes());
        MasterPins p;
        p.req_valid = req_valid;
        p.req_data = buf;
        p.req_user = static_cast<uint16_t>(req_user);
        p.req_last = req_last;
        p.res_ready = res_ready;
        r.clock(edge, p);
        return res_ready;
    }
};

}  // namespace mrca::equiv
