#include <stdexcept>
#include "app/eval_tlm.hpp"

#include "app/eval_blocks.hpp"
#include "tlm/config/json_fields.hpp"

namespace mrca::app {

TimedStepRunner::TimedStepRunner(const golden::ControllerParams& params, const system::ArchitectureConfig& arch,
                                 system::UnitFactories units)
    : params_(params), arch_(arch), units_(std::move(units)) {}

std::string TimedStepRunner::eval(const nlohmann::json& line) {
    const std::vector<golden::RobotState> robots = step_input(line);
    if (!session_) {
        try {
            session_ = std::make_unique<system::TimedSession>(robots.size(), params_, arch_, &trace_, "accelerator", units_);
        } catch (const std::invalid_argument& e) {  // e.g. more robots than the RTL scheduler holds
            throw config::ConfigError("robots", e.what());
        }
    }
    const std::size_t n = session_->accelerator().robots();
    if (robots.size() != n)
        throw config::ConfigError("robots", "this run's accelerator was elaborated for " + std::to_string(n) +
                                                " robots (line 1), this line has " + std::to_string(robots.size()));
    const system::StepOutcome o = session_->step(robots);
    if (!o.ok)
        throw config::ConfigError("", "the timed step did not complete (watchdog after " +
                                          std::to_string(arch_.watchdog_cycles) + " cycles)");
    nlohmann::ordered_json out = step_output(o.result);
    out["cycles"] = o.latency_cycles;
    out["latency_ns"] = static_cast<double>(o.latency_cycles) * arch_.clock_ns;
    return out.dump();
}

}  // namespace mrca::app
