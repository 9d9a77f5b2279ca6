// The pins of a Verilated scheduler (rtl/src/scheduler.v, a controller per
// robot, or rtl/src/scheduler_shared.v, C controllers sharing the robots
// through a state memory) behind a pure C++ interface, as AxisPins is for
// one unit: no SystemC and no Verilator in this header (axis_pins.hpp says
// why). Slot r's five unit channels (robot r's, or controller r's) are
// indexed by system::ControlChannel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/control_channel.hpp"

namespace mrca::rtl {

using system::ControlChannel;
using system::kControlChannelCount;

class ControlPins {
  public:
    virtual ~ControlPins() = default;

    virtual const std::string& variant() const = 0;
    virtual std::size_t slots() const = 0;  // NMax: robots the model can hold
    // The channel slots a step of n robots uses: n (a controller per robot)
    // or min(C, n) (controller c serves robots c, c + C, ...).
    virtual std::size_t channel_slots(std::size_t n) const = 0;

    // s_axis_step: n robots' state bytes (system::kStateBytes each), to be
    // taken at the next edge (the step's edge A). The shared scheduler takes
    // a beat per robot: its first n - 1 are clocked in here, at edges before
    // A that neither model counts (edge_ps: A's time, for waveforms).
    virtual void set_step(bool tvalid, const uint8_t* states, std::size_t n, uint64_t edge_ps) = 0;
    virtual bool step_ready() = 0;
    // m_axis_commands: valid from the edge the step's latency ends at.
    virtual bool commands_valid() const = 0;
    // Takes the commands: n robots' command bytes (system::kCommandBytes
    // each) and TUSER (predictions that overflowed), clocking the handshake
    // edge(s) from edge_ps on, period_ps apart (one edge, or one per robot
    // for the shared scheduler's stream); the scheduler is idle after them.
    virtual void take_commands(uint8_t* commands, std::size_t n, uint16_t& overflows, uint64_t edge_ps,
                               uint64_t period_ps) = 0;

    // Slot r's request channel towards the units of port p.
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

// Robots the verilated schedulers with a controller per robot hold (their NMax).
constexpr std::size_t kControlSlots = 8;

// Empty when these parameters are the ones verilated (rtl/variants.cmake:
// the defaults of each policy, and for a controller per robot a built
// neighbour selection); else what differs, naming the field.
std::string control_params_difference(const golden::ControllerParams& p, const system::ArchitectureConfig& arch);

// With shared controllers (arch.controllers > 0): empty when a Verilated
// scheduler_shared has this policy, C = arch.controllers, ReadCycles =
// arch.state_read_cycles, the neighbour selection (k, radius, lanes or grid),
// the dispatch and room for n robots (0: any n); else what differs, naming
// the key. (rtl/bridge/scheduler_shared_pins.cpp)
std::string shared_control_difference(const golden::ControllerParams& p, const system::ArchitectureConfig& arch,
                                      std::size_t n);
// The robots the chosen control plane holds: kControlSlots, or the largest
// NMax of the shared schedulers with this shape.
std::size_t control_slots(const golden::ControllerParams& p, const system::ArchitectureConfig& arch);

// The Verilated scheduler for this policy and architecture, for n robots
// (the parameters must pass control_params_difference and, with shared
// controllers, shared_control_difference; std::invalid_argument otherwise).
std::unique_ptr<ControlPins> make_control_pins(const golden::ControllerParams& p,
                                               const system::ArchitectureConfig& arch, std::size_t n);
std::unique_ptr<ControlPins> make_shared_control_pins(const golden::ControllerParams& p,
                                                      const system::ArchitectureConfig& arch, std::size_t n);

}  // namespace mrca::rtl
