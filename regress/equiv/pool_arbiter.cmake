# pool_arbiter (rtl/src/pool_arbiter.v: a shared pool's round-robin arbiter
# and interconnect) against the TLM protocol::RoundRobinArbiter with TLM
# units: one GoogleTest binary with the TLM (SystemC owns main(), so one test
# per process, as regress/tlm) and one Verilated --cc model per shape (label
# equiv); Verilator lint over the shapes and extremes (label lint); a Yosys
# synth_xilinx check (label synth).
set(PA_RTL_DIR ${PROJECT_SOURCE_DIR}/rtl/src)
set(PA_RTL ${PA_RTL_DIR}/pool_arbiter.v)
find_program(PA_VERILATOR verilator HINTS ${VERILATOR_ROOT}/bin /usr/bin REQUIRED)
find_program(PA_YOSYS yosys)

add_executable(pool_arbiter_equiv_test ${CMAKE_CURRENT_SOURCE_DIR}/pool_arbiter_equiv_test.cpp
                                       ${CMAKE_CURRENT_SOURCE_DIR}/pool_arbiter_rtl.cpp)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/pool_arbiter_equiv_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/pool_arbiter_rtl.cpp
  PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow")
target_include_directories(pool_arbiter_equiv_test SYSTEM PRIVATE ${VERILATOR_ROOT}/include)
target_link_libraries(pool_arbiter_equiv_test PRIVATE mrca_sc_gtest_main mrca_protocol GTest::gtest)
# Shapes (Clients, Units); 32-bit TDATA both ways (the arbiter never reads
# TDATA, so the width only sizes the multiplexers); Depth 32 >= clients x
# the bench's at most 4 outstanding requests each.
foreach(_v IN ITEMS "c3u1 3 1" "c8u1 8 1" "c8u2 8 2" "c4u3 4 3")
  separate_arguments(_f UNIX_COMMAND "${_v}")
  list(GET _f 0 _name)
  list(GET _f 1 _c)
  list(GET _f 2 _u)
  verilate(pool_arbiter_equiv_test SOURCES ${PA_RTL} TOP_MODULE pool_arbiter
    PREFIX Vpool_arbiter_${_name}
    VERILATOR_ARGS -Wall --assert -y ${PA_RTL_DIR} -I${PA_RTL_DIR} --x-assign unique --x-initial unique
                   -GClients=${_c} -GUnits=${_u} -GInW=32 -GOutW=32 -GDepth=32
    OPT_FAST -O2)
endforeach()
# ctest names: pool_arbiter.<Suite>.<Check>.
gtest_discover_tests(pool_arbiter_equiv_test TEST_PREFIX pool_arbiter. DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS equiv TIMEOUT 120 ENVIRONMENT SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1)

# Lint: the tested shapes, one client (unit_dispatch's case), the synthesised
# widths, the parameter extremes.
set(_cmd "")
foreach(_p IN ITEMS "-GClients=3 -GUnits=1" "-GClients=8 -GUnits=2" "-GClients=4 -GUnits=3"
    "-GClients=1 -GUnits=1" "-GClients=1 -GUnits=4 -GDepth=1"
    "-GClients=8 -GUnits=1 -GInW=160 -GOutW=344 -GDepth=8"
    "-GClients=255 -GUnits=2 -GDepth=255" "-GClients=2 -GUnits=255 -GDepth=3")
  string(APPEND _cmd "${PA_VERILATOR} --lint-only -Wall --assert -y ${PA_RTL_DIR} --top-module pool_arbiter ${_p} ${PA_RTL} && ")
endforeach()
string(APPEND _cmd "true")
add_test(NAME lint.pool_arbiter COMMAND sh -c "${_cmd}")
set_tests_properties(lint.pool_arbiter PROPERTIES LABELS lint TIMEOUT 120)

# Synthesis: an 8-client pool of one collision unit (rvo widths) maps to
# Xilinx 7-series cells, no latch, checks pass.
if(PA_YOSYS)
  add_test(NAME synth.pool_arbiter
    COMMAND ${PA_YOSYS} -q -p "read_verilog -sv -I${PA_RTL_DIR} ${PA_RTL}; chparam -set Clients 8 -set Units 2 -set InW 160 -set OutW 344 -set Depth 8 pool_arbiter; hierarchy -check -top pool_arbiter; proc; check -assert; synth_xilinx -flatten -top pool_arbiter; check -assert; select -assert-none t:LD*; tee -o /dev/stdout stat")
  set_tests_properties(synth.pool_arbiter PROPERTIES LABELS synth TIMEOUT 300)
endif()
