# The RTL (rtl/src) as Verilated --cc models behind the generic AT transactor
# (rtl/bridge, docs/bridge.md). One model per parameter set, each with its
# own PREFIX (one Verilator runtime, docs/design.md); the adapters
# (rtl/bridge/*_pins.cpp) pick the variant for a run's parameters.
set(MRCA_RTL_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src)

set(MRCA_RTL_BRIDGE_SOURCES
  bridge/rtl_unit.cpp
  bridge/block_pins.cpp
  bridge/update_unit_pins.cpp
  bridge/collision_unit_pins.cpp
  bridge/cordic_pins.cpp
  bridge/velocity_selector_pins.cpp
  bridge/rtl_swap.cpp
  bridge/scheduler_pins.cpp
  bridge/scheduler_shared_pins.cpp
  bridge/neighbour_select_pins.cpp
  bridge/rtl_control_plane.cpp
)
add_library(mrca_rtl STATIC ${MRCA_RTL_BRIDGE_SOURCES})
target_include_directories(mrca_rtl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrca_rtl PUBLIC mrca_protocol mrca_golden mrca_system)
# Verilator's headers are not ours to warn about (SYSTEM wins over verilate()'s -I).
target_include_directories(mrca_rtl SYSTEM PUBLIC ${VERILATOR_ROOT}/include ${VERILATOR_ROOT}/include/vltstd)
# Our warnings on our files only; Verilator's generated code is not ours.
set_source_files_properties(${MRCA_RTL_BRIDGE_SOURCES} PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow")

# mrca_rtl_model(source PREFIX -Gparam=value...): one parameter set of a block.
# Time unit and precision 1 ps, SystemC's resolution. No --assert here: the
# transactor snapshots a model as the bytes of its root object
# (verilated_pins.hpp), and an assertion's state breaks that (Verilator 5.006:
# a restored model with assertions hangs, regress/bridge/snapshot_test). The
# AXI4-Stream checks of rtl/src/axis_checker.v are plain Verilog-2005 (no
# assertions), so these models carry them too: their state is ordinary
# registers, snapshotted with the rest.
function(mrca_rtl_model source prefix)
  get_filename_component(top ${source} NAME_WE)
  verilate(mrca_rtl SOURCES ${MRCA_RTL_SRC}/${source} PREFIX ${prefix} TOP_MODULE ${top} TRACE_FST
    VERILATOR_ARGS -Wall --timescale 1ps/1ps -y ${MRCA_RTL_SRC} -I${MRCA_RTL_SRC} ${ARGN}
    OPT_FAST -O2)
endfunction()

# The variants: rtl/variants.cmake's `bridge` entries; each adapter includes
# its block's generated mrca_rtl_variants_<block>.hpp.
include(${CMAKE_CURRENT_SOURCE_DIR}/variants.cmake)
foreach(_block update_unit collision_unit cordic velocity_selector scheduler scheduler_shared neighbour_select)
  mrca_rtl_variant_list(${_block} bridge _variants)
  foreach(_v IN LISTS _variants)
    separate_arguments(_f UNIX_COMMAND "${_v}")
    list(POP_FRONT _f _prefix)
    mrca_rtl_model(${_block}.v ${_prefix} ${_f})
  endforeach()
  mrca_rtl_variant_header(${_block} bridge ${CMAKE_CURRENT_BINARY_DIR}/mrca_rtl_variants_${_block}.hpp)
endforeach()
target_include_directories(mrca_rtl PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
