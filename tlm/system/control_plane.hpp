// The accelerator's control plane: the scheduler (port towards the world)
// and the N robot controllers, as one replaceable piece. The TLM one is
// tlm/system/scheduler + robot_controller; the RTL one is the Verilated
// rtl/src/scheduler.v (which contains the controllers) behind
// rtl/bridge/rtl_control_plane. Either way each robot has five initiator
// ports towards the unit pools, which the accelerator binds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <tlm>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/memory_manager.hpp"
#include "tlm/protocol/threaded_target.hpp"
#include "tlm/system/architecture.hpp"

namespace mrca::system {

// A robot controller's unit channels.
enum class ControlChannel { um, cd, vs, translate, rotate };
constexpr ControlChannel kControlChannels[] = {ControlChannel::um, ControlChannel::cd, ControlChannel::vs,
                                               ControlChannel::translate, ControlChannel::rotate};
const char* to_string(ControlChannel c);

struct StepRecord {
    uint64_t latency_cycles = 0;
    golden::StepCounters counters;
    bool completed = true;  // false: the watchdog fired
};

// What both control planes do with a step transaction: the bytes it must
// have (empty if right, else the warning naming them), and the counters its
// commands carry.
std::string step_request_problem(std::size_t data_bytes, std::size_t robots);
void count_commands(const std::vector<golden::RobotCommand>& commands, golden::StepCounters& k);

class ControlPlane {
  public:
    virtual ~ControlPlane() = default;
    // The world port: one step per transaction (step_payload.hpp).
    virtual protocol::ThreadedTarget& target() = 0;
    // Robot i's initiator towards the pool of channel c.
    virtual tlm::tlm_initiator_socket<>& port(std::size_t robot, ControlChannel c) = 0;
    virtual const std::vector<StepRecord>& steps() const = 0;
    virtual uint64_t watchdog_trips() const = 0;
    // The CORDIC calls made inside the velocity selectors (the top module
    // sums its selectors), added to each step's cordic_ops.
    virtual void set_selector_cordic_calls(std::function<uint64_t()> f) = 0;
    // "tlm", or "rtl" and the Verilated variant.
    virtual std::string impl() const = 0;
};

using ControlFactory = std::function<std::unique_ptr<ControlPlane>(
    std::size_t robots, const golden::ControllerParams& params, const ArchitectureConfig& arch,
    protocol::MemoryManager* mm)>;

// The TLM control plane (Scheduler + RobotControllers).
std::unique_ptr<ControlPlane> make_tlm_control_plane(std::size_t robots, const golden::ControllerParams& params,
                                                     const ArchitectureConfig& arch, protocol::MemoryManager* mm);

}  // namespace mrca::system
