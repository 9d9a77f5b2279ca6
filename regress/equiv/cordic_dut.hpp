// A Verilated `cordic` (rtl/src/cordic.v) behind one small interface, so the
// tests drive every parameter set through the same code. No SystemC: the
// models are Verilator --cc models, one VerilatedContext each.
#pragma once

#include <cstdint>
#include <memory>

#include <verilated.h>

namespace mrca::equiv {

// Pins driven by the testbench, sampled at the next rising edge of aclk.
struct CordicPinsIn {
    bool cart_valid = false;
    uint32_t cart_data = 0;  // [15:0] x, [31:16] y
    uint16_t cart_user = 0;
    bool cart_last = false;
    bool phase_valid = false;
    uint16_t phase_data = 0;
    bool dout_ready = false;
};

// Pins seen before the rising edge (after the inputs settled).
struct CordicPinsOut {
    bool cart_ready = false;
    bool phase_ready = false;
    bool dout_valid = false;
    uint64_t dout_data = 0;  // 40 bits: [15:0], [31:16], [32] overflow
    uint16_t dout_user = 0;
    bool dout_last = false;
};

class CordicDut {
  public:
    virtual ~CordicDut() = default;
    // Clock low: drive the inputs, settle, read the outputs.
    virtual CordicPinsOut settle(const CordicPinsIn& in) = 0;
    // Rising edge of aclk (the inputs of the last settle() are sampled).
    virtual void rise() = 0;
    // Drive aresetn (true: reset asserted, i.e. aresetn = 0).
    virtual void set_reset(bool asserted) = 0;
};

template <class V>
class VerilatedCordic final : public CordicDut {
  public:
    // Every register starts random (the model is Verilated with
    // --x-initial unique), so every test also proves the reset.
    VerilatedCordic() : ctx_(make_context()), m_(std::make_unique<V>(ctx_.get(), "cordic")) {
        m_->aclk = 0;
        m_->aresetn = 0;
        m_->eval();
    }
    ~VerilatedCordic() override { m_->final(); }

    CordicPinsOut settle(const CordicPinsIn& in) override {
        m_->aclk = 0;
        m_->s_axis_cartesian_tvalid = in.cart_valid;
        m_->s_axis_cartesian_tdata = in.cart_data;
        m_->s_axis_cartesian_tuser = in.cart_user;
        m_->s_axis_cartesian_tlast = in.cart_last;
        m_->s_axis_phase_tvalid = in.phase_valid;
        m_->s_axis_phase_tdata = in.phase_data;
        m_->m_axis_dout_tready = in.dout_ready;
        m_->eval();
        CordicPinsOut out;
        out.cart_ready = m_->s_axis_cartesian_tready != 0;
        out.phase_ready = m_->s_axis_phase_tready != 0;
        out.dout_valid = m_->m_axis_dout_tvalid != 0;
        out.dout_data = static_cast<uint64_t>(m_->m_axis_dout_tdata);
        out.dout_user = static_cast<uint16_t>(m_->m_axis_dout_tuser);
        out.dout_last = m_->m_axis_dout_tlast != 0;
        return out;
    }
    void rise() override {
        m_->aclk = 1;
        m_->eval();
        m_->aclk = 0;
        m_->eval();
    }
    void set_reset(bool asserted) override { m_->aresetn = asserted ? 0 : 1; }

  private:
    static std::unique_ptr<VerilatedContext> make_context() {
        auto ctx = std::make_unique<VerilatedContext>();
        ctx->randReset(2);
        ctx->randSeed(1);  // reproducible
        return ctx;
    }

    std::unique_ptr<VerilatedContext> ctx_;
    std::unique_ptr<V> m_;
};

}  // namespace mrca::equiv
