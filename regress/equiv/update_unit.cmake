# update_unit (rtl/src/update_unit.v): equivalence with tlm/golden over
# Verilated --cc models (label equiv), Verilator lint (label lint) and a Yosys
# synthesis check (label synth). docs/rtl_update_unit.md describes them.
include(${CMAKE_CURRENT_LIST_DIR}/unit_equiv_common.cmake)

uc_equiv_test(update_unit_equiv_test update_unit)
uc_block_models(update_unit_equiv_test update_unit)

# Lint: every parameter combination that changes the generated logic
# (axis_unit_pipe.v through -y, with the parameters the unit gives it).
add_test(NAME lint.update_unit
  COMMAND sh -c "for s in 0 1; do for p in 0 1; do for f in 0 8 16; do \"$0\" --lint-only -Wall --assert -y \"$2\" -I\"$2\" -GPipelined=$p -GTFracBits=$f -GOutSlice=$s \"$1\" || exit 1; done; done; done"
          ${UC_VERILATOR} ${UC_RTL}/update_unit.v ${UC_RTL})
set_tests_properties(lint.update_unit PROPERTIES LABELS lint TIMEOUT 60)

uc_synth(update_unit)

# The optional register slice (OutSlice = 1): same beats as without it, and
# the m_tready -> s_tready path cut (ctest names update_unit.OutSlice.*).
uc_equiv_test(unit_slice_test update_unit)
uc_verilate(unit_slice_test update_unit.v Vupdate_unit_iter_slice0 -GPipelined=0 -GTFracBits=8 -GOutSlice=0)
uc_verilate(unit_slice_test update_unit.v Vupdate_unit_iter_slice1 -GPipelined=0 -GTFracBits=8 -GOutSlice=1)
uc_verilate(unit_slice_test update_unit.v Vupdate_unit_pipe_slice0 -GPipelined=1 -GTFracBits=8 -GOutSlice=0)
uc_verilate(unit_slice_test update_unit.v Vupdate_unit_pipe_slice1 -GPipelined=1 -GTFracBits=8 -GOutSlice=1)
