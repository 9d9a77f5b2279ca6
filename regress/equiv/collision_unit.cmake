# collision_unit (rtl/src/collision_unit.v): equivalence with tlm/golden over
# Verilated --cc models (label equiv), Verilator lint (label lint) and a Yosys
# synthesis check (label synth). docs/rtl_collision_unit.md describes them.
include(${CMAKE_CURRENT_LIST_DIR}/unit_equiv_common.cmake)

uc_equiv_test(collision_unit_equiv_test collision_unit)
uc_block_models(collision_unit_equiv_test collision_unit)

# Lint: every parameter combination that changes the generated logic
# (axis_unit_pipe.v through -y, with the parameters the unit gives it):
# both micro-architectures, then the pipelined one's shorter pipelines.
add_test(NAME lint.collision_unit
  COMMAND sh -c "for s in 0 1; do for p in 0 1; do for c in 0 1; do \"$0\" --lint-only -Wall --assert -y \"$2\" -I\"$2\" -GPipelined=$p -GPolicy=$c -GOutSlice=$s \"$1\" || exit 1; done; done; done; for g in 3 4 5; do for c in 0 1; do \"$0\" --lint-only -Wall --assert -y \"$2\" -I\"$2\" -GPipelined=1 -GStages=$g -GPolicy=$c \"$1\" || exit 1; done; done"
          ${UC_VERILATOR} ${UC_RTL}/collision_unit.v ${UC_RTL})
set_tests_properties(lint.collision_unit PROPERTIES LABELS lint TIMEOUT 60)

uc_synth(collision_unit)

# The shortest pipeline (collision_unit.stages 3, arch/fast_3.json) maps too.
if(UC_YOSYS)
  add_test(NAME synth.collision_unit.pipelined_stages3
    COMMAND ${UC_YOSYS} -q -p "read_verilog -sv -I${UC_RTL} ${UC_RTL}/collision_unit.v; read_verilog -sv -I${UC_RTL} ${UC_RTL}/axis_unit_pipe.v; chparam -set Pipelined 1 -set Stages 3 collision_unit; hierarchy -check -top collision_unit; proc; check -assert; synth_xilinx -flatten -top collision_unit; select -assert-none t:LDCE t:LDPE t:$_DLATCH_*; tee -o /dev/stdout stat")
  set_tests_properties(synth.collision_unit.pipelined_stages3 PROPERTIES LABELS synth TIMEOUT 120)
endif()
