// mrca_rtl_header: prints rtl/src/mrca_axis_fields.vh (axis_verilog.hpp);
// with --widths first, rtl/src/mrca_axis_widths.vh.
//   mrca_rtl_header [--widths]               the header on stdout
//   mrca_rtl_header [--widths] -o FILE       write FILE
//   mrca_rtl_header [--widths] --check FILE  exit 1 if FILE differs from the tables
#include <string>
#include <vector>

#include "tlm/golden/cordic.hpp"
#include "tlm/protocol/axis_verilog.hpp"
#include "tlm/protocol/generated_file.hpp"
#include "tlm/system/architecture.hpp"

namespace {

// The fixed latencies and IIs the RTL implements (architecture.hpp), the
// CORDIC's at the default CordicParams (the Verilated and pooled CORDICs').
std::vector<mrca::axis::VerilogConstant> timing() {
    using mrca::axis::camel_case;
    struct Arch {
        const char* block;
        const char* micro;
    };
    const Arch archs[] = {{"update_unit", "iterative"},   {"update_unit", "pipelined"}, {"collision_unit", "iterative"},
                          {"collision_unit", "pipelined"}, {"cordic", "parallel"},       {"cordic", "word_serial"},
                          {"velocity_selector", "fsm"}};
    const mrca::golden::CordicParams cordic;
    std::vector<mrca::axis::VerilogConstant> out;
    out.push_back({"CordicIterationsDefault", cordic.iterations, "golden::CordicParams"});
    for (const Arch& a : archs) {
        mrca::system::UnitConfig u;
        u.micro_architecture = a.micro;
        mrca::system::apply_micro_architecture(a.block, u, cordic);
        const std::string n = camel_case(a.block) + camel_case(a.micro);
        out.push_back({n + "Latency", static_cast<long>(u.latency), std::string(a.block) + " " + a.micro});
        out.push_back({n + "Ii", static_cast<long>(u.ii), ""});
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    const bool widths = argc > 1 && std::string(argv[1]) == "--widths";
    if (widths) {
        --argc;
        ++argv;
    }
    const std::string vh = widths ? mrca::axis::verilog_width_macros() : mrca::axis::verilog_localparams(timing());
    return mrca::axis::emit_generated("mrca_rtl_header", vh, argc, argv, "rtl_header",
                                      "[--widths] [-o FILE | --check FILE]");
}
