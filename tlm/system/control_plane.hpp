// The accelerator's control plane: the scheduler (port towards the world)
// and the robot controllers (one per robot, or C shared ones), as one
// replaceable piece. The TLM one is
// tlm/system/scheduler + robot_controller; the RTL one is the Verilated
// rtl/src/scheduler.v (which contains the controllers) behind
// rtl/bridge/rtl_control_plane. Either way each controller has five
// initiator ports towards the unit pools, which the accelerator binds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/memory_manager.hpp"
#include "tlm/protocol/threaded_target.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/control_channel.hpp"

namespace mrca::system {

struct StepRecord {
    uint64_t latency_cycles = 0;
    golden::StepCounters counters;
    bool completed = true;  // false: the watchdog fired
};

// What both control planes (`who`: the module's name) do with a step
// transaction. refuse_step: a request of the wrong size (warning, burst
// error) or any step after a watchdog trip (generic error) is answered at
// once; true if it was. watchdog_trip: records the step that did not finish
// within watchdog_cycles (warning, generic error). count_commands: the step
// counters its commands carry.
bool refuse_step(const char* who, tlm::tlm_generic_payload& gp, std::size_t robots, uint64_t watchdog_trips);
void watchdog_trip(const char* who, tlm::tlm_generic_payload& gp, std::vector<StepRecord>& steps,
                   uint64_t latency_cycles, uint64_t watchdog_cycles);
void count_commands(const std::vector<golden::RobotCommand>& commands, golden::StepCounters& k);

// A shared controller's share of the work (the architecture's "controllers").
struct ControllerStats {
    std::string instance;
    uint64_t robots = 0;          // robot control steps it ran, over all steps
    sc_core::sc_time busy;        // from its first robot after the barrier to its last command, summed
};

class ControlPlane {
  public:
    virtual ~ControlPlane() = default;
    // The world port: one step per transaction (step_payload.hpp).
    virtual protocol::ThreadedTarget& target() = 0;
    // Controller i's initiator towards the pool of channel c (controller i
    // is robot i's unless the architecture shares controllers).
    virtual tlm::tlm_initiator_socket<>& port(std::size_t controller, ControlChannel c) = 0;
    // The controllers: one per robot, or the architecture's shared ones.
    virtual std::size_t controllers() const = 0;
    virtual const std::vector<StepRecord>& steps() const = 0;
    virtual uint64_t watchdog_trips() const = 0;
    // The CORDIC calls made inside the velocity selectors (the top module
    // sums its selectors), added to each step's cordic_ops.
    virtual void set_selector_cordic_calls(std::function<uint64_t()> f) = 0;
    // "tlm", or "rtl" and the Verilated variant.
    virtual std::string impl() const = 0;
    // Per controller, when the architecture shares them; else empty.
    virtual std::vector<ControllerStats> controller_stats() const { return {}; }
};

using ControlFactory = std::function<std::unique_ptr<ControlPlane>(
    std::size_t robots, const golden::ControllerParams& params, const ArchitectureConfig& arch,
    protocol::MemoryManager* mm)>;

// The TLM control plane (Scheduler + RobotControllers).
std::unique_ptr<ControlPlane> make_tlm_control_plane(std::size_t robots, const golden::ControllerParams& params,
                                                     const ArchitectureConfig& arch, protocol::MemoryManager* mm);

}  // namespace mrca::system
