// Bytes and bits of the control planes' flattened Verilated ports (the
// schedulers' per-robot or per-controller channel slices): byte k of TDATA,
// bit r of TVALID/TREADY/TLAST, for any Verilator port type (CData..QData
// or VlWide<N>), and with_port, which hands a ControlChannel's ten signals
// to a callable. Include only from an adapter .cpp, after the model headers
// (verilated_pins.hpp says why).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>

#include <verilated.h>

#include <string>
#include <utility>

#include "rtl/bridge/control_pins.hpp"
#include "rtl/bridge/verilated_pins.hpp"

namespace mrca::rtl::detail {

template <std::size_t N>
uint8_t byte_of(const VlWide<N>& w, std::size_t k) {
    return static_cast<uint8_t>(w[k / 4] >> (8 * (k % 4)));
}
template <class T, class = std::enable_if_t<std::is_integral_v<T>>>
uint8_t byte_of(const T& p, std::size_t k) {
    return k < sizeof(T) ? static_cast<uint8_t>(static_cast<uint64_t>(p) >> (8 * k)) : 0;
}
template <std::size_t N>
void set_byte(VlWide<N>& w, std::size_t k, uint8_t b) {
    const unsigned s = 8 * (k % 4);
    w[k / 4] = (w[k / 4] & ~(0xFFu << s)) | (static_cast<uint32_t>(b) << s);
}
template <class T, class = std::enable_if_t<std::is_integral_v<T>>>
void set_byte(T& p, std::size_t k, uint8_t b) {
    const unsigned s = static_cast<unsigned>(8 * k);
    const uint64_t v = (static_cast<uint64_t>(p) & ~(uint64_t{0xFF} << s)) | (uint64_t{b} << s);
    p = static_cast<T>(v);
}
template <std::size_t N>
bool bit_of(const VlWide<N>& w, std::size_t r) {
    return (w[r / 32] >> (r % 32)) & 1u;
}
template <class T, class = std::enable_if_t<std::is_integral_v<T>>>
bool bit_of(const T& p, std::size_t r) {
    return (static_cast<uint64_t>(p) >> r) & 1u;
}
template <std::size_t N>
void set_bit(VlWide<N>& w, std::size_t r, bool v) {
    const uint32_t m = 1u << (r % 32);
    w[r / 32] = v ? (w[r / 32] | m) : (w[r / 32] & ~m);
}
template <class T, class = std::enable_if_t<std::is_integral_v<T>>>
void set_bit(T& p, std::size_t r, bool v) {
    const uint64_t m = uint64_t{1} << r;
    p = static_cast<T>(v ? (static_cast<uint64_t>(p) | m) : (static_cast<uint64_t>(p) & ~m));
}

// One channel pair of every slot: request (m_axis_P_*) and result (s_axis_P_*).
#define MRCA_CONTROL_PORT(P, req_bits, res_bits)                                                       \
    case ControlChannel::P:                                                                               \
        return f(m.m_axis_##P##_tvalid, m.m_axis_##P##_tready, m.m_axis_##P##_tdata, m.m_axis_##P##_tuser, \
                 m.m_axis_##P##_tlast, m.s_axis_##P##_tvalid, m.s_axis_##P##_tready, m.s_axis_##P##_tdata, \
                 std::size_t{req_bits / 8}, std::size_t{res_bits / 8});

template <class Model, class F>
auto with_port(Model& m, ControlChannel p, F&& f) {
    switch (p) {
        MRCA_CONTROL_PORT(um, 112, 72)
        MRCA_CONTROL_PORT(cd, 160, 344)
        MRCA_CONTROL_PORT(vs, 80, 40)
        MRCA_CONTROL_PORT(translate, 32, 40)
        MRCA_CONTROL_PORT(rotate, 48, 40)
    }
    throw std::logic_error("unknown control port");
}
#undef MRCA_CONTROL_PORT

// ControlPins over a Verilated scheduler: slot r's five channel pairs (a
// robot's, or a shared controller's), the clock and the trace. The step and
// commands ports differ between the schedulers: the derived adapter has them.
template <class Model>
class ControlPinsOver : public ControlPins {
  public:
    explicit ControlPinsOver(std::string variant) : variant_(std::move(variant)), m_(&v_.model()) {
        for (int i = 0; i < 2; ++i) v_.edge();  // reset
        m_->aresetn = 1;
        m_->eval();
    }

