// The pins of the Verilated scheduler (rtl/src/scheduler.v, which holds the
// robot controllers) behind a pure C++ interface, as AxisPins is for one
// unit: no SystemC and no Verilator in this header (axis_pins.hpp says why).
// Robot r's five unit channels are indexed by system::ControlChannel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/control_channel.hpp"

namespace mrca::rtl {

using system::ControlChannel;
using system::kControlChannelCount;

class ControlPins {
  public:
    virtual ~ControlPins() = default;

    virtual const std::string& variant() const = 0;
    virtual std::size_t slots() const = 0;  // NMax: robots the model can hold

    // s_axis_step: n robots' state bytes (system::kStateBytes each).
    virtual void set_step(bool tvalid, const uint8_t* states, std::size_t n) = 0;
    virtual bool step_ready() = 0;
    // m_axis_commands: n robots' command bytes (system::kCommandBytes each)
    // and TUSER (predictions that overflowed).
    virtual bool commands_valid() const = 0;
    virtual void read_commands(uint8_t* commands, std::size_t n, uint16_t& overflows) const = 0;
    virtual void set_commands_ready(bool tready) = 0;

    // Robot r's request channel towards the units of port p.
    virtual std::size_t request_bytes(ControlChannel p) const = 0;
    virtual std::size_t result_bytes(ControlChannel p) const = 0;
    virtual bool request_valid(std::size_t r, ControlChannel p) const = 0;
    virtual void read_request(std::size_t r, ControlChannel p, uint8_t* tdata, uint16_t& tuser, bool& tlast) const = 0;
    virtual void set_request_ready(std::size_t r, ControlChannel p, bool tready) = 0;
    // ... and its result channel.
    virtual void set_result(std::size_t r, ControlChannel p, bool tvalid, const uint8_t* tdata) = 0;
    virtual bool result_ready(std::size_t r, ControlChannel p) = 0;

    // One rising edge at edge_ps (the time, for waveforms).
    virtual void tick(uint64_t edge_ps) = 0;
    virtual void open_trace(const std::string& path, uint64_t period_ps) = 0;
    virtual uint64_t cycles() const = 0;
};

// Robots the verilated schedulers hold (their NMax).
constexpr std::size_t kControlSlots = 8;

// Empty when these parameters are the ones verilated (rtl/variants.cmake:
// the defaults of each policy); else what differs, naming the field.
std::string control_params_difference(const golden::ControllerParams& p);

// The Verilated scheduler for this policy (the parameters must pass
// control_params_difference; std::invalid_argument otherwise).
std::unique_ptr<ControlPins> make_control_pins(const golden::ControllerParams& p);

}  // namespace mrca::rtl
