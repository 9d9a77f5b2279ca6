# `mrca explore` (explore/): the sweep engine, driven through the real
# command line, in the venv the set-up creates (it holds Optuna). One synth
# cache for the whole suite: the first test fills it, the others reuse it.
set(MRCA_EXPLORE_TEST_CACHE ${MRCA_TEST_SYNTH_CACHE})
set(script ${CMAKE_CURRENT_SOURCE_DIR}/explore_cli_test.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${script})
file(STRINGS ${script} defs REGEX "^    def test_[A-Za-z0-9_]+\\(self")
foreach(def IN LISTS defs)
  string(REGEX REPLACE "^    def (test_[A-Za-z0-9_]+)\\(.*" "\\1" name "${def}")
  add_test(NAME explore.${name} COMMAND ${MRCA_VENV_PYTHON} ${script} $<TARGET_FILE:mrca> ${name})
  set_tests_properties(explore.${name} PROPERTIES LABELS "explore" TIMEOUT 900
                       ENVIRONMENT "MRCA_EXPLORE_SYNTH_CACHE=${MRCA_EXPLORE_TEST_CACHE}")
  if(name STREQUAL "test_warm_synth_cache_returns_what_yosys_returns")
    set_tests_properties(explore.${name} PROPERTIES FIXTURES_SETUP explore_synth)
  else()
    set_tests_properties(explore.${name} PROPERTIES FIXTURES_REQUIRED explore_synth)
  endif()
endforeach()
