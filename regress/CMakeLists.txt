# The regression: unit tests of the golden model and the CLI, run by ctest.
# Benchmarks (regress/bench) are built but not registered as tests.
function(mrca_add_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mrca_golden mrca_warnings GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

add_subdirectory(unit)
add_subdirectory(bench)
add_subdirectory(env)
add_subdirectory(equiv)
add_subdirectory(tlm)
add_subdirectory(scenarios)
add_subdirectory(bridge)
