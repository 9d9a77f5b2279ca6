# update_unit and collision_unit (rtl/src): equivalence with tlm/golden over
# Verilated --cc models (label equiv), Verilator lint (label lint) and a Yosys
# synthesis check (label synth). docs/rtl_update_collision.md describes them.
set(UC_RTL ${PROJECT_SOURCE_DIR}/rtl/src)
find_program(UC_VERILATOR verilator HINTS ${VERILATOR_ROOT}/bin /usr/bin REQUIRED)
find_program(UC_YOSYS yosys)

# One executable per block, each holding every configuration of the block as
# its own --cc model (distinct PREFIXes, one Verilator runtime). The field
# tables come from mrca_axis, which has no SystemC (a --cc model must not
# meet SystemC).
# ctest names: <block>.<configuration>.<check>, e.g.
# update_unit.IterativeTFracBits0.RandomContinuous.
function(uc_equiv_test name block)
  add_executable(${name} ${name}.cpp)
  set_source_files_properties(${name}.cpp PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Verilator's own headers are not ours to warn about.
  target_include_directories(${name} SYSTEM PRIVATE ${VERILATOR_ROOT}/include)
  target_link_libraries(${name} PRIVATE mrca_axis mrca_golden GTest::gtest_main)
  gtest_discover_tests(${name} TEST_PREFIX ${block}. DISCOVERY_TIMEOUT 60 PROPERTIES LABELS equiv)
endfunction()

# uc_verilate(target source PREFIX -Gparam=value...): one configuration.
# --x-initial unique with randReset(2) in the bench: registers start random,
# so the tests also prove the reset. -y finds the shared axis_unit_pipe.v.
function(uc_verilate target source prefix)
  get_filename_component(top ${source} NAME_WE)
  verilate(${target} SOURCES ${UC_RTL}/${source} PREFIX ${prefix} TOP_MODULE ${top}
    VERILATOR_ARGS -Wall -y ${UC_RTL} --x-assign unique --x-initial unique ${ARGN}
    OPT_FAST -O2)
endfunction()

uc_equiv_test(update_unit_equiv_test update_unit)
uc_verilate(update_unit_equiv_test update_unit.v Vupdate_unit_iter    -GPipelined=0 -GTFracBits=0)
uc_verilate(update_unit_equiv_test update_unit.v Vupdate_unit_pipe    -GPipelined=1 -GTFracBits=0)
uc_verilate(update_unit_equiv_test update_unit.v Vupdate_unit_iter_f8 -GPipelined=0 -GTFracBits=8)
uc_verilate(update_unit_equiv_test update_unit.v Vupdate_unit_pipe_f8 -GPipelined=1 -GTFracBits=8)

# The thesis-policy models take extreme horizons (their decision ignores tau,
# but within_horizon is still compared): tau 0 and 65535 besides rvo's 1024.
uc_equiv_test(collision_unit_equiv_test collision_unit)
uc_verilate(collision_unit_equiv_test collision_unit.v Vcollision_unit_iter_thesis -GPipelined=0 -GPolicy=0 -GTauQ8_8=0)
uc_verilate(collision_unit_equiv_test collision_unit.v Vcollision_unit_iter_rvo    -GPipelined=0 -GPolicy=1 -GTauQ8_8=1024)
uc_verilate(collision_unit_equiv_test collision_unit.v Vcollision_unit_pipe_thesis -GPipelined=1 -GPolicy=0 -GTauQ8_8=65535)
uc_verilate(collision_unit_equiv_test collision_unit.v Vcollision_unit_pipe_rvo    -GPipelined=1 -GPolicy=1 -GTauQ8_8=1024)

# Lint: every parameter combination that changes the generated logic
# (axis_unit_pipe.v through -y, with the parameters the units give it).
add_test(NAME lint.update_unit
  COMMAND sh -c "for p in 0 1; do for f in 0 8 16; do \"$0\" --lint-only -Wall -y \"$2\" -GPipelined=$p -GTFracBits=$f \"$1\" || exit 1; done; done"
          ${UC_VERILATOR} ${UC_RTL}/update_unit.v ${UC_RTL})
add_test(NAME lint.collision_unit
  COMMAND sh -c "for p in 0 1; do for c in 0 1; do \"$0\" --lint-only -Wall -y \"$2\" -GPipelined=$p -GPolicy=$c \"$1\" || exit 1; done; done"
          ${UC_VERILATOR} ${UC_RTL}/collision_unit.v ${UC_RTL})
set_tests_properties(lint.update_unit lint.collision_unit PROPERTIES LABELS lint TIMEOUT 60)

# Synthesis: each micro-architecture maps to Xilinx 7-series cells, with no
# latch and no combinational loop. `ctest -V` shows the cell counts;
# -flatten counts the shared axis_unit_pipe inside its unit, as mrca synth does.
if(UC_YOSYS)
  foreach(block update_unit collision_unit)
    foreach(arch iterative pipelined)
      if(arch STREQUAL "iterative")
        set(p 0)
      else()
        set(p 1)
      endif()
      add_test(NAME synth.${block}.${arch}
        COMMAND ${UC_YOSYS} -q -p "read_verilog -sv ${UC_RTL}/${block}.v; read_verilog -sv ${UC_RTL}/axis_unit_pipe.v; chparam -set Pipelined ${p} ${block}; hierarchy -check -top ${block}; proc; check -assert; synth_xilinx -flatten -top ${block}; select -assert-none t:LDCE t:LDPE t:$_DLATCH_*; tee -o /dev/stdout stat")
      set_tests_properties(synth.${block}.${arch} PROPERTIES LABELS synth TIMEOUT 120)
    endforeach()
  endforeach()
endif()
