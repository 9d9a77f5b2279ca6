// mrca_axis_spec: prints docs/interfaces.md from the field tables.
//   mrca_axis_spec               Markdown on stdout
//   mrca_axis_spec -o FILE       write FILE
//   mrca_axis_spec --check FILE  exit 1 if FILE differs from the tables
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/generated_file.hpp"

int main(int argc, char** argv) {
    return mrca::axis::emit_generated("mrca_axis_spec", mrca::axis::interfaces_markdown(), argc, argv, "axis_spec_doc",
                                      "[-o FILE | --check FILE]");
}
