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
# as the robots, and swarm_256's 8 of 256), and the grid from 2 x 2 to
# 64 x 64 cells.
add_test(NAME lint.neighbour_select
  COMMAND sh -c "f=\"$1\"; d=\"$2\"; for p in '16 8 1 0' '9 8 1 0' '2 1 1 0' '3 2 1 0' '8 7 1 0' '5 3 1 0' '64 8 1 0' '17 4 1 0' '16 8 4 0' '9 8 3 0' '2 1 2 0' '3 2 3 0' '64 8 8 0' '17 4 5 0' '256 8 8 0' '16 8 1 4' '9 8 1 2' '2 1 1 1' '3 2 1 1' '17 4 1 3' '64 8 1 6' '256 8 1 4' '5 3 1 5'; do set -- $p; \"$0\" --lint-only -Wall --assert -y \"$d\" -I\"$d\" -GNMax=$1 -GMaxNeighbours=$2 -GLanes=$3 -GGridBits=$4 \"$f\" || exit 1; done"
          ${UC_VERILATOR} ${UC_RTL}/neighbour_select.v ${UC_RTL})
set_tests_properties(lint.neighbour_select PROPERTIES LABELS lint TIMEOUT 60)

# Synthesis: both micro-architectures map to Xilinx 7-series cells, no
# latch, checks pass (`ctest -V` shows the cell counts; `mrca synth
# neighbour_select [--arch]` gives the same).
if(UC_YOSYS)
  foreach(_g 0 4)
    set(_name synth.neighbour_select)
    if(NOT _g EQUAL 0)
      set(_name synth.neighbour_select_grid)
    endif()
    add_test(NAME ${_name}
      COMMAND ${UC_YOSYS} -q -p "read_verilog -I${UC_RTL} ${UC_RTL}/neighbour_select.v ${UC_RTL}/neighbour_select_pairs.v ${UC_RTL}/neighbour_select_grid.v ${UC_RTL}/neighbour_select_lane.v; chparam -set GridBits ${_g} neighbour_select; hierarchy -check -top neighbour_select; proc; check -assert; synth_xilinx -flatten -top neighbour_select; select -assert-none t:LDCE t:LDPE t:$_DLATCH_*; tee -o /dev/stdout stat")
    set_tests_properties(${_name} PROPERTIES LABELS synth TIMEOUT 300)
  endforeach()
endif()
