# Tests of the `mrca` command line, one ctest test per Python test method so
# that a failure is named. The names are read from the scripts themselves: a
# new test method is picked up at the next configure.
foreach(_mrca_cli_file eval_cli_test.py timed_cli_test.py)
  set(_mrca_cli_script ${CMAKE_CURRENT_LIST_DIR}/${_mrca_cli_file})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_mrca_cli_script})
  file(STRINGS ${_mrca_cli_script} _mrca_cli_defs REGEX "^    def test_[A-Za-z0-9_]+\\(self")
  foreach(_def IN LISTS _mrca_cli_defs)
    string(REGEX REPLACE "^    def (test_[A-Za-z0-9_]+)\\(.*" "\\1" _name "${_def}")
    add_test(NAME cli.${_name}
             COMMAND ${Python3_EXECUTABLE} ${_mrca_cli_script} $<TARGET_FILE:mrca> ${_name})
    set_tests_properties(cli.${_name} PROPERTIES LABELS cli TIMEOUT 120)
  endforeach()
endforeach()
