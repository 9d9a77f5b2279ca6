# The generic transactor (rtl/bridge, docs/bridge.md): the Verilated RTL
# behind RtlUnit against the golden model and protocol::TimedTarget (label
# bridge). A SystemC binary: sc_main runs the tests (regress/tlm's
# mrca_sc_gtest_main), one process per test through gtest_discover_tests.
add_executable(rtl_unit_test rtl_unit_test.cpp)
target_link_libraries(rtl_unit_test PRIVATE mrca_sc_gtest_main mrca_rtl mrca_system mrca_protocol mrca_golden
                      mrca_warnings GTest::gtest)
gtest_discover_tests(rtl_unit_test
  TEST_PREFIX "bridge."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS bridge TIMEOUT 60 ENVIRONMENT SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1)

# The byte snapshot that RtlUnit's replay of a late arrival relies on, for
# every Verilated variant (fails on a Verilator that keeps state elsewhere).
add_executable(snapshot_test snapshot_test.cpp)
target_link_libraries(snapshot_test PRIVATE mrca_sc_gtest_main mrca_rtl mrca_golden mrca_warnings GTest::gtest)
gtest_discover_tests(snapshot_test
  TEST_PREFIX "bridge."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS bridge TIMEOUT 120 ENVIRONMENT SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1)

# The Verilated scheduler and controllers behind RtlControlPlane against the TLM ones.
add_executable(control_plane_test control_plane_test.cpp)
target_link_libraries(control_plane_test PRIVATE mrca_sc_gtest_main mrca_rtl mrca_system mrca_golden
                      mrca_warnings GTest::gtest)
gtest_discover_tests(control_plane_test
  TEST_PREFIX "bridge."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS bridge TIMEOUT 120 ENVIRONMENT SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1)

# `mrca eval um|cd --impl rtl` through the real binary, one ctest test per method.
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/eval_rtl_cli_test.py bridge.cli bridge 60)
