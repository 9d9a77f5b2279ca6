# Tests of the TLM protocol layer (tlm/protocol). SystemC provides main(), so
# these binaries link GTest::gtest (not gtest_main) and sc_main runs the tests
# (sc_main_gtest.cpp). A process elaborates SystemC once: gtest_discover_tests
# registers every test case on its own, so ctest runs each in its own process.
# An OBJECT library: sc_main is referenced only by libsystemc, after a static
# archive would have been scanned, so its object must be linked in directly.
add_library(mrca_sc_gtest_main OBJECT sc_main_gtest.cpp)
target_link_libraries(mrca_sc_gtest_main PUBLIC mrca_protocol GTest::gtest PRIVATE mrca_warnings)

function(mrca_add_sc_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mrca_sc_gtest_main mrca_protocol mrca_golden mrca_warnings GTest::gtest)
  # The prefix keeps these names apart from the block and system tests'.
  gtest_discover_tests(${name}
    TEST_PREFIX "tlm."
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS tlm TIMEOUT 60 ENVIRONMENT SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1)
endfunction()

mrca_add_sc_gtest(axis_fields_test axis_fields_test.cpp)
mrca_add_sc_gtest(memory_manager_test memory_manager_test.cpp)
mrca_add_sc_gtest(timed_target_test timed_target_test.cpp)
mrca_add_sc_gtest(round_robin_arbiter_test round_robin_arbiter_test.cpp)
mrca_add_sc_gtest(protocol_checker_test protocol_checker_test.cpp)

# docs/interfaces.md must be exactly what the field tables print.
add_test(NAME axis_spec_doc_up_to_date
  COMMAND mrca_axis_spec --check ${PROJECT_SOURCE_DIR}/docs/interfaces.md)
set_tests_properties(axis_spec_doc_up_to_date PROPERTIES LABELS tlm)

# The timed blocks and the whole accelerator (tlm/blocks, tlm/system).
mrca_add_sc_gtest(blocks_test blocks_test.cpp)
# mrca_system: the micro-architectures' timing (architecture.hpp) the blocks are built with.
target_link_libraries(blocks_test PRIVATE mrca_blocks mrca_system)
# Neighbour selection: golden results and the RTL's timing.
mrca_add_sc_gtest(neighbour_select_block_test neighbour_select_block_test.cpp)
target_link_libraries(neighbour_select_block_test PRIVATE mrca_blocks)
mrca_add_sc_gtest(accelerator_test accelerator_test.cpp)
target_link_libraries(accelerator_test PRIVATE mrca_system)
target_compile_definitions(accelerator_test PRIVATE MRCA_ARCH_DIR="${PROJECT_SOURCE_DIR}/arch")
# The closed form of private pools against the beat-level path.
mrca_add_sc_gtest(shared_controllers_test shared_controllers_test.cpp)
target_link_libraries(shared_controllers_test PRIVATE mrca_system)
target_compile_definitions(shared_controllers_test PRIVATE MRCA_ARCH_DIR="${PROJECT_SOURCE_DIR}/arch")

mrca_add_sc_gtest(direct_pool_test direct_pool_test.cpp)
target_link_libraries(direct_pool_test PRIVATE mrca_system)
target_compile_definitions(direct_pool_test PRIVATE MRCA_ARCH_DIR="${PROJECT_SOURCE_DIR}/arch")
