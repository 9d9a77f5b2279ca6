// rtl/src/mrca_axis_fields.vh: the TDATA field tables (axis_fields.hpp) as
// Verilog localparams, so that the RTL slices its beats with the same
// numbers the TLM packs them with.
#pragma once

#include <string>
#include <vector>

namespace mrca::axis {

// A further constant of the header (a latency, a width), as `localparam
// integer name = value; // comment`.
struct VerilogConstant {
    std::string name;
    long value = 0;
    std::string comment;
};

// The header: per channel <Block><Function><Channel>W (TDATA bits), per field
// <...><Field>Lsb, <...><Field>W (significant bits) and <...><Field>Span
// (bits with the pad), per unit <Block><Function>RequestW / ResponseW, then
// `extra` under its own heading.
std::string verilog_localparams(const std::vector<VerilogConstant>& extra);

// rtl/src/mrca_axis_widths.vh: the TDATA widths again, as `define
// MRCA_<BLOCK>[_<FUNCTION>]_<CHANNEL>_W (and _REQUEST_W / _RESPONSE_W), for
// port declarations: an ANSI port list comes before the module body, where
// the localparams live. Include guarded.
std::string verilog_width_macros();

// "s_axis_pair" -> "Pair", "within_horizon" -> "WithinHorizon".
std::string camel_case(const std::string& snake);

}  // namespace mrca::axis
