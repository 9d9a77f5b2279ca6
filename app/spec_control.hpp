// The control plane of `mrca spec` (docs/spec.md "The control plane"): the
// accelerator top (rtl/src/accelerator.v) over whole control steps, its
// datasheet, golden step vectors with the TLM's step latency, and a
// self-checking Verilog-2005 testbench. app/spec.cpp calls it through the
// hooks below and lends it its helpers (ports through Yosys, file writing).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/architecture.hpp"

namespace mrca::app::spec {

// ---- app/spec.cpp's helpers, lent ----------------------------------------------
struct RtlPort {
    std::string name, direction;
    unsigned width = 0;
};
// The module's ports as Yosys reads them (app/spec.cpp rtl_ports).
std::vector<RtlPort> read_ports(const std::string& yosys, const std::filesystem::path& rtl, const std::string& module,
                                const std::filesystem::path& tmp);
void write_text(const std::filesystem::path& p, const std::string& text);
// TDATA bytes (byte 0 = bits 7:0) as one hex word, most significant digit first.
std::string hex_bytes(const uint8_t* d, std::size_t n);

// ---- the control plane ---------------------------------------------------------------
struct ControlOptions {
    std::filesystem::path out, rtl;  // the package, its rtl/ copy
    std::string yosys;
    golden::ControllerParams params;
    system::ArchitectureConfig arch;
    unsigned robots = 8;  // NMax
    unsigned steps = 1000;
    uint64_t seed = 1;
    unsigned icarus_steps = 100;  // the accelerator's steps in run_tests.sh on Icarus
};

struct ControlVariant {
    std::string name;                                  // the architecture, "index0", ...
    std::vector<std::pair<std::string, long>> params;  // the testbench's -P parameters (none: its defaults)
};
struct ControlBlock {
    std::string block, module, what;  // "accelerator", "accelerator", "control steps"
    std::vector<ControlVariant> variants;
    unsigned steps = 0, icarus_steps = 0;  // run_tests.sh: steps on Verilator, on Icarus
    long min_cycles = 0, median_cycles = 0, max_cycles = 0;  // the timed model's step latency (accelerator)
};

// Throws UsageError (app/options.hpp) for a configuration the RTL does not build.
void check_control(const ControlOptions& o);
// Writes vectors/<block>/, tb/tb_<block>.v, blocks/<block>.md of the
// accelerator, the scheduler and the robot controller.
std::vector<ControlBlock> write_control(const ControlOptions& o);
// run_tests.sh: the case branches of the control blocks.
std::string control_run_cases(const std::vector<ControlBlock>& cb);
// Adds the control blocks' rows to the package's README.md and index.html
// (after app/spec.cpp wrote them, so the datapath's generator stays as it is).
void link_control(const std::filesystem::path& out, const std::vector<ControlBlock>& cb);
nlohmann::ordered_json control_manifest(const std::vector<ControlBlock>& cb);

}  // namespace mrca::app::spec
