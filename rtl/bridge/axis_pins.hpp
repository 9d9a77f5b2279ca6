// The pins of one Verilated AXI4-Stream block, behind a pure C++ interface
// (no SystemC, no Verilator headers), so that the SystemC transactor
// (rtl_unit.hpp) never meets a --cc model header: including <systemc> before
// a Verilated header fails on sc_time_stamp (docs/design.md, Toolchain). Each
// block's adapter (update_unit_pins.cpp, collision_unit_pins.cpp, ...) includes
// its Verilated models and implements this interface for them.
//
// A block here has one input channel (s_axis_<chan>) and one output channel
// (m_axis_<chan>), each with TVALID/TREADY/TDATA/TUSER/TLAST. TDATA is the
// byte vector of axis_fields.hpp: byte 0 holds TDATA[7:0].
//
// Use, once per rising edge of aclk:
//   set_input(...); set_output_ready(true);   drive the inputs of the cycle
//   bool took = input_ready();                s_tready before the edge
//   tick();                                   the rising edge
//   if (output_valid()) read_output(...);     the registered output after it
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tlm/protocol/axis_fields.hpp"

namespace mrca::rtl {

class AxisPins {
  public:
    virtual ~AxisPins() = default;

    virtual const std::string& variant() const = 0;  // e.g. "update_unit iterative TFracBits=0"
    virtual std::size_t input_bytes() const = 0;     // TDATA bytes of the input channel
    virtual std::size_t output_bytes() const = 0;    // TDATA bytes of the output channel

    // Drives s_axis_*; tdata holds input_bytes() bytes (ignored when !tvalid:
    // the previous TDATA stays on the pins).
    virtual void set_input(bool tvalid, const uint8_t* tdata, uint16_t tuser, bool tlast) = 0;
    virtual void set_output_ready(bool tready) = 0;  // m_axis_*_tready
    // s_axis_*_tready as the current inputs and state give it (settles the
    // combinational logic first).
    virtual bool input_ready() = 0;
    virtual bool output_valid() const = 0;  // m_axis_*_tvalid
    // m_axis_*_tdata (output_bytes() bytes), _tuser, _tlast.
    virtual void read_output(uint8_t* tdata, uint16_t& tuser, bool& tlast) const = 0;

    // One rising edge of aclk (and the falling edge after it), at time
    // edge_ps (simulated picoseconds; used by the waveform only).
    virtual void tick(uint64_t edge_ps = 0) = 0;
    // Synchronous reset: aresetn low over `cycles` edges, inputs idle. Not
    // counted in cycles().
    virtual void reset(unsigned cycles = 2) = 0;
    // Rising edges simulated since construction, reset excluded.
    virtual uint64_t cycles() const = 0;

    // The whole model state, saved before an edge and restored to evaluate
    // that edge again with other inputs (rtl_unit.cpp, "late arrivals").
    virtual void save() = 0;
    virtual void restore() = 0;

    // Dumps the model's signals to an FST file from now on (--trace-rtl):
    // per edge at time t, the inputs with aclk low at t - period/2 and the
    // state after the edge at t; an edge evaluated again (restore()) at t + 1
    // and t + 2 ps. Idle time, when the transactor does not clock the model,
    // shows aclk high. Throws std::runtime_error when the file cannot be opened.
    virtual void open_trace(const std::string& path, uint64_t period_ps) = 0;

    // Operations on cores inside the block since construction (the
    // selector's CORDIC calls, for the step counters); 0 for the others.
    virtual uint64_t inner_operations() const { return 0; }
};

// The built variants of each block. Throw std::invalid_argument naming the
// variants that exist when the requested one was not built (rtl/variants.cmake
// verilates one model per parameter set).
//   micro_architecture: "iterative" or "pipelined" (tlm/system/architecture.hpp)
std::unique_ptr<AxisPins> make_update_unit_pins(const std::string& micro_architecture, unsigned t_frac_bits);
// policy: "thesis" or "rvo"; tau_q8_8: the horizon, raw Q8.8 seconds.
// stages: the pipelined unit's register stages (collision_unit.stages).
std::unique_ptr<AxisPins> make_collision_unit_pins(const std::string& micro_architecture, const std::string& policy,
                                                   unsigned tau_q8_8, unsigned stages = 6);

}  // namespace mrca::rtl

namespace mrca::golden {
struct ControllerParams;
struct CordicParams;
struct VelocitySelectorParams;
}  // namespace mrca::golden

namespace mrca::rtl {
// The CORDIC variants exist for the default CordicParams only.
bool cordic_rtl_built(const golden::CordicParams& p);
// One function of the CORDIC (rotate: true); micro_architecture "parallel"
// or "word_serial" (tlm/system/architecture.hpp), rotations_per_stage the
// parallel one's micro-rotations per register stage.
std::unique_ptr<AxisPins> make_cordic_pins(bool rotate, const std::string& micro_architecture,
                                           const golden::CordicParams& p, unsigned rotations_per_stage = 1);
// The selector with its own CORDIC cores of the given micro-architecture.
std::unique_ptr<AxisPins> make_velocity_selector_pins(const std::string& cordic_micro_architecture,
                                                      const golden::VelocitySelectorParams& p,
                                                      const golden::CordicParams& cordic,
                                                      unsigned rotations_per_stage = 1);

// The pins of a block for a micro-architecture name (for the selector: its
// CORDIC's) and the parameters the RTL is built with (t_frac_bits; policy
// and tau; CORDIC and selector parameters; the CORDIC's, also the
// selector's, rotations per stage; the pipelined collision unit's stages).
// Throws std::invalid_argument for an unbuilt variant.
std::unique_ptr<AxisPins> make_pins(axis::Unit block, const std::string& micro_architecture,
                                    const golden::ControllerParams& params, unsigned cordic_rotations_per_stage = 1,
                                    unsigned cd_stages = 6);
}  // namespace mrca::rtl
