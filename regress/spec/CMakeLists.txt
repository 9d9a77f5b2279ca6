# mrca spec: the hardware handoff package (docs/spec.md), label spec. The
# simulator tests run every testbench on Icarus Verilog and Verilator.
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/spec_test.py spec spec 900)
