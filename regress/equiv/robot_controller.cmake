# robot_controller (rtl/src/robot_controller.v): equivalence with
# golden::robot_controller at the pins, the units played by
# unit_responders.hpp (label equiv), Verilator lint (label lint) and a Yosys
# synth_xilinx check (label synth). docs/rtl_robot_controller.md is the contract.
set(RC_RTL_DIR ${PROJECT_SOURCE_DIR}/rtl/src)
set(RC_RTL ${RC_RTL_DIR}/robot_controller.v)
find_program(RC_VERILATOR verilator HINTS ${VERILATOR_ROOT}/bin /usr/bin REQUIRED)
find_program(RC_YOSYS yosys)

# step_payload.cpp (the command packing) is compiled in: mrca_system would
# bring SystemC, which a --cc model must not meet.
add_executable(robot_controller_equiv_test ${CMAKE_CURRENT_SOURCE_DIR}/robot_controller_equiv_test.cpp
  ${PROJECT_SOURCE_DIR}/tlm/system/step_payload.cpp)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/robot_controller_equiv_test.cpp
  PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow")
target_include_directories(robot_controller_equiv_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_include_directories(robot_controller_equiv_test SYSTEM PRIVATE ${VERILATOR_ROOT}/include)
target_compile_definitions(robot_controller_equiv_test PRIVATE ROBOT_CONTROLLER_RTL="${RC_RTL}")
target_link_libraries(robot_controller_equiv_test PRIVATE mrca_axis mrca_golden GTest::gtest_main)
# Models (NMax 8): name policy index extra; rvo with the RTL defaults (the
# test checks they are golden's), thesis with the thesis' T, R2, no
# right-hand rule (golden::default_params(thesis)).
# rvo_mw: make way on (golden make_way.enabled), the rest the rvo defaults.
foreach(_v IN ITEMS "rvo_i0 1 0" "rvo_i2 1 2" "rvo_i7 1 7" "thesis_i0 0 0" "thesis_i2 0 2" "rvo_mw_i0 1 0"
    "rvo_mw_i2 1 2")
  separate_arguments(_f UNIX_COMMAND "${_v}")
  list(GET _f 0 _name)
  list(GET _f 1 _policy)
  list(GET _f 2 _index)
  if(_policy EQUAL 0)
    set(_extra -GT=1 -GR2=203004 -GR2Reached=203004 -GRightHandRule=0)
  elseif(_name MATCHES "_mw_")
    set(_extra -GMakeWay=1)
  else()
    set(_extra "")
  endif()
  verilate(robot_controller_equiv_test SOURCES ${RC_RTL} TOP_MODULE robot_controller
    PREFIX Vrobot_controller_${_name}
    VERILATOR_ARGS -Wall --assert -y ${RC_RTL_DIR} -I${RC_RTL_DIR} --x-assign unique --x-initial unique -GNMax=8 -GPolicy=${_policy} -GIndex=${_index} ${_extra}
    OPT_FAST -O2)
endforeach()
# ctest names: robot_controller.<Policy>.<Check>.
gtest_discover_tests(robot_controller_equiv_test TEST_PREFIX robot_controller. DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS equiv TIMEOUT 300)

# Lint: both policies, first / middle / last index, NMax 1, small tables,
# candidates against the selected neighbours (Select).
set(_cmd "")
foreach(_p IN ITEMS "-GPolicy=1" "-GPolicy=0 -GT=1 -GR2=203004 -GR2Reached=203004 -GRightHandRule=0" "-GPolicy=1 -GIndex=7"
    "-GPolicy=0 -GIndex=3" "-GNMax=1 -GIndex=0" "-GPolicy=1 -GNMax=16 -GIndex=15 -GRightHandRule=0"
    "-GPolicy=1 -GNMax=3 -GIndex=1 -GRvoTable=1 -GMaxIterations=0" "-GSelect=1 -GIndex=2"
    "-GSelect=1 -GPolicy=0 -GNMax=255 -GIndex=254" "-GMakeWay=1" "-GMakeWay=1 -GIndex=7 -GSelect=1"
    "-GMakeWay=1 -GNMax=1 -GIndex=0" "-GMakeWay=1 -GOverlap=1 -GIndex=3" "-GMakeWay=1 -GPolicy=0"
    "-GMakeWay=1 -GShared=1 -GNMax=16 -GControllers=3 -GIndex=2 -GReadCycles=3"
    "-GMakeWay=1 -GShared=1 -GNMax=1024 -GControllers=4 -GIndex=0 -GNextFree=1 -GSelect=1")
  string(APPEND _cmd "${RC_VERILATOR} --lint-only -Wall --assert -y ${RC_RTL_DIR} ${_p} ${RC_RTL} && ")
endforeach()
string(APPEND _cmd "true")
add_test(NAME lint.robot_controller COMMAND sh -c "${_cmd}")
set_tests_properties(lint.robot_controller PROPERTIES LABELS lint TIMEOUT 120)

# Synthesis: each policy (NMax 8), and rvo with make way, maps to Xilinx 7-series cells, no latch;
# statistics in robot_controller_synth_<policy>.txt.
if(RC_YOSYS)
  foreach(_v IN ITEMS "thesis 0 -set T 1 -set R2 203004 -set RightHandRule 0" "rvo 1" "rvo_make_way 1 -set MakeWay 1")
    separate_arguments(_f UNIX_COMMAND "${_v}")
    list(GET _f 0 _name)
    list(GET _f 1 _policy)
    set(_set "")
    list(LENGTH _f _len)
    if(_len GREATER 2)
      list(SUBLIST _f 2 -1 _set)
      string(REPLACE ";" " " _set "${_set}")
    endif()
    set(_ys "read_verilog -defer -I${RC_RTL_DIR} ${RC_RTL} ${RC_RTL_DIR}/velocity_selector_rom.v\n")
    string(APPEND _ys "chparam -set Policy ${_policy} -set NMax 8 -set Index 2 ${_set} robot_controller\n")
    string(APPEND _ys "synth_xilinx -flatten -top robot_controller\n")
    string(APPEND _ys "check -assert\n")
    string(APPEND _ys "select -assert-none t:LD*\n")
    string(APPEND _ys "select -assert-min 100 t:FD*\n")
    string(APPEND _ys "tee -o ${CMAKE_CURRENT_BINARY_DIR}/robot_controller_synth_${_name}.txt stat\n")
    file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/robot_controller_synth_${_name}.ys CONTENT "${_ys}")
    add_test(NAME synth.robot_controller.${_name}
      COMMAND ${RC_YOSYS} -q -l ${CMAKE_CURRENT_BINARY_DIR}/robot_controller_synth_${_name}.log
              -s ${CMAKE_CURRENT_BINARY_DIR}/robot_controller_synth_${_name}.ys)
    set_tests_properties(synth.robot_controller.${_name} PROPERTIES LABELS "synth;lint" TIMEOUT 900)
  endforeach()
endif()
