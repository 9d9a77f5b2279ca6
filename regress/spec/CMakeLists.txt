# mrca spec: the hardware handoff package (docs/spec.md), label spec. The
# simulator tests run every testbench on Icarus Verilog and Verilator. The
# datasheets' areas come from Yosys through one synth cache, shared with the
# explore suite (the default architecture's variants are the same keys): the
# fixture test fills it, the others reuse it. Tests that only read a package
# share one per set of options (spec_packages.py, MRCA_SPEC_PACKAGES).
set(spec_env "MRCA_SPEC_SYNTH_CACHE=${MRCA_TEST_SYNTH_CACHE}" "MRCA_SPEC_PACKAGES=${CMAKE_CURRENT_BINARY_DIR}/packages")
set(script ${CMAKE_CURRENT_SOURCE_DIR}/spec_test.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${script})
file(STRINGS ${script} defs REGEX "^    def test_[A-Za-z0-9_]+\\(self")
foreach(def IN LISTS defs)
  string(REGEX REPLACE "^    def (test_[A-Za-z0-9_]+)\\(.*" "\\1" name "${def}")
  add_test(NAME spec.${name} COMMAND ${Python3_EXECUTABLE} ${script} $<TARGET_FILE:mrca> ${name})
  set_tests_properties(spec.${name} PROPERTIES LABELS "spec" TIMEOUT 900
                       ENVIRONMENT "${spec_env}")
  if(name STREQUAL "test_datasheet_resources_are_what_yosys_gives_each_variant")
    set_tests_properties(spec.${name} PROPERTIES FIXTURES_SETUP spec_synth)
  else()
    set_tests_properties(spec.${name} PROPERTIES FIXTURES_REQUIRED spec_synth)
  endif()
endforeach()
# The control plane: the accelerator top, the scheduler and the controller
# over whole control steps; the same synth cache (the datapath's datasheets).
set(script ${CMAKE_CURRENT_SOURCE_DIR}/spec_control_test.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${script})
file(STRINGS ${script} defs REGEX "^    def test_[A-Za-z0-9_]+\\(self")
foreach(def IN LISTS defs)
  string(REGEX REPLACE "^    def (test_[A-Za-z0-9_]+)\\(.*" "\\1" name "${def}")
  add_test(NAME spec_control.${name} COMMAND ${Python3_EXECUTABLE} ${script} $<TARGET_FILE:mrca> ${name})
  set_tests_properties(spec_control.${name} PROPERTIES LABELS "spec" TIMEOUT 900
                       ENVIRONMENT "${spec_env}" FIXTURES_REQUIRED spec_synth)
endforeach()
