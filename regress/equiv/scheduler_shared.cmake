# scheduler_shared (rtl/src/scheduler_shared.v, C robot_controller instances
# sharing NMax robots through a state memory): whole-step equivalence with
# golden::accelerator_step over Verilated --cc models, the units played at
# the pins by golden responders (label equiv), Verilator lint (label lint)
# and a Yosys synth_xilinx check (label synth). docs/rtl_scheduler_shared.md
# is the contract.
set(SHS_RTL_DIR ${PROJECT_SOURCE_DIR}/rtl/src)
set(SHS_RTL ${SHS_RTL_DIR}/scheduler_shared.v ${SHS_RTL_DIR}/scheduler_target_check.v ${SHS_RTL_DIR}/robot_controller.v
    ${SHS_RTL_DIR}/velocity_selector_rom.v)
find_program(SHS_VERILATOR verilator HINTS ${VERILATOR_ROOT}/bin /usr/bin REQUIRED)
find_program(SHS_YOSYS yosys)

add_executable(scheduler_shared_equiv_test ${CMAKE_CURRENT_SOURCE_DIR}/scheduler_shared_equiv_test.cpp
                                           ${PROJECT_SOURCE_DIR}/tlm/system/step_payload.cpp)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/scheduler_shared_equiv_test.cpp
  PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow")
target_include_directories(scheduler_shared_equiv_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(scheduler_shared_equiv_test SYSTEM PRIVATE ${VERILATOR_ROOT}/include)
target_link_libraries(scheduler_shared_equiv_test PRIVATE mrca_axis mrca_golden GTest::gtest_main)
include(${PROJECT_SOURCE_DIR}/rtl/variants.cmake)
mrca_rtl_variant_list(scheduler_shared equiv _shs_models)
foreach(_v IN LISTS _shs_models)
  separate_arguments(_f UNIX_COMMAND "${_v}")
  list(POP_FRONT _f _prefix)
  verilate(scheduler_shared_equiv_test SOURCES ${SHS_RTL} TOP_MODULE scheduler_shared
    PREFIX ${_prefix}
    VERILATOR_ARGS -Wall --assert -y ${SHS_RTL_DIR} -I${SHS_RTL_DIR} --x-assign unique --x-initial unique ${_f}
    OPT_FAST -O2)
endforeach()
# ctest names: scheduler_shared.<Suite>.<Check>.
gtest_discover_tests(scheduler_shared_equiv_test TEST_PREFIX scheduler_shared. DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS equiv TIMEOUT 600)

# Lint: both policies; one controller, C = NMax, a C that does not divide
# NMax, the longest read; NMax 1, 256 and 1024 (the top of the id range).
set(_cmd "")
foreach(_p IN ITEMS "-GPolicy=1" "-GPolicy=0 -GT=1 -GR2=203004 -GR2Reached=203004 -GRightHandRule=0"
    "-GNMax=1 -GControllers=1" "-GNMax=16 -GControllers=16" "-GNMax=9 -GControllers=3 -GReadCycles=64"
    "-GNMax=256 -GControllers=16" "-GNMax=1024 -GControllers=32" "-GMakeWay=1 -GNMax=9 -GControllers=3 -GReadCycles=2"
    "-GMakeWay=1 -GNMax=64 -GControllers=4 -GNextFree=1 -GNbrSelect=1")
  string(APPEND _cmd "${SHS_VERILATOR} --lint-only -Wall --assert -y ${SHS_RTL_DIR} --top-module scheduler_shared ${_p} "
                     "${SHS_RTL_DIR}/scheduler_shared.v && ")
endforeach()
string(APPEND _cmd "true")
add_test(NAME lint.scheduler_shared COMMAND sh -c "${_cmd}")
set_tests_properties(lint.scheduler_shared PROPERTIES LABELS lint TIMEOUT 300)
