# mrca spec: the hardware handoff package (docs/spec.md), label spec. The
# simulator tests run every testbench on Icarus Verilog and Verilator. The
# datasheets' areas come from Yosys through one synth cache, shared with the
# explore suite (the default architecture's variants are the same keys): the
# fixture test fills it, the others reuse it. Tests that only read a package
# share one per set of options (spec_packages.py, MRCA_SPEC_PACKAGES).
set(spec_env "MRCA_SPEC_SYNTH_CACHE=${MRCA_TEST_SYNTH_CACHE}" "MRCA_SPEC_PACKAGES=${CMAKE_CURRENT_BINARY_DIR}/packages")
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/spec_test.py spec spec 900 ENVIRONMENT ${spec_env}
  FIXTURE spec_synth SETUP test_datasheet_resources_are_what_yosys_gives_each_variant)
# The control plane: the accelerator top, the scheduler and the controller
# over whole control steps; the same synth cache (the datapath's datasheets).
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/spec_control_test.py spec_control spec 900
  ENVIRONMENT ${spec_env} REQUIRES spec_synth)
