// The timing diagrams of `mrca spec` (docs/spec.md, "Timing diagrams"): each
// datapath block's Verilated model (rtl/, linked into mrca) is clocked
// in-process through three short scenarios with the package's own first
// vectors; the sampled AXI4-Stream signals become WaveJSON, rendered to SVG
// by WaveDrom (yowasp-wavedrom from the set-up's Python environment). The
// latency and II measured in the run are checked against the datasheet's,
// so the picture and the table cannot disagree.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "tlm/protocol/axis_fields.hpp"

namespace mrca::golden {
struct ControllerParams;
}

namespace mrca::app::spec {

// One vector set of a block (spec.cpp's VectorSet): TDATA words in hex,
// most significant digit first, per input channel and of the output.
struct WaveSet {
    axis::Unit unit;
    std::vector<std::vector<std::string>> in_hex;
    std::vector<std::string> out_hex;
    std::vector<unsigned> calls;  // selector: CORDIC calls per beat
};

// One micro-architecture variant as the datasheet claims its timing.
struct WaveVariant {
    std::string name;        // "iterative", "translate_word_serial", ...
    std::string micro;       // the micro-architecture make_pins takes (selector: its CORDIC's)
    long latency = 0, ii = 0;  // selector: own cycles, CORDIC latency per call
    std::size_t set = 0;     // index into the block's sets (cordic: translate 0, rotate 1)
    unsigned per_stage = 1;  // the CORDIC's (selector: its cores') micro-rotations per stage
    unsigned cd_stages = 6;  // the pipelined collision unit's register stages
};

// The Verilated run disagrees with the datasheet (or the golden vectors):
// a bug in the RTL or the timing tables, never bad input.
struct WaveMismatch : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// yowasp-wavedrom: $MRCA_WAVEDROM, else the set-up's venv; "" when neither exists.
std::string wavedrom_binary();

// Throws UsageError (naming --config and the models that exist) unless every
// block and micro-architecture has a Verilated model of these parameters;
// called before anything is written.
void check_models(const golden::ControllerParams& params);

// Runs every variant of `block` through the scenarios, writes
// DIR/blocks/wave/<block>_<variant>_<scenario>.json and .svg and returns the
// datasheet's "Timing diagrams" section (markdown, image links relative to
// blocks/). Throws UsageError when the parameters have no Verilated model or
// WaveDrom fails, WaveMismatch when the run contradicts the claimed timing.
std::string timing_diagrams(const std::filesystem::path& out, const std::string& block,
                            const std::vector<WaveVariant>& variants, const std::vector<WaveSet>& sets,
                            const golden::ControllerParams& params, const std::string& wavedrom);

// The datasheet with `section` inserted right after its "## Timing" section.
std::string with_section(const std::string& datasheet, const std::string& section);

}  // namespace mrca::app::spec
