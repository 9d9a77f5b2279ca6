# rtl/src/mrca_axis_fields.vh and mrca_axis_widths.vh must be exactly what
# the field tables print (as docs/interfaces.md, regress/tlm); label lint,
# with the RTL checks.
add_test(NAME rtl_header_up_to_date
  COMMAND sh -c "\"$0\" --check \"$1/mrca_axis_fields.vh\" && \"$0\" --widths --check \"$1/mrca_axis_widths.vh\""
          $<TARGET_FILE:mrca_rtl_header> ${PROJECT_SOURCE_DIR}/rtl/src)
set_tests_properties(rtl_header_up_to_date PROPERTIES LABELS lint)

# The AXI4-Stream checker every block instantiates in simulation.
find_program(HDR_VERILATOR verilator HINTS ${VERILATOR_ROOT}/bin /usr/bin REQUIRED)
add_test(NAME lint.axis_checker
  COMMAND ${HDR_VERILATOR} --lint-only -Wall --assert -GDataWidth=344 --top-module axis_checker
          ${PROJECT_SOURCE_DIR}/rtl/src/axis_checker.v)
set_tests_properties(lint.axis_checker PROPERTIES LABELS lint TIMEOUT 60)
