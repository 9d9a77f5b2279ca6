// mrca_axis_spec: prints docs/interfaces.md from the field tables.
//   mrca_axis_spec               Markdown on stdout
//   mrca_axis_spec -o FILE       write FILE
//   mrca_axis_spec --check FILE  exit 1 if FILE differs from the tables
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "tlm/protocol/axis_fields.hpp"

int main(int argc, char** argv) {
    const std::string md = mrca::axis::interfaces_markdown();
    if (argc == 1) {
        std::cout << md;
        return 0;
    }
    const std::string opt = argv[1];
    if (argc == 3 && opt == "-o") {
        std::ofstream out(argv[2], std::ios::binary);
        out << md;
        if (!out) {
            std::cerr << "mrca_axis_spec: cannot write " << argv[2] << "\n";
            return 1;
        }
        return 0;
    }
    if (argc == 3 && opt == "--check") {
        std::ifstream in(argv[2], std::ios::binary);
        if (!in) {
            std::cerr << "mrca_axis_spec: cannot read " << argv[2] << "\n";
            return 1;
        }
        std::ostringstream have;
        have << in.rdbuf();
        if (have.str() != md) {
            std::cerr << "mrca_axis_spec: " << argv[2]
                      << " is out of date; regenerate it with `cmake --build build --target axis_spec_doc`\n";
            return 1;
        }
        return 0;
    }
    std::cerr << "usage: mrca_axis_spec [-o FILE | --check FILE]\n";
    return 2;
}
