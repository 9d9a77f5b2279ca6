// Runs control steps through the timed accelerator from ordinary code
// (`mrca eval step --impl tlm`, `mrca accel`): elaborates an accelerator and
// a driver on its world port once, then each step() simulates until that
// step's response arrives. Simulated time runs on between steps; a step can
// be issued at a later time (the control period) with step_at().
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/accelerator.hpp"

namespace mrca::system {

struct StepOutcome {
    golden::StepResult result;
    uint64_t latency_cycles = 0;      // request to response, accelerator clock cycles
    sc_core::sc_time issued, answered;
    bool ok = true;                   // false: the step failed (watchdog, bad size)
};

class TimedSession {
  public:
    // Several sessions may live in one process if all are built before the
    // first step; `name` keeps their modules apart.
    TimedSession(std::size_t robots, const golden::ControllerParams& params, const ArchitectureConfig& arch,
                 TraceRecorder* trace = nullptr, const std::string& name = "accelerator",
                 const UnitFactories& units = {});
    ~TimedSession();

    StepOutcome step(const std::vector<golden::RobotState>& robots);
    // Issues the step at simulated time `at` (not before the previous response).
    StepOutcome step_at(const std::vector<golden::RobotState>& robots, const sc_core::sc_time& at);

    Accelerator& accelerator();

  private:
    class Driver;
    std::unique_ptr<Accelerator> accelerator_;
    std::unique_ptr<Driver> driver_;
};

}  // namespace mrca::system
