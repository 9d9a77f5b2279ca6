# AXI4-Stream over the TLM-2.0 generic payload (docs/design.md, Interfaces).
#
# mrca_axis: the TDATA field tables and their packing, without SystemC, so
# that tools (the spec generator, the CLI, RTL vector writers) can use them
# without a simulation kernel.
add_library(mrca_axis STATIC
  axis_fields.cpp
  axis_markdown.cpp
  axis_verilog.cpp
)
target_include_directories(mrca_axis PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(mrca_axis PUBLIC cxx_std_17)
target_link_libraries(mrca_axis PUBLIC mrca_golden PRIVATE mrca_warnings)

# mrca_protocol: the SystemC side: payload pool, timed target and initiator,
# arbiter, protocol checker (and everything of mrca_axis).
add_library(mrca_protocol STATIC
  memory_manager.cpp
  unit_target.cpp
  timed_target.cpp
  direct_pool.cpp
  response_channel.cpp
  timed_initiator.cpp
  round_robin_arbiter.cpp
  protocol_checker.cpp
  threaded_target.cpp
)
target_include_directories(mrca_protocol PUBLIC ${PROJECT_SOURCE_DIR})
# SystemC 2.3.4 from Debian was built as C++17: everything that includes it
# must be C++17 too (docs/design.md, Toolchain).
target_compile_features(mrca_protocol PUBLIC cxx_std_17)
target_compile_definitions(mrca_protocol PUBLIC SC_CPLUSPLUS=201703L)
target_link_libraries(mrca_protocol PUBLIC mrca_axis mrca_golden PkgConfig::SystemC PRIVATE mrca_warnings)

# docs/interfaces.md is this program's output; `axis_spec_doc` rewrites it.
add_executable(mrca_axis_spec spec_main.cpp)
target_link_libraries(mrca_axis_spec PRIVATE mrca_axis mrca_warnings)
add_custom_target(axis_spec_doc
  COMMAND mrca_axis_spec -o ${PROJECT_SOURCE_DIR}/docs/interfaces.md
  DEPENDS mrca_axis_spec
  COMMENT "Writing docs/interfaces.md from the AXI4-Stream field tables"
  VERBATIM)

# rtl/src/mrca_axis_fields.vh and mrca_axis_widths.vh are this program's
# output (the field tables and the micro-architectures' timing as Verilog
# localparams, the TDATA widths as macros for port lists); `rtl_header`
# rewrites them. The timing is tlm/system/architecture.cpp's, compiled in (it
# needs no SystemC, the rest of mrca_system does).
add_executable(mrca_rtl_header rtl_header_main.cpp ${PROJECT_SOURCE_DIR}/tlm/system/architecture.cpp)
target_link_libraries(mrca_rtl_header PRIVATE mrca_axis mrca_config mrca_warnings)
add_custom_target(rtl_header
  COMMAND mrca_rtl_header -o ${PROJECT_SOURCE_DIR}/rtl/src/mrca_axis_fields.vh
  COMMAND mrca_rtl_header --widths -o ${PROJECT_SOURCE_DIR}/rtl/src/mrca_axis_widths.vh
  DEPENDS mrca_rtl_header
  COMMENT "Writing rtl/src/mrca_axis_fields.vh and mrca_axis_widths.vh from the AXI4-Stream field tables"
  VERBATIM)
