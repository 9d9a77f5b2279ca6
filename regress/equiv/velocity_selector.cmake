# velocity_selector (rtl/src/velocity_selector.v + velocity_selector_rom.v +
# the cordic files): equivalence with tlm/golden over Verilated --cc models
# (label equiv), Verilator lint (label lint) and a Yosys synth_xilinx check
# (label synth). docs/rtl_velocity_selector.md describes them.
set(VS_RTL_DIR ${PROJECT_SOURCE_DIR}/rtl/src)
set(VS_RTL
  ${VS_RTL_DIR}/velocity_selector.v
  ${VS_RTL_DIR}/velocity_selector_rom.v
  ${VS_RTL_DIR}/cordic.v
  ${VS_RTL_DIR}/cordic_pre_translate.v
  ${VS_RTL_DIR}/cordic_pre_rotate.v
  ${VS_RTL_DIR}/cordic_micro.v
  ${VS_RTL_DIR}/cordic_pipe.v
  ${VS_RTL_DIR}/cordic_serial.v
  ${VS_RTL_DIR}/cordic_phase_post.v
  ${VS_RTL_DIR}/cordic_round.v
)
find_program(VS_VERILATOR verilator HINTS ${VERILATOR_ROOT}/bin /usr/bin REQUIRED)
find_program(VS_YOSYS yosys)

add_executable(velocity_selector_equiv_test ${CMAKE_CURRENT_SOURCE_DIR}/velocity_selector_equiv_test.cpp)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/velocity_selector_equiv_test.cpp
  PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow")
target_include_directories(velocity_selector_equiv_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(velocity_selector_equiv_test SYSTEM PRIVATE ${VERILATOR_ROOT}/include)
target_compile_definitions(velocity_selector_equiv_test PRIVATE VS_ROM_PATH="${VS_RTL_DIR}/velocity_selector_rom.v")
target_link_libraries(velocity_selector_equiv_test PRIVATE mrca_axis mrca_golden GTest::gtest_main)
# Models: rtl/variants.cmake's velocity_selector entries (policy x CORDIC
# micro-architecture). --assert: a broken AXI4-Stream rule stops the test.
include(${PROJECT_SOURCE_DIR}/rtl/variants.cmake)
mrca_rtl_variant_list(velocity_selector equiv _vs_models)
foreach(_v IN LISTS _vs_models)
  separate_arguments(_f UNIX_COMMAND "${_v}")
  list(POP_FRONT _f _prefix)
  verilate(velocity_selector_equiv_test SOURCES ${VS_RTL} TOP_MODULE velocity_selector
    PREFIX ${_prefix}
    VERILATOR_ARGS -Wall --assert -y ${VS_RTL_DIR} -I${VS_RTL_DIR} --x-assign unique --x-initial unique ${_f}
    OPT_FAST -O2)
endforeach()
# ctest names: velocity_selector.<Policy>.<Check>.
gtest_discover_tests(velocity_selector_equiv_test TEST_PREFIX velocity_selector. DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS equiv TIMEOUT 120)

# Lint: both policies x both CORDIC micro-architectures, two CORDIC corners,
# the ROM on its own.
set(_cmd "")
foreach(_p IN ITEMS "-GPolicy=0 -GSerial=0" "-GPolicy=0 -GSerial=1" "-GPolicy=1 -GSerial=0" "-GPolicy=1 -GSerial=1"
    "-GPolicy=0 -GIterations=8 -GGuardBits=0 -GCoarseRotation=0 -GGainCompensation=0" "-GPolicy=1 -GRotationsPerStage=4"
    "-GPolicy=1 -GSerial=1 -GIterations=24 -GGuardBits=24 -GSpeeds=4 -GHeadings=16")
  string(APPEND _cmd "${VS_VERILATOR} --lint-only -Wall --assert -y ${VS_RTL_DIR} --top-module velocity_selector ${_p} "
                     "${VS_RTL_DIR}/velocity_selector.v && ")
endforeach()
string(APPEND _cmd "${VS_VERILATOR} --lint-only -Wall -y ${VS_RTL_DIR} ${VS_RTL_DIR}/velocity_selector_rom.v")
add_test(NAME lint.velocity_selector COMMAND sh -c "${_cmd}")
set_tests_properties(lint.velocity_selector PROPERTIES LABELS lint TIMEOUT 120)

# Synthesis: each policy (parallel CORDIC, the thesis configuration) maps to
# Xilinx 7-series cells: no latch, checks pass; statistics in
# velocity_selector_synth_<policy>.txt (the numbers of the doc).
if(VS_YOSYS)
  foreach(_v IN ITEMS "thesis 0" "rvo 1")
    separate_arguments(_f UNIX_COMMAND "${_v}")
    list(GET _f 0 _name)
    list(GET _f 1 _policy)
    set(_ys "")
    foreach(_src IN LISTS VS_RTL)
      string(APPEND _ys "read_verilog -defer -I${VS_RTL_DIR} ${_src}\n")
    endforeach()
    string(APPEND _ys "chparam -set Policy ${_policy} velocity_selector\n")
    string(APPEND _ys "synth_xilinx -flatten -top velocity_selector\n")
    string(APPEND _ys "check -assert\n")
    string(APPEND _ys "select -assert-none t:LD*\n")
    string(APPEND _ys "select -assert-min 100 t:FD*\n")
    string(APPEND _ys "tee -o ${CMAKE_CURRENT_BINARY_DIR}/velocity_selector_synth_${_name}.txt stat\n")
    file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/velocity_selector_synth_${_name}.ys CONTENT "${_ys}")
    add_test(NAME synth.velocity_selector.${_name}
      COMMAND ${VS_YOSYS} -q -l ${CMAKE_CURRENT_BINARY_DIR}/velocity_selector_synth_${_name}.log
              -s ${CMAKE_CURRENT_BINARY_DIR}/velocity_selector_synth_${_name}.ys)
    set_tests_properties(synth.velocity_selector.${_name} PROPERTIES LABELS "synth;lint" TIMEOUT 900)
  endforeach()
endif()
