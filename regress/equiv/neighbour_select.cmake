# neighbour_select (rtl/src/neighbour_select.v): equivalence with tlm/golden
# over Verilated --cc models (label equiv), Verilator lint (label lint) and a
# Yosys synthesis check (label synth). docs/rtl_neighbour_select.md
# describes them.
include(${CMAKE_CURRENT_LIST_DIR}/unit_equiv_common.cmake)

# Models: rtl/variants.cmake's neighbour_select entries (NMax 16, and 9: not
# a power of two, ids and counters of unequal widths; the field tables' 8
# neighbour slots; one lane, and 4 and 3 distance lanes).
# ctest names: neighbour_select.<Config>.<Check>.
add_executable(neighbour_select_equiv_test neighbour_select_equiv_test.cpp)
set_source_files_properties(neighbour_select_equiv_test.cpp PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow")
target_include_directories(neighbour_select_equiv_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(neighbour_select_equiv_test SYSTEM PRIVATE ${VERILATOR_ROOT}/include)
target_link_libraries(neighbour_select_equiv_test PRIVATE mrca_axis mrca_golden GTest::gtest_main)
uc_block_models(neighbour_select_equiv_test neighbour_select)
gtest_discover_tests(neighbour_select_equiv_test TEST_PREFIX neighbour_select. DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS equiv TIMEOUT 300)

# Lint: the tested shapes, the smallest, unequal and power-of-two edges
# (MaxNeighbours up to the table's 8 slots), one lane and several (as many
# as the robots, and swarm_256's 8 of 256).
add_test(NAME lint.neighbour_select
  COMMAND sh -c "f=\"$1\"; d=\"$2\"; for p in '16 8 1' '9 8 1' '2 1 1' '3 2 1' '8 7 1' '5 3 1' '64 8 1' '17 4 1' '16 8 4' '9 8 3' '2 1 2' '3 2 3' '64 8 8' '17 4 5' '256 8 8'; do set -- $p; \"$0\" --lint-only -Wall --assert -y \"$d\" -I\"$d\" -GNMax=$1 -GMaxNeighbours=$2 -GLanes=$3 \"$f\" || exit 1; done"
          ${UC_VERILATOR} ${UC_RTL}/neighbour_select.v ${UC_RTL})
set_tests_properties(lint.neighbour_select PROPERTIES LABELS lint TIMEOUT 60)

# Synthesis: maps to Xilinx 7-series cells, no latch, checks pass (`ctest -V`
# shows the cell counts; `mrca synth neighbour_select` gives the same).
if(UC_YOSYS)
  add_test(NAME synth.neighbour_select
    COMMAND ${UC_YOSYS} -q -p "read_verilog -I${UC_RTL} ${UC_RTL}/neighbour_select.v; hierarchy -check -top neighbour_select; proc; check -assert; synth_xilinx -flatten -top neighbour_select; select -assert-none t:LDCE t:LDPE t:$_DLATCH_*; tee -o /dev/stdout stat")
  set_tests_properties(synth.neighbour_select PROPERTIES LABELS synth TIMEOUT 300)
endif()
