// The command line of a generator of a checked-in file (docs/interfaces.md,
// rtl/src/mrca_axis_*.vh): print the text, write it (-o FILE), or check that
// FILE still equals it (--check FILE, exit 1 and the target that
// regenerates it otherwise). So a stale generated file fails a test.
#pragma once

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace mrca::axis {

// args: what follows the tool's own options. Returns the exit status.
inline int emit_generated(const char* tool, const std::string& text, int argc, char** argv, const char* target,
                          const char* usage) {
    if (argc == 1) {
        std::cout << text;
        return 0;
    }
    const std::string opt = argv[1];
    if (argc == 3 && opt == "-o") {
        std::ofstream out(argv[2], std::ios::binary);
        out << text;
        if (!out) {
            std::cerr << tool << ": cannot write " << argv[2] << "\n";
            return 1;
        }
        return 0;
    }
    if (argc == 3 && opt == "--check") {
        std::ifstream in(argv[2], std::ios::binary);
        if (!in) {
            std::cerr << tool << ": cannot read " << argv[2] << "\n";
            return 1;
        }
        std::ostringstream have;
        have << in.rdbuf();
        if (have.str() != text) {
            std::cerr << tool << ": " << argv[2] << " is out of date; regenerate it with `cmake --build build --target "
                      << target << "`\n";
            return 1;
        }
        return 0;
    }
    std::cerr << "usage: " << tool << " " << usage << "\n";
    return 2;
}

}  // namespace mrca::axis
