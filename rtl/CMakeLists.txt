# The RTL (rtl/src) as Verilated --cc models behind the generic AT transactor
# (rtl/bridge, docs/bridge.md). One model per parameter set, each with its
# own PREFIX (one Verilator runtime, DESIGN.md section 8); the adapters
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
# Time unit and precision 1 ps, SystemC's resolution.
function(mrca_rtl_model source prefix)
  get_filename_component(top ${source} NAME_WE)
  verilate(mrca_rtl SOURCES ${MRCA_RTL_SRC}/${source} PREFIX ${prefix} TOP_MODULE ${top} TRACE_FST
    VERILATOR_ARGS -Wall --timescale 1ps/1ps -y ${MRCA_RTL_SRC} ${ARGN}
    OPT_FAST -O2)
endfunction()

mrca_rtl_model(update_unit.v Vupdate_unit_iter -GPipelined=0 -GTFracBits=0)
mrca_rtl_model(update_unit.v Vupdate_unit_pipe -GPipelined=1 -GTFracBits=0)
# t_frac_bits 8: the rvo defaults (t = 26 is one 0.1 s control period).
mrca_rtl_model(update_unit.v Vupdate_unit_iter_f8 -GPipelined=0 -GTFracBits=8)
mrca_rtl_model(update_unit.v Vupdate_unit_pipe_f8 -GPipelined=1 -GTFracBits=8)
mrca_rtl_model(collision_unit.v Vcollision_unit_iter_thesis -GPipelined=0 -GPolicy=0 -GTauQ8_8=1024)
mrca_rtl_model(collision_unit.v Vcollision_unit_iter_rvo    -GPipelined=0 -GPolicy=1 -GTauQ8_8=1024)
mrca_rtl_model(collision_unit.v Vcollision_unit_pipe_thesis -GPipelined=1 -GPolicy=0 -GTauQ8_8=1024)
mrca_rtl_model(collision_unit.v Vcollision_unit_pipe_rvo    -GPipelined=1 -GPolicy=1 -GTauQ8_8=1024)
# CORDIC and selector at the default CordicParams (16 iterations, 13 guard
# bits, coarse rotation, gain compensation), both micro-architectures.
mrca_rtl_model(cordic.v Vcordic_translate_par -GFunction=0 -GSerial=0)
mrca_rtl_model(cordic.v Vcordic_translate_ser -GFunction=0 -GSerial=1)
mrca_rtl_model(cordic.v Vcordic_rotate_par    -GFunction=1 -GSerial=0)
mrca_rtl_model(cordic.v Vcordic_rotate_ser    -GFunction=1 -GSerial=1)
mrca_rtl_model(velocity_selector.v Vvelocity_selector_thesis_par -GPolicy=0 -GSerial=0)
mrca_rtl_model(velocity_selector.v Vvelocity_selector_thesis_ser -GPolicy=0 -GSerial=1)
mrca_rtl_model(velocity_selector.v Vvelocity_selector_rvo_par    -GPolicy=1 -GSerial=0)
mrca_rtl_model(velocity_selector.v Vvelocity_selector_rvo_ser    -GPolicy=1 -GSerial=1)
# The scheduler with its robot controllers (docs/rtl_control.md), NMAX 8, the
# defaults of each policy (rtl/bridge/scheduler_pins.cpp checks them).
mrca_rtl_model(scheduler.v Vscheduler_rvo    -GPolicy=1)
mrca_rtl_model(scheduler.v Vscheduler_thesis -GPolicy=0 -GT=1 -GR2=203004 -GRightHandRule=0)
