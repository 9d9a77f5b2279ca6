// Area of an RTL block through Yosys, as `mrca synth BLOCK` reports it
// (app/synth.cpp), for other commands: `mrca spec` puts it in its datasheets.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/architecture.hpp"

namespace mrca::app {

struct AreaRequest {
    std::string yosys = "yosys";
    std::string target = "xilinx";  // synth_xilinx (7-series cells) or synth_ice40
    std::string cache_dir;          // "": no cache
    unsigned slots = 8;             // the scheduler's controllers, neighbour_select's NMax
};

// One JSON object per synthesised module of `block` (update_unit,
// collision_unit, cordic_translate, cordic_rotate, velocity_selector,
// robot_controller, scheduler, neighbour_select, ...): block, parameters, lut,
// ff, dsp, bram, cells. Throws UsageError when Yosys fails. Safe to call from
// several threads at once.
nlohmann::ordered_json synth_area(const std::string& block, const golden::ControllerParams& p,
                                  const system::ArchitectureConfig& a, const AreaRequest& r);

// rtl/src/robot_controller.v's parameters from the run's (NMax = slots); the
// scheduler's and the accelerator top's lists begin with them.
std::vector<std::pair<std::string, long>> controller_params(const golden::ControllerParams& p, unsigned slots);

// `yosys -V`, e.g. "Yosys 0.23 (git sha1 ...)"; throws UsageError when it cannot run.
std::string synth_tool_version(const std::string& yosys);

}  // namespace mrca::app
