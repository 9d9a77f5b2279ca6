// The scheduler (the thesis' top module): takes one control step from the
// world port, runs the target checker, starts every robot's controller
// (each first predicts its robot on an update unit), waits for all of them
// and answers with every robot's command. A step that does not finish within
// the watchdog reports itself (SC_REPORT_WARNING, error response, counted)
// instead of hanging the simulation; its controllers are then stuck, so
// every later step is refused with an error response.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/threaded_target.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/control_plane.hpp"
#include "tlm/system/robot_controller.hpp"

namespace mrca::system {

class Scheduler : public protocol::ThreadedTarget {
  public:
    Scheduler(const sc_core::sc_module_name& name, const golden::ControllerParams& params,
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
    std::vector<RobotController*> controllers_;
    StepContext ctx_;
    std::vector<StepRecord> steps_;
    uint64_t watchdog_trips_ = 0;
    std::function<uint64_t()> selector_cordic_calls_;
};

}  // namespace mrca::system
