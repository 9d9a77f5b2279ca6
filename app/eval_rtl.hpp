// `mrca eval um|cd|cordic|vs --impl rtl`: each input line goes through the block's
// Verilated RTL (rtl/src) behind the generic AT transactor (rtl/bridge,
// docs/bridge.md), in a small SystemC session: a TimedInitiator sends the
// packed beat to an RtlUnit, which clocks the model until the result comes
// out. The output line is the golden line plus "cycles": the latency
// observed at the pins (input handshake edge to output TVALID edge).
// The micro-architecture is the architecture's (default or --arch).
// `mrca eval nbr --impl rtl`: each line is one packet through the Verilated
// neighbour_select, clocked at its pins (rtl/bridge/neighbour_select_pins.hpp);
// the output line is the golden line plus "cycles" (the packet's latency:
// first beat's edge to the last list's TVALID, n^2 + n + 2) and "ii_cycles"
// (to the edge that may take the next packet's first beat, n^2 + n + 4).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rtl/bridge/neighbour_select_pins.hpp"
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
    std::string eval_nbr(const nlohmann::json& line);
    std::string block_;
    golden::ControllerParams params_;
    std::vector<std::unique_ptr<Session>> sessions_;  // one per model (cordic: translate, rotate)
    std::unique_ptr<rtl::NeighbourSelectPins> nbr_;    // nbr: the packet block
};

}  // namespace mrca::app
