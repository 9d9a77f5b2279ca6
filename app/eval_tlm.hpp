// `mrca eval step --impl tlm`: the control step through the timed model. The
// accelerator is elaborated for the robot count of the first line (SystemC
// elaborates once per process); every line must have that many robots. The
// output is the golden step's, plus the step's latency in cycles and ns.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/timed_session.hpp"
#include "tlm/system/trace_recorder.hpp"

namespace mrca::app {

class TimedStepRunner {
  public:
    // units: the pools' unit factories (empty: TLM; --rtl, rtl/bridge/rtl_swap.hpp).
    TimedStepRunner(const golden::ControllerParams& params, const system::ArchitectureConfig& arch,
                    system::UnitFactories units = {});
    // Throws config::ConfigError naming the field.
    std::string eval(const nlohmann::json& line);
    system::TimedSession* session() { return session_.get(); }
    system::TraceRecorder& trace() { return trace_; }

  private:
    golden::ControllerParams params_;
    system::ArchitectureConfig arch_;
    system::UnitFactories units_;
    system::TraceRecorder trace_;
    std::unique_ptr<system::TimedSession> session_;
};

}  // namespace mrca::app
