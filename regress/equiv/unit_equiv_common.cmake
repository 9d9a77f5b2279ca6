# What update_unit.cmake and collision_unit.cmake share: the RTL directory,
# the tools, and the functions that build a block's equivalence test over
# its Verilated --cc models (docs/rtl_update_unit.md, docs/rtl_collision_unit.md).
include_guard(GLOBAL)
include(${PROJECT_SOURCE_DIR}/rtl/variants.cmake)
set(UC_RTL ${PROJECT_SOURCE_DIR}/rtl/src)
find_program(UC_VERILATOR verilator HINTS ${VERILATOR_ROOT}/bin /usr/bin REQUIRED)
find_program(UC_YOSYS yosys)

# One executable per block, each holding every configuration of the block as
# its own --cc model (distinct PREFIXes, one Verilator runtime). The field
# tables come from mrca_axis, which has no SystemC (a --cc model must not
# meet SystemC).
# ctest names: <block>.<configuration>.<check>, e.g.
# update_unit.IterativeTFracBits0.RandomContinuous.
function(uc_equiv_test name block)
  add_executable(${name} ${name}.cpp)
  set_source_files_properties(${name}.cpp PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Verilator's own headers are not ours to warn about.
  target_include_directories(${name} SYSTEM PRIVATE ${VERILATOR_ROOT}/include)
  target_link_libraries(${name} PRIVATE mrca_axis mrca_golden GTest::gtest_main)
  gtest_discover_tests(${name} TEST_PREFIX ${block}. DISCOVERY_TIMEOUT 60 PROPERTIES LABELS equiv)
endfunction()

# uc_verilate(target source PREFIX -Gparam=value...): one configuration.
# --x-initial unique with randReset(2) in the bench: registers start random,
# so the tests also prove the reset. -y finds the shared axis_unit_pipe.v and
# axis_checker.v (-I the generated headers); --assert: a broken AXI4-Stream
# rule stops the test.
function(uc_verilate target source prefix)
  get_filename_component(top ${source} NAME_WE)
  verilate(${target} SOURCES ${UC_RTL}/${source} PREFIX ${prefix} TOP_MODULE ${top}
    VERILATOR_ARGS -Wall --assert -y ${UC_RTL} -I${UC_RTL} --x-assign unique --x-initial unique ${ARGN}
    OPT_FAST -O2)
endfunction()

# uc_block_models(target block): the block's `equiv` models of rtl/variants.cmake.
function(uc_block_models target block)
  mrca_rtl_variant_list(${block} equiv _variants)
  foreach(_v IN LISTS _variants)
    separate_arguments(_f UNIX_COMMAND "${_v}")
    list(POP_FRONT _f _prefix)
    uc_verilate(${target} ${block}.v ${_prefix} ${_f})
  endforeach()
endfunction()

# uc_synth(block): each micro-architecture maps to Xilinx 7-series cells,
# with no latch and no combinational loop. `ctest -V` shows the cell counts;
# -flatten counts the shared axis_unit_pipe inside its unit, as mrca synth does.
function(uc_synth block)
  if(NOT UC_YOSYS)
    return()
  endif()
  foreach(arch iterative pipelined)
    if(arch STREQUAL "iterative")
      set(p 0)
    else()
      set(p 1)
    endif()
    add_test(NAME synth.${block}.${arch}
      COMMAND ${UC_YOSYS} -q -p "read_verilog -sv -I${UC_RTL} ${UC_RTL}/${block}.v; read_verilog -sv -I${UC_RTL} ${UC_RTL}/axis_unit_pipe.v; chparam -set Pipelined ${p} ${block}; hierarchy -check -top ${block}; proc; check -assert; synth_xilinx -flatten -top ${block}; select -assert-none t:LDCE t:LDPE t:$_DLATCH_*; tee -o /dev/stdout stat")
    set_tests_properties(synth.${block}.${arch} PROPERTIES LABELS synth TIMEOUT 120)
  endforeach()
endfunction()
