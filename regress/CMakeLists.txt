# The regression: unit tests of the golden model and the CLI, run by ctest.
# Benchmarks (regress/bench) are built but not registered as tests.
function(mrca_add_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mrca_golden mrca_warnings GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# A Python suite driving the mrca binary (regress/common/mrca_unittest.py):
# one ctest test PREFIX.<method> per test method, the names read from the
# script, so a new method is picked up at the next configure.
function(mrca_add_python_tests script prefix labels timeout)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${script})
  file(STRINGS ${script} defs REGEX "^    def test_[A-Za-z0-9_]+\\(self")
  foreach(def IN LISTS defs)
    string(REGEX REPLACE "^    def (test_[A-Za-z0-9_]+)\\(.*" "\\1" name "${def}")
    add_test(NAME ${prefix}.${name} COMMAND ${Python3_EXECUTABLE} ${script} $<TARGET_FILE:mrca> ${name})
    set_tests_properties(${prefix}.${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
  endforeach()
endfunction()

# One Yosys result cache for the suites that synthesise (explore, spec): a
# block variant is synthesised once per build tree (app/synth.cpp --cache).
set(MRCA_TEST_SYNTH_CACHE ${CMAKE_CURRENT_BINARY_DIR}/synth-cache)

add_subdirectory(unit)
add_subdirectory(bench)
add_subdirectory(env)
add_subdirectory(equiv)
add_subdirectory(tlm)
add_subdirectory(scenarios)
add_subdirectory(bridge)
add_subdirectory(explore)
add_subdirectory(spec)
