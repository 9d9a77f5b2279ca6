# scheduler (rtl/src/scheduler.v, with its NMax robot_controller instances):
# whole-step equivalence with golden::accelerator_step over Verilated --cc
# models, the units played at the pins by golden responders (label equiv),
# Verilator lint (label lint) and a Yosys synth_xilinx check (label synth).
# docs/rtl_scheduler.md is the contract.
set(SCH_RTL_DIR ${PROJECT_SOURCE_DIR}/rtl/src)
set(SCH_RTL ${SCH_RTL_DIR}/scheduler.v ${SCH_RTL_DIR}/scheduler_target_check.v ${SCH_RTL_DIR}/robot_controller.v ${SCH_RTL_DIR}/velocity_selector_rom.v ${SCH_RTL_DIR}/neighbour_select.v
  ${SCH_RTL_DIR}/neighbour_select_pairs.v ${SCH_RTL_DIR}/neighbour_select_grid.v ${SCH_RTL_DIR}/neighbour_select_lane.v)
find_program(SCH_VERILATOR verilator HINTS ${VERILATOR_ROOT}/bin /usr/bin REQUIRED)
find_program(SCH_YOSYS yosys)

# step_payload.cpp is the TLM's step packing (golden types only, no SystemC):
# compiled in, so that the bench packs states and commands with the same code.
add_executable(scheduler_equiv_test ${CMAKE_CURRENT_SOURCE_DIR}/scheduler_equiv_test.cpp
                                    ${PROJECT_SOURCE_DIR}/tlm/system/step_payload.cpp)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/scheduler_equiv_test.cpp
  PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow")
target_include_directories(scheduler_equiv_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(scheduler_equiv_test SYSTEM PRIVATE ${VERILATOR_ROOT}/include)
target_link_libraries(scheduler_equiv_test PRIVATE mrca_axis mrca_golden GTest::gtest_main)
# Models (NMax = 8): name and the parameters of golden::default_params(policy)
# that differ between the policies (T, R2, RightHandRule; the rest are the
# controller's defaults).
# The table is rtl/variants.cmake's (shared with the bridge's models).
include(${PROJECT_SOURCE_DIR}/rtl/variants.cmake)
mrca_rtl_variant_list(scheduler equiv _sch_models)
foreach(_v IN LISTS _sch_models)
  separate_arguments(_f UNIX_COMMAND "${_v}")
  list(POP_FRONT _f _prefix)
  verilate(scheduler_equiv_test SOURCES ${SCH_RTL} TOP_MODULE scheduler
    PREFIX ${_prefix}
    VERILATOR_ARGS -Wall --assert -y ${SCH_RTL_DIR} -I${SCH_RTL_DIR} --x-assign unique --x-initial unique ${_f}
    OPT_FAST -O2)
endforeach()
# ctest names: scheduler.<Policy>.<Check>.
gtest_discover_tests(scheduler_equiv_test TEST_PREFIX scheduler. DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS equiv TIMEOUT 300)

# Lint: both policies, NMax 1 (no other robot), 2, 8 and 255 (n_robots' range);
# neighbour selection at NMax 8, 2 and 9 (ids of unequal widths); shared
# target checkers: 1, 3 (groups of unequal fill) and NMax of them, with and
# without selection.
set(_cmd "")
foreach(_p IN ITEMS "-GPolicy=1" "-GPolicy=0 -GT=1 -GR2=203004 -GR2Reached=203004 -GRightHandRule=0" "-GPolicy=1 -GNMax=1"
    "-GPolicy=0 -GNMax=2" "-GPolicy=1 -GNMax=255" "-GNbrSelect=1 -GNbrMaxNeighbours=4 -GNbrRadius=4096 -GNbrRadiusNone=0"
    "-GNbrSelect=1 -GNMax=2" "-GNbrSelect=1 -GNMax=9" "-GTargetCheckers=1 -GNMax=1" "-GTargetCheckers=3"
    "-GTargetCheckers=8" "-GTargetCheckers=4 -GNMax=255"
    "-GTargetCheckers=3 -GNbrSelect=1 -GNbrMaxNeighbours=4 -GNbrRadius=4096 -GNbrRadiusNone=0"
    "-GMakeWay=1" "-GMakeWay=1 -GNMax=1" "-GMakeWay=1 -GCtrlOverlap=1 -GNbrSelect=1 -GNMax=9")
  string(APPEND _cmd "${SCH_VERILATOR} --lint-only -Wall --assert -y ${SCH_RTL_DIR} --top-module scheduler ${_p} "
                     "${SCH_RTL_DIR}/scheduler.v && ")
endforeach()
string(APPEND _cmd "true")
add_test(NAME lint.scheduler COMMAND sh -c "${_cmd}")
set_tests_properties(lint.scheduler PROPERTIES LABELS lint TIMEOUT 300)  # its two 255-robot lines take ~35 s each alone

# Synthesis: the thesis scheduler with NMax = 4 controllers maps to Xilinx
# 7-series cells, no latch, checks pass (about 40 s with Yosys 0.23; 8
# controllers take twice as long and check nothing more: the lint above
# covers the widths); statistics in scheduler_synth_thesis.txt. The rvo
# scheduler, with and without neighbour selection, is `mrca synth`'s in the
# cli tests (NMax 3, from the explore suite's cache), whose script asserts
# the same: no latch, `check -assert`.
set(SCH_SYNTH_NMAX 4)
if(SCH_YOSYS)
  foreach(_v IN ITEMS "thesis 0")
    separate_arguments(_f UNIX_COMMAND "${_v}")
    list(POP_FRONT _f _name _policy)
    set(_ys "")
    foreach(_src IN LISTS SCH_RTL)
      string(APPEND _ys "read_verilog -defer -I${SCH_RTL_DIR} ${_src}\n")
    endforeach()
    list(JOIN _f " " _set)
    string(APPEND _ys "chparam -set Policy ${_policy} -set NMax ${SCH_SYNTH_NMAX} ${_set} scheduler\n")
    string(APPEND _ys "synth_xilinx -flatten -top scheduler\n")
    string(APPEND _ys "check -assert\n")
    string(APPEND _ys "select -assert-none t:LD*\n")
    string(APPEND _ys "select -assert-min 100 t:FD*\n")
    string(APPEND _ys "tee -o ${CMAKE_CURRENT_BINARY_DIR}/scheduler_synth_${_name}.txt stat\n")
    file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/scheduler_synth_${_name}.ys CONTENT "${_ys}")
    add_test(NAME synth.scheduler.${_name}
      COMMAND ${SCH_YOSYS} -q -l ${CMAKE_CURRENT_BINARY_DIR}/scheduler_synth_${_name}.log
              -s ${CMAKE_CURRENT_BINARY_DIR}/scheduler_synth_${_name}.ys)
    set_tests_properties(synth.scheduler.${_name} PROPERTIES LABELS "synth;lint" TIMEOUT 900)
  endforeach()
endif()
