# The regression: unit tests of the golden model and the CLI, run by ctest.
# Benchmarks (regress/bench) are built but not registered as tests.
function(mrca_add_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mrca_golden mrca_warnings GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# A Python suite driving the mrca binary (regress/common/mrca_unittest.py):
# one ctest test PREFIX.<method> per test method, the names read from the
# script, so a new method is picked up at the next configure. Options:
#   PYTHON exe          the interpreter (default: the system's Python 3)
#   ENVIRONMENT v...    variables every test of the suite sees
#   FIXTURE name SETUP method
#                       method fills what the others share (a cache): it is
#                       the fixture's setup, every other test requires it
#   REQUIRES name       every test requires that fixture
function(mrca_add_python_tests script prefix labels timeout)
  cmake_parse_arguments(PARSE_ARGV 4 arg "" "PYTHON;FIXTURE;SETUP;REQUIRES" "ENVIRONMENT")
  if(NOT arg_PYTHON)
    set(arg_PYTHON ${Python3_EXECUTABLE})
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${script})
  file(STRINGS ${script} defs REGEX "^    def test_[A-Za-z0-9_]+\\(self")
  foreach(def IN LISTS defs)
    string(REGEX REPLACE "^    def (test_[A-Za-z0-9_]+)\\(.*" "\\1" name "${def}")
    add_test(NAME ${prefix}.${name} COMMAND ${arg_PYTHON} ${script} $<TARGET_FILE:mrca> ${name})
    set_tests_properties(${prefix}.${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
    if(arg_ENVIRONMENT)
      set_tests_properties(${prefix}.${name} PROPERTIES ENVIRONMENT "${arg_ENVIRONMENT}")
    endif()
    if(arg_FIXTURE AND name STREQUAL arg_SETUP)
      set_tests_properties(${prefix}.${name} PROPERTIES FIXTURES_SETUP ${arg_FIXTURE})
    elseif(arg_FIXTURE)
      set_tests_properties(${prefix}.${name} PROPERTIES FIXTURES_REQUIRED ${arg_FIXTURE})
    endif()
    if(arg_REQUIRES)
      set_tests_properties(${prefix}.${name} PROPERTIES FIXTURES_REQUIRED ${arg_REQUIRES})
    endif()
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
