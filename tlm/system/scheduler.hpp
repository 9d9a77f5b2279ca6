// The scheduler (the thesis' top module): takes one control step from the
// world port, runs the target checker (and, when the parameters select
// neighbours, streams the robots' positions through the neighbour-selection
// block, blocks::NeighbourSelect, at the same time), starts every robot's controller
// (each first predicts its robot on an update unit), waits for all of them
// and answers with every robot's command. A step that does not finish within
// the watchdog reports itself (SC_REPORT_WARNING, error response, counted)
// instead of hanging the simulation; its controllers are then stuck, so
// every later step is refused with an error response.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "tlm/blocks/neighbour_select.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/threaded_target.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/control_plane.hpp"
#include "tlm/system/robot_controller.hpp"

namespace mrca::system {

class Scheduler : public protocol::ThreadedTarget {
  public:
    // Throws config::ConfigError when the parameters select neighbours the
    // block cannot hold (max_neighbours "all" or above its 8 slots).
    // controllers: one per robot, or the architecture's shared ones.
    Scheduler(const sc_core::sc_module_name& name, std::size_t robots, const golden::ControllerParams& params,
              const ArchitectureConfig& arch, std::vector<RobotController*> controllers);

    const std::vector<StepRecord>& steps() const { return steps_; }
    uint64_t watchdog_trips() const { return watchdog_trips_; }
    // The controllers count their own unit operations; the CORDIC calls made
    // inside the velocity selectors are read from this counter (the top
    // module sums its selectors).
    void set_selector_cordic_calls(std::function<uint64_t()> f) { selector_cordic_calls_ = std::move(f); }

  private:
    void serve(tlm::tlm_generic_payload& gp) override;

    golden::ControllerParams params_;
    ArchitectureConfig arch_;
    sc_core::sc_time clock_;
    std::size_t robots_;
    std::vector<RobotController*> controllers_;
    StepContext ctx_;
    std::vector<StepRecord> steps_;
    uint64_t watchdog_trips_ = 0;
    std::function<uint64_t()> selector_cordic_calls_;
    // Neighbour selection (only when params select neighbours): the block
    // and the scheduler's port to it. The controllers compute the same lists
    // (golden::robot_controller); the block's transaction is their timing.
    std::unique_ptr<protocol::TimedInitiator> nbr_port_;
    std::unique_ptr<blocks::NeighbourSelect> nbr_;
};

}  // namespace mrca::system
