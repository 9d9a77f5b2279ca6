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

# `mrca eval um|cd --impl rtl` through the real binary, one ctest test per method.
set(_bridge_cli ${CMAKE_CURRENT_SOURCE_DIR}/eval_rtl_cli_test.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_bridge_cli})
file(STRINGS ${_bridge_cli} _bridge_defs REGEX "^    def test_[A-Za-z0-9_]+\\(self")
foreach(_def IN LISTS _bridge_defs)
  string(REGEX REPLACE "^    def (test_[A-Za-z0-9_]+)\\(.*" "\\1" _name "${_def}")
  add_test(NAME bridge.cli.${_name} COMMAND ${Python3_EXECUTABLE} ${_bridge_cli} $<TARGET_FILE:mrca> ${_name})
  set_tests_properties(bridge.cli.${_name} PROPERTIES LABELS bridge TIMEOUT 60)
endforeach()
