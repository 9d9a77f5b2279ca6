# collision_unit (rtl/src/collision_unit.v): equivalence with tlm/golden over
# Verilated --cc models (label equiv), Verilator lint (label lint) and a Yosys
# synthesis check (label synth). docs/rtl_collision_unit.md describes them.
include(${CMAKE_CURRENT_LIST_DIR}/unit_equiv_common.cmake)

uc_equiv_test(collision_unit_equiv_test collision_unit)
uc_block_models(collision_unit_equiv_test collision_unit)

# Lint: every parameter combination that changes the generated logic
# (axis_unit_pipe.v through -y, with the parameters the unit gives it).
add_test(NAME lint.collision_unit
  COMMAND sh -c "for s in 0 1; do for p in 0 1; do for c in 0 1; do \"$0\" --lint-only -Wall --assert -y \"$2\" -I\"$2\" -GPipelined=$p -GPolicy=$c -GOutSlice=$s \"$1\" || exit 1; done; done; done"
          ${UC_VERILATOR} ${UC_RTL}/collision_unit.v ${UC_RTL})
set_tests_properties(lint.collision_unit PROPERTIES LABELS lint TIMEOUT 60)

uc_synth(collision_unit)
