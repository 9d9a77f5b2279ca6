# RTL CORDIC (rtl/src/cordic*.v) against the golden model: one GoogleTest
# binary over Verilated --cc models (no SystemC), a lint check per RTL file
# and a Yosys synthesis check. See docs/rtl_cordic.md.
set(MRCA_CORDIC_RTL_DIR ${PROJECT_SOURCE_DIR}/rtl/src)
set(MRCA_CORDIC_RTL
  ${MRCA_CORDIC_RTL_DIR}/cordic.v
  ${MRCA_CORDIC_RTL_DIR}/cordic_pre_translate.v
  ${MRCA_CORDIC_RTL_DIR}/cordic_pre_rotate.v
  ${MRCA_CORDIC_RTL_DIR}/cordic_micro.v
  ${MRCA_CORDIC_RTL_DIR}/cordic_pipe.v
  ${MRCA_CORDIC_RTL_DIR}/cordic_serial.v
  ${MRCA_CORDIC_RTL_DIR}/cordic_phase_post.v
  ${MRCA_CORDIC_RTL_DIR}/cordic_round.v
)

# The Verilated parameter sets: name function serial iterations guard_bits
# coarse_rotation gain_compensation rotations_per_stage. The test takes its
# golden CordicParams and timing from this same table
# (cordic_models_table.inc). A subset can be built with
# -DMRCA_CORDIC_MODELS="translate_parallel 0 0 16 13 1 1 1;..." (quick RTL work).
if(NOT DEFINED MRCA_CORDIC_MODELS)
set(MRCA_CORDIC_MODELS
  "translate_parallel              0  0 16 13  1  1  1"
  "translate_serial                0  1 16 13  1  1  1"
  "rotate_parallel                 1  0 16 13  1  1  1"
  "rotate_serial                   1  1 16 13  1  1  1"
  "translate_parallel_i12_g8       0  0 12  8  1  1  1"
  "translate_serial_i12_g8         0  1 12  8  1  1  1"
  "rotate_parallel_i12_g8          1  0 12  8  1  1  1"
  "rotate_serial_i12_g8            1  1 12  8  1  1  1"
  "translate_serial_i8_g0_nogain   0  1  8  0  1  0  1"
  "rotate_parallel_i8_g0_nocoarse  1  0  8  0  0  1  1"
  "translate_parallel_i24_g24      0  0 24 24  1  1  1"
  "rotate_serial_i24_g24           1  1 24 24  1  1  1"
  "translate_parallel_i10_g4_raw   0  0 10  4  0  0  1"
  "rotate_serial_i10_g4_nogain     1  1 10  4  1  0  1"
  # Several micro-rotations per register stage (cordic.rotations_per_stage):
  # 2 and 4 of 16, one stage of 16, and 3 of 10 (a last stage of one).
  "translate_parallel_r2           0  0 16 13  1  1  2"
  "rotate_parallel_r4              1  0 16 13  1  1  4"
  "translate_parallel_r4           0  0 16 13  1  1  4"
  "rotate_parallel_r16             1  0 16 13  1  1 16"
  "translate_parallel_i10_r3_raw   0  0 10  4  0  0  3"
)
endif()

