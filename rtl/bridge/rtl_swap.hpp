// The RTL twins as units of the timed accelerator's pools (docs/bridge.md
// "Swapping RTL into a run"): a system::UnitFactory that
// builds an rtl::RtlUnit over the Verilated variant for the architecture's
// micro-architecture and the run's parameters, instead of the TLM block.
// SystemC only (RtlUnit's header): no Verilator header.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/pool_unit.hpp"

namespace mrca::rtl {

// Blocks swappable into a run, by their --rtl names.
struct ImplChoice {
    bool update_unit_rtl = false;        // "um"
    bool collision_unit_rtl = false;     // "cd"
    bool cordic_rtl = false;             // "cordic": both channels of every CORDIC unit
    bool velocity_selector_rtl = false;  // "vs": the selector with its own CORDIC cores
    bool control_rtl = false;            // "controller,scheduler": rtl/src/scheduler.v holds both
};

// The --rtl names this build can swap, in order (what `all` stands for); the
// help texts list these rather than a copy that could fall behind.
const std::vector<std::string>& rtl_block_names();

// --rtl LIST: comma-separated of um, cd, cordic, vs, controller, scheduler, or
// all. Throws std::invalid_argument with a one-line message starting "--rtl"
// for a name that is unknown or has no RTL twin in this build.
ImplChoice parse_rtl_list(const std::string& list);

// Throws std::invalid_argument (one line, "--rtl um: ...") when the chosen
// blocks have no Verilated variant for these parameters: another
// t_frac_bits / tau / CORDIC parameters, an unknown micro-architecture,
// latency or ii overrides; for vs also an architecture whose selectors
// would contend for CORDIC units (the RTL selector's cores are its own, so
// it matches the TLM timing only where each TLM selector has a CORDIC unit
// to itself: per_robot cordic with at least as many units as selectors);
// for controller,scheduler other controller parameters than each policy's
// defaults, scheduler_cycles other than 2 or controller_cycles other than 1.
// With shared controllers ("controllers": C) also the shape: a Verilated
// scheduler_shared of this policy, C, state_read_cycles, neighbour selection
// and dispatch. The robot count is checked when the
// accelerator is built.
void check_rtl_supported(const ImplChoice& choice, const system::ArchitectureConfig& arch,
                         const golden::ControllerParams& params);

// Throws std::invalid_argument ("--rtl controller,scheduler: 9 robots; ...")
// when the chosen RTL control plane cannot hold n robots (kControlSlots, or
// the shared scheduler's NMax; control_slots).
void check_rtl_robots(const ImplChoice& choice, const system::ArchitectureConfig& arch,
                      const golden::ControllerParams& params, std::size_t n);

// --trace-rtl FILE.fst: every Verilated unit of the run writes its own FST
// file (each model has its own context and is clocked on its own), named
// FILE's stem + "." + the unit's instance name + ".fst".
class RtlWaveforms {
  public:
    // Throws std::invalid_argument ("--trace-rtl FILE: ...") unless FILE ends in .fst.
    explicit RtlWaveforms(const std::string& path);
    // The file for one unit; remembered for files().
    std::string file_for(const std::string& instance);
    const std::vector<std::string>& files() const { return files_; }

  private:
    std::string stem_;
    std::vector<std::string> files_;
};

// The factories for the accelerator (empty for a TLM block); with waves,
// every RTL unit traces into its file.
system::UnitFactories rtl_unit_factories(const ImplChoice& choice, std::shared_ptr<RtlWaveforms> waves = nullptr);

}  // namespace mrca::rtl
