// AxisPins over one Verilated --cc model: the common code of the per-block
// adapters. Include it only from an adapter .cpp, after the model headers and
// never together with SystemC (axis_pins.hpp says why).
//
// Ports: a struct with static accessors of the model's channels, made by
// MRCA_AXIS_PORTS(Name, s_axis_<chan>, m_axis_<chan>) or, for a block with a
// second, joined input channel, MRCA_AXIS_JOIN_PORTS.
#pragma once

#include <verilated.h>
#include <verilated_fst_c.h>

#include <cstring>
#include <stdexcept>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rtl/bridge/axis_pins.hpp"

namespace mrca::rtl::detail {

// TDATA bytes <-> Verilator port types (CData..QData, VlWide<N>).
template <std::size_t N>
void to_port(VlWide<N>& w, const uint8_t* b, std::size_t n) {
    for (std::size_t i = 0; i < N; ++i) {
        uint32_t word = 0;
        for (std::size_t k = 0; k < 4; ++k) {
            const std::size_t j = 4 * i + k;
            if (j < n) word |= static_cast<uint32_t>(b[j]) << (8 * k);
        }
        w[i] = word;
    }
}
template <class T, class = std::enable_if_t<std::is_integral_v<T>>>
void to_port(T& p, const uint8_t* b, std::size_t n) {
    uint64_t v = 0;
    for (std::size_t j = 0; j < n && j < sizeof(T); ++j) v |= static_cast<uint64_t>(b[j]) << (8 * j);
    p = static_cast<T>(v);
}
template <std::size_t N>
void from_port(const VlWide<N>& w, uint8_t* b, std::size_t n) {
    for (std::size_t j = 0; j < n; ++j) b[j] = static_cast<uint8_t>(w[j / 4] >> (8 * (j % 4)));
}
template <class T, class = std::enable_if_t<std::is_integral_v<T>>>
void from_port(const T& p, uint8_t* b, std::size_t n) {
    const uint64_t v = p;
    for (std::size_t j = 0; j < n; ++j) b[j] = j < 8 ? static_cast<uint8_t>(v >> (8 * j)) : 0;
}

// The accessors of channels S (in) and M (out), inside a Ports struct.
#define MRCA_AXIS_CHANNELS(S, M)                                            \
    template <class T> static auto& s_valid(T& t) { return t.S##_tvalid; }  \
    template <class T> static auto& s_ready(T& t) { return t.S##_tready; }  \
    template <class T> static auto& s_data(T& t) { return t.S##_tdata; }    \
    template <class T> static auto& s_user(T& t) { return t.S##_tuser; }    \
    template <class T> static auto& s_last(T& t) { return t.S##_tlast; }    \
    template <class T> static auto& m_valid(T& t) { return t.M##_tvalid; }  \
    template <class T> static auto& m_ready(T& t) { return t.M##_tready; }  \
    template <class T> static auto& m_data(T& t) { return t.M##_tdata; }    \
    template <class T> static auto& m_user(T& t) { return t.M##_tuser; }    \
    template <class T> static auto& m_last(T& t) { return t.M##_tlast; }

#define MRCA_AXIS_PORTS(Name, S, M)                                          \
    struct Name {                                                            \
        MRCA_AXIS_CHANNELS(S, M)                                             \
        static constexpr std::size_t kJoinBytes = 0;                         \
        template <class T> static void set_join(T&, bool, const uint8_t*) {} \
        template <class T> static bool join_ready(T&) { return true; }       \
    }

// As MRCA_AXIS_PORTS, with a second input channel J of `bytes` TDATA bytes
// that joins S (cordic rotate: s_axis_cartesian + s_axis_phase, the PG105
// blocking join): the request's last `bytes` go to J, both TVALIDs rise
// together, and the beat transfers when both TREADYs are high.
#define MRCA_AXIS_JOIN_PORTS(Name, S, J, bytes, M)                                     \
    struct Name {                                                                      \
        MRCA_AXIS_CHANNELS(S, M)                                                       \
        static constexpr std::size_t kJoinBytes = bytes;                               \
        template <class T> static void set_join(T& t, bool v, const uint8_t* d) {      \
            t.J##_tvalid = v ? 1 : 0;                                                  \
            if (v) ::mrca::rtl::detail::to_port(t.J##_tdata, d, bytes);                \
        }                                                                              \
        template <class T> static bool join_ready(T& t) { return t.J##_tready != 0; } \
    }

// One --cc model with its own context, its clock (aclk), and an optional
// FST trace: what every adapter needs, whatever its ports.
template <class Model>
class VerilatedModel {
  public:
    VerilatedModel() {
        ctx_ = std::make_unique<VerilatedContext>();
        ctx_->timeunit(-12);       // 1 ps, as SystemC's resolution (docs/design.md "Toolchain")
        ctx_->timeprecision(-12);
        ctx_->traceEverOn(true);  // before the model: --trace-rtl may open a trace later
        m_ = std::make_unique<Model>(ctx_.get(), "dut");
        m_->aclk = 0;
        m_->aresetn = 0;
        m_->eval();
    }
    ~VerilatedModel() {
        m_->final();
        if (tfp_) tfp_->close();
    }
    Model& model() { return *m_; }
    const Model& model() const { return *m_; }

    // One rising edge, untraced (reset, ...).
    void edge() {
        Model& m = *m_;
        m.aclk = 1;
        m.eval();
        m.aclk = 0;
        m.eval();
    }
    // The rising edge at edge_ps; traced: the inputs half a period before it
    // (a replayed edge 1 ps after it, its result 2 ps after).
    void tick(uint64_t edge_ps, bool replaying = false) {
        if (!tfp_) return edge();
        Model& m = *m_;
        m.eval();
        const uint64_t half = period_ps_ / 2;
        if (replaying) dump(edge_ps + 1);
        else if (edge_ps >= half) dump(edge_ps - half);
        m.aclk = 1;
        m.eval();
        dump(replaying ? edge_ps + 2 : edge_ps);
        m.aclk = 0;
        m.eval();
    }
    void open_trace(const std::string& path, uint64_t period_ps) {
        tfp_ = std::make_unique<VerilatedFstC>();
        m_->trace(tfp_.get(), 99);
        tfp_->open(path.c_str());
        if (!tfp_->isOpen()) {
            tfp_.reset();
            throw std::runtime_error("--trace-rtl: cannot write " + path);
        }
        period_ps_ = period_ps;
    }

  private:
    void dump(uint64_t t) {
        ctx_->time(t);
        tfp_->dump(t);
    }

    std::unique_ptr<VerilatedContext> ctx_;
    std::unique_ptr<Model> m_;
    std::unique_ptr<VerilatedFstC> tfp_;
    uint64_t period_ps_ = 0;
};

// Root: the model's ___024root class (its complete state); the save/restore
// copy its bytes in place (same object, so its pointers stay valid). This
// relies on how Verilator lays a model out: every signal and trigger of a
// --cc model without --timing is a plain value member of the root object.
// The static checks below catch a changed layout at compile time;
// regress/bridge/snapshot_test.cpp replays edges of every variant against an
// unreplayed twin and fails on a Verilator whose state lives elsewhere.
template <class Model, class Root, class Ports>
class VerilatedPins final : public AxisPins {
    static_assert(std::is_same_v<std::remove_const_t<decltype(std::declval<Model&>().rootp)>, Root*>,
                  "Root must be the model's state object (Model::rootp)");
    static_assert(!std::is_polymorphic_v<Root>, "a polymorphic root object cannot be copied as bytes");
    static_assert(VERILATOR_VERSION_INTEGER >= 5000000,
                  "the byte snapshot is checked for Verilator 5 models (run regress/bridge/snapshot_test)");

  public:
    VerilatedPins(std::string variant, std::size_t in_bytes, std::size_t out_bytes)
        : variant_(std::move(variant)), in_bytes_(in_bytes), out_bytes_(out_bytes), m_(&v_.model()) {
        snapshot_.resize(sizeof(Root));
        reset(2);
    }

    const std::string& variant() const override { return variant_; }
    std::size_t input_bytes() const override { return in_bytes_; }
    std::size_t output_bytes() const override { return out_bytes_; }

    void set_input(bool tvalid, const uint8_t* tdata, uint16_t tuser, bool tlast) override {
        Model& m = *m_;
        constexpr std::size_t join = Ports::kJoinBytes;
        Ports::s_valid(m) = tvalid ? 1 : 0;
        if (tvalid) {
            to_port(Ports::s_data(m), tdata, in_bytes_ - join);
            Ports::s_user(m) = tuser;
            Ports::s_last(m) = tlast ? 1 : 0;
        }
        Ports::set_join(m, tvalid, tvalid ? tdata + (in_bytes_ - join) : nullptr);
    }
    void set_output_ready(bool tready) override { Ports::m_ready(*m_) = tready ? 1 : 0; }
    bool input_ready() override {
        m_->eval();
        return Ports::s_ready(*m_) != 0 && Ports::join_ready(*m_);
    }
    bool output_valid() const override { return Ports::m_valid(*m_) != 0; }
    void read_output(uint8_t* tdata, uint16_t& tuser, bool& tlast) const override {
        const Model& m = *m_;
        from_port(Ports::m_data(m), tdata, out_bytes_);
        tuser = static_cast<uint16_t>(Ports::m_user(m));
        tlast = Ports::m_last(m) != 0;
    }

    void tick(uint64_t edge_ps) override {
        v_.tick(edge_ps, replaying_);  // AxisPins::open_trace says the times
        replaying_ = false;
        ++cycles_;
    }
    void open_trace(const std::string& path, uint64_t period_ps) override { v_.open_trace(path, period_ps); }
    void reset(unsigned cycles) override {
        Model& m = *m_;
        Ports::s_valid(m) = 0;
        Ports::set_join(m, false, nullptr);
        Ports::m_ready(m) = 0;
        m.aresetn = 0;
        for (unsigned i = 0; i < cycles; ++i) v_.edge();
        m.aresetn = 1;
        m.eval();
    }
    uint64_t cycles() const override { return cycles_; }

    void save() override {
        std::memcpy(snapshot_.data(), static_cast<const void*>(m_->rootp), sizeof(Root));
        saved_cycles_ = cycles_;
    }
    void restore() override {
        std::memcpy(static_cast<void*>(m_->rootp), snapshot_.data(), sizeof(Root));
        cycles_ = saved_cycles_;  // the edge is evaluated again, not once more
        replaying_ = true;
    }

  private:
    std::string variant_;
    std::size_t in_bytes_, out_bytes_;
    VerilatedModel<Model> v_;
    Model* m_;  // v_'s model

    std::vector<uint8_t> snapshot_;
    uint64_t cycles_ = 0, saved_cycles_ = 0;
    bool replaying_ = false;
};


}  // namespace mrca::rtl::detail