add_executable(cordic_equiv_test
  ${CMAKE_CURRENT_SOURCE_DIR}/cordic_equiv_test.cpp
  # The TDATA field tables (SystemC-free), so both directions pack exactly
  # as the one TDATA definition says.
  ${PROJECT_SOURCE_DIR}/tlm/protocol/axis_fields.cpp
)
target_include_directories(cordic_equiv_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
# Verilator's runtime headers as system headers: their warnings are not ours.
target_include_directories(cordic_equiv_test SYSTEM PRIVATE ${VERILATOR_ROOT}/include ${VERILATOR_ROOT}/include/vltstd)
target_link_libraries(cordic_equiv_test PRIVATE mrca_golden GTest::gtest_main)
# Warnings for our sources only (Verilator's generated code is not ours).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cordic_equiv_test.cpp
  PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow")

set(_cordic_includes "")
set(_cordic_table "")
foreach(_m IN LISTS MRCA_CORDIC_MODELS)
  separate_arguments(_f UNIX_COMMAND "${_m}")
  list(GET _f 0 _name)
  list(GET _f 1 _function)
  list(GET _f 2 _serial)
  list(GET _f 3 _iterations)
  list(GET _f 4 _guard)
  list(GET _f 5 _coarse)
  list(GET _f 6 _gain)
  list(GET _f 7 _per_stage)
  verilate(cordic_equiv_test
    SOURCES ${MRCA_CORDIC_RTL}
    TOP_MODULE cordic
    PREFIX Vcordic_${_name}
    OPT_FAST -O2
    VERILATOR_ARGS -Wall --assert -y ${MRCA_CORDIC_RTL_DIR} -I${MRCA_CORDIC_RTL_DIR} --x-assign unique --x-initial unique -GFunction=${_function} -GSerial=${_serial} -GIterations=${_iterations}
                   -GGuardBits=${_guard} -GCoarseRotation=${_coarse} -GGainCompensation=${_gain}
                   -GRotationsPerStage=${_per_stage})
  string(APPEND _cordic_includes "#include \"Vcordic_${_name}.h\"\n")
  string(APPEND _cordic_table
    "CORDIC_MODEL(${_name}, Vcordic_${_name}, ${_function}, ${_serial}, ${_iterations}, ${_guard}, ${_coarse}, ${_gain}, ${_per_stage})\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/cordic_models_include.inc CONTENT "${_cordic_includes}")
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/cordic_models_table.inc CONTENT "${_cordic_table}")

# ctest names: cordic.Models/CordicEquiv.<Test>/<model>.
gtest_discover_tests(cordic_equiv_test TEST_PREFIX cordic. DISCOVERY_TIMEOUT 60 PROPERTIES LABELS equiv)

find_program(MRCA_VERILATOR verilator)
# Lint: every RTL file on its own (its submodules found with -y), the top at
# every parameter corner.
foreach(_src IN LISTS MRCA_CORDIC_RTL)
  get_filename_component(_mod ${_src} NAME_WE)
  if(_mod STREQUAL "cordic")
    set(_cmd "")
    foreach(_p IN ITEMS
        "-GFunction=0 -GSerial=0" "-GFunction=0 -GSerial=1" "-GFunction=1 -GSerial=0" "-GFunction=1 -GSerial=1"
        "-GFunction=0 -GSerial=0 -GIterations=8 -GGuardBits=0" "-GFunction=1 -GSerial=1 -GIterations=8 -GGuardBits=0"
        "-GFunction=0 -GSerial=1 -GIterations=24 -GGuardBits=24" "-GFunction=1 -GSerial=0 -GIterations=24 -GGuardBits=24"
        "-GFunction=0 -GSerial=0 -GCoarseRotation=0 -GGainCompensation=0"
        "-GFunction=1 -GSerial=1 -GCoarseRotation=0 -GGainCompensation=0"
        "-GFunction=0 -GSerial=0 -GRotationsPerStage=3" "-GFunction=1 -GSerial=0 -GRotationsPerStage=16")
      string(APPEND _cmd "${MRCA_VERILATOR} --lint-only -Wall --assert -y ${MRCA_CORDIC_RTL_DIR} --top-module cordic ${_p} ${_src} && ")
    endforeach()
    add_test(NAME cordic_lint_${_mod} COMMAND sh -c "${_cmd}true")
  else()
    add_test(NAME cordic_lint_${_mod}
      COMMAND ${MRCA_VERILATOR} --lint-only -Wall --assert -y ${MRCA_CORDIC_RTL_DIR} --top-module ${_mod} ${_src})
  endif()
  set_tests_properties(cordic_lint_${_mod} PROPERTIES LABELS lint)
endforeach()

# Synthesis: Yosys synth_xilinx of both functions x both micro-architectures
# at the defaults, one Yosys process each (ABC's result depends on what ran
# before in a process); fails on any error, a failed check, a latch or an
# empty design. The statistics land in cordic_synth_<variant>.txt (the
# numbers of docs/rtl_cordic.md).
find_program(MRCA_YOSYS yosys)
if(MRCA_YOSYS)
  set(_cmd "")
  foreach(_v IN ITEMS "translate_parallel 0 0" "translate_serial 0 1" "rotate_parallel 1 0" "rotate_serial 1 1")
    separate_arguments(_f UNIX_COMMAND "${_v}")
    list(GET _f 0 _name)
    list(GET _f 1 _function)
    list(GET _f 2 _serial)
    set(_ys "")
    foreach(_src IN LISTS MRCA_CORDIC_RTL)
      string(APPEND _ys "read_verilog -defer -I${MRCA_CORDIC_RTL_DIR} ${_src}\n")
    endforeach()
    string(APPEND _ys "chparam -set Function ${_function} -set Serial ${_serial} cordic\n")
    string(APPEND _ys "synth_xilinx -flatten -top cordic\n")
    string(APPEND _ys "check -assert\n")
    string(APPEND _ys "select -assert-none t:LD*\n")
    string(APPEND _ys "select -assert-min 100 t:FD*\n")
    string(APPEND _ys "tee -o ${CMAKE_CURRENT_BINARY_DIR}/cordic_synth_${_name}.txt stat\n")
    file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/cordic_synth_${_name}.ys CONTENT "${_ys}")
    string(APPEND _cmd "${MRCA_YOSYS} -q -l ${CMAKE_CURRENT_BINARY_DIR}/cordic_synth_${_name}.log "
                       "-s ${CMAKE_CURRENT_BINARY_DIR}/cordic_synth_${_name}.ys && ")
  endforeach()
  add_test(NAME cordic_synth COMMAND sh -c "${_cmd}true")
  set_tests_properties(cordic_synth PROPERTIES LABELS synth TIMEOUT 900)
endif()
