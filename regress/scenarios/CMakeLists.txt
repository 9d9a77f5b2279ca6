# Closed-loop scenario tests (docs/closed_loop.md): `mrca run` on real scenes,
# driven from regress/scenarios/closed_loop_test.py. One ctest test per test
# method, named by its reason; the names are read from the script, so a new
# method is picked up at the next configure.
set(_mrca_scenarios_script ${CMAKE_CURRENT_LIST_DIR}/closed_loop_test.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_mrca_scenarios_script})
file(STRINGS ${_mrca_scenarios_script} _mrca_scenarios_defs REGEX "^    def test_[A-Za-z0-9_]+\\(self")
foreach(_def IN LISTS _mrca_scenarios_defs)
  string(REGEX REPLACE "^    def test_([A-Za-z0-9_]+)\\(.*" "\\1" _name "${_def}")
  add_test(NAME scenarios.${_name}
           COMMAND ${Python3_EXECUTABLE} ${_mrca_scenarios_script} $<TARGET_FILE:mrca> test_${_name})
  set_tests_properties(scenarios.${_name} PROPERTIES LABELS scenarios TIMEOUT 300)
endforeach()

# RTL swap in the closed loop (rtl_swap_test.py, docs/bridge.md): all-TLM and
# --rtl um / cd / um,cd give identical trajectories, summaries and traces.
set(_mrca_rtl_swap_script ${CMAKE_CURRENT_LIST_DIR}/rtl_swap_test.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_mrca_rtl_swap_script})
file(STRINGS ${_mrca_rtl_swap_script} _mrca_rtl_swap_defs REGEX "^    def test_[A-Za-z0-9_]+\\(self")
foreach(_def IN LISTS _mrca_rtl_swap_defs)
  string(REGEX REPLACE "^    def test_([A-Za-z0-9_]+)\\(.*" "\\1" _name "${_def}")
  add_test(NAME scenarios.${_name}
           COMMAND ${Python3_EXECUTABLE} ${_mrca_rtl_swap_script} $<TARGET_FILE:mrca> test_${_name})
  set_tests_properties(scenarios.${_name} PROPERTIES LABELS "scenarios;rtl" TIMEOUT 300)
endforeach()
