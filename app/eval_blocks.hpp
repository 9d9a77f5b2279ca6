// The blocks `mrca eval` can evaluate: each turns one parsed input object
// into one output line (docs/eval.md has the fields and formats).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/json_line.hpp"
#include "tlm/golden/neighbour_select.hpp"
#include "tlm/golden/robot_controller.hpp"
#include "tlm/protocol/axis_fields.hpp"

namespace mrca::app {

// Throws mrca::config::ConfigError naming the offending field.
using BlockFn = std::string (*)(const nlohmann::json& in, const golden::ControllerParams& p);

struct Block {
    const char* name;
    const char* summary;  // one line for --help
    BlockFn golden;       // the bit-exact golden model
};

// um, cd, cordic, vs, step, nbr; nullptr for an unknown name.
const Block* find_block(const std::string& name);
// Names for the --help text and CLI11's check, in order.
std::vector<std::string> block_names();
std::string blocks_help();

// The `um` and `cd` blocks' input fields and output lines, shared with the
// RTL runner (app/eval_rtl.cpp). Throw ConfigError naming the field.
golden::UpdateUnitIn um_input(const nlohmann::json& in);
golden::CollisionUnitIn cd_input(const nlohmann::json& in);
JsonLine um_output(const golden::UpdateUnitOut& o);
JsonLine cd_output(const golden::CollisionUnitOut& o);

// The `cordic` and `vs` blocks' input fields and output lines, likewise.
struct CordicInput {
    bool rotate = false;  // "mode": "rotate" (else "translate")
    axis::CordicTranslateIn translate;
    axis::CordicRotateIn rotation;
};
CordicInput cordic_input(const nlohmann::json& in);
JsonLine cordic_output(const golden::CordicTranslateOut& o);
JsonLine cordic_output(const golden::CordicRotateOut& o);
golden::VelocitySelectorIn vs_input(const nlohmann::json& in, const golden::ControllerParams& p);
JsonLine vs_output(const golden::VelocitySelectorOut& o, const golden::ControllerParams& p);

// The `step` block's input and output, shared with the timed model's runner
// (app/eval_tlm.cpp). Throws ConfigError naming the field.
std::vector<golden::RobotState> step_input(const nlohmann::json& in);
nlohmann::ordered_json step_output(const golden::StepResult& r);

// The `nbr` block's input (robot positions) and output (every robot's
// neighbour list). Throws ConfigError naming the field.
std::vector<golden::NeighbourPosition> nbr_input(const nlohmann::json& in);
nlohmann::ordered_json nbr_output(const std::vector<golden::NeighbourList>& lists);

// Most robots one `step` (or `nbr`) line may hold: a bound, so that one line (whose cost
// grows with the square of the robot count) cannot stall a regression.
constexpr std::size_t kMaxRobots = 1024;

}  // namespace mrca::app