    const std::string& variant() const override { return variant_; }

    std::size_t request_bytes(ControlChannel p) const override {
        return with_port(*m_, p, [](auto&, auto&, auto&, auto&, auto&, auto&, auto&, auto&, std::size_t q,
                                    std::size_t) { return q; });
    }
    std::size_t result_bytes(ControlChannel p) const override {
        return with_port(*m_, p, [](auto&, auto&, auto&, auto&, auto&, auto&, auto&, auto&, std::size_t,
                                    std::size_t s) { return s; });
    }
    bool request_valid(std::size_t r, ControlChannel p) const override {
        return with_port(*m_, p, [r](auto& v, auto&, auto&, auto&, auto&, auto&, auto&, auto&, std::size_t,
                                     std::size_t) { return bit_of(v, r); });
    }
    void read_request(std::size_t r, ControlChannel p, uint8_t* tdata, uint16_t& tuser, bool& tlast) const override {
        with_port(*m_, p, [&](auto&, auto&, auto& d, auto& u, auto& l, auto&, auto&, auto&, std::size_t q,
                              std::size_t) {
            for (std::size_t k = 0; k < q; ++k) tdata[k] = byte_of(d, r * q + k);
            tuser = static_cast<uint16_t>(byte_of(u, 2 * r) | (byte_of(u, 2 * r + 1) << 8));
            tlast = bit_of(l, r);
            return 0;
        });
    }
    void set_request_ready(std::size_t r, ControlChannel p, bool tready) override {
        with_port(*m_, p, [&](auto&, auto& rd, auto&, auto&, auto&, auto&, auto&, auto&, std::size_t, std::size_t) {
            set_bit(rd, r, tready);
            return 0;
        });
    }
    void set_result(std::size_t r, ControlChannel p, bool tvalid, const uint8_t* tdata) override {
        with_port(*m_, p, [&](auto&, auto&, auto&, auto&, auto&, auto& v, auto&, auto& d, std::size_t,
                              std::size_t s) {
            set_bit(v, r, tvalid);
            if (tvalid)
                for (std::size_t k = 0; k < s; ++k) set_byte(d, r * s + k, tdata[k]);
            return 0;
        });
    }
    bool result_ready(std::size_t r, ControlChannel p) override {
        m_->eval();
        return with_port(*m_, p, [r](auto&, auto&, auto&, auto&, auto&, auto&, auto& rd, auto&, std::size_t,
                                     std::size_t) { return bit_of(rd, r); });
    }

    // Waveform times only increase: an edge the plane clocks at or before
    // the last one (a packet's load ahead of its step, after commands
    // drained ahead of SystemC time) is drawn a period after it.
    void tick(uint64_t edge_ps) override {
        const uint64_t t = (period_ps_ != 0 && cycles_ != 0 && edge_ps < last_ps_ + period_ps_) ? last_ps_ + period_ps_
                                                                                                 : edge_ps;
        v_.tick(t);
        last_ps_ = t;
        ++cycles_;
    }
    void open_trace(const std::string& path, uint64_t period_ps) override {
        v_.open_trace(path, period_ps);
        period_ps_ = period_ps;
    }
    uint64_t cycles() const override { return cycles_; }

  protected:
    Model& model() { return *m_; }
    const Model& model() const { return *m_; }
    uint64_t last_ps() const { return last_ps_; }

  private:
    std::string variant_;
    VerilatedModel<Model> v_;
    Model* m_;  // v_'s model
    uint64_t cycles_ = 0, last_ps_ = 0, period_ps_ = 0;
};

}  // namespace mrca::rtl::detail
