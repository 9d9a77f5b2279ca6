// --rtl LIST and --trace-rtl FILE.fst of mrca run, accel and eval step: which
// blocks run as their Verilated twins, and where their waveforms go.
#pragma once

#include <memory>
#include <string>

#include "rtl/bridge/rtl_swap.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/architecture.hpp"

namespace mrca::app {

struct RtlSwap {
    rtl::ImplChoice choice;
    std::shared_ptr<rtl::RtlWaveforms> waves;  // null: no --trace-rtl
    system::ArchitectureConfig arch;           // the run's (the control plane's shape)
    golden::ControllerParams params;
    system::UnitFactories factories() const { return rtl::rtl_unit_factories(choice, waves); }
    // "N RTL waveforms: FIRST ..." for the command's closing lines ("" without --trace-rtl).
    std::string waves_written() const;
    // Throws UsageError when the RTL control plane cannot hold n robots.
    void check_robots(std::size_t n) const;
};

// --trace-rtl FILE.fst alone (null for ""). Throws UsageError.
std::shared_ptr<rtl::RtlWaveforms> load_waveforms(const std::string& trace_rtl);

// The --rtl names this build swaps (rtl::rtl_block_names()), for the help
// texts: "um, cd, ..., scheduler", the last joined by `last_separator`.
std::string rtl_names_text(const std::string& last_separator = ", ");

// The help of --beat-level (mrca run, mrca accel): the simulation's fidelity
// switch, not the design's.
inline std::string beat_level_help() {
    return "Put every beat of the private pools through the 4-phase protocol too (by default they are timed in "
           "closed form: the same cycles, commands, report and trace, faster; docs/timing.md)";
}

// list "" : all TLM. Throws UsageError with one line naming the option.
RtlSwap load_rtl_swap(const std::string& list, const std::string& trace_rtl, const system::ArchitectureConfig& arch,
                      const golden::ControllerParams& params);

}  // namespace mrca::app
