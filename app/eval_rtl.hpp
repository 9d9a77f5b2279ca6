// `mrca eval um|cd|cordic|vs --impl rtl`: each input line goes through the block's
// Verilated RTL (rtl/src) behind the generic AT transactor (rtl/bridge,
// docs/bridge.md), in a small SystemC session: a TimedInitiator sends the
// packed beat to an RtlUnit, which clocks the model until the result comes
// out. The output line is the golden line plus "cycles": the latency
// observed at the pins (input handshake edge to output TVALID edge).
// The micro-architecture is the architecture's (default or --arch).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rtl/bridge/rtl_swap.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/architecture.hpp"

namespace mrca::app {

class RtlBlockRunner {
  public:
    // Blocks with an RTL in this build.
    static bool supports(const std::string& block);

    // Elaborates the session (once per process). Throws UsageError when the
    // block, its micro-architecture or its parameters have no built RTL.
    // waves: --trace-rtl (may be null).
    RtlBlockRunner(const std::string& block, const golden::ControllerParams& params,
                   const system::ArchitectureConfig& arch, rtl::RtlWaveforms* waves = nullptr);
    ~RtlBlockRunner();
    // Throws config::ConfigError naming the field.
    std::string eval(const nlohmann::json& line);

  private:
    class Session;
    std::string block_;
    golden::ControllerParams params_;
    std::vector<std::unique_ptr<Session>> sessions_;  // one per model (cordic: translate, rotate)
};

}  // namespace mrca::app
