# Tests of the `mrca` command line: the golden blocks, the timed model, synth.
mrca_add_python_tests(${CMAKE_CURRENT_LIST_DIR}/eval_cli_test.py cli cli 120)
# 300 s: synth all runs Yosys on every block (about a minute here).
mrca_add_python_tests(${CMAKE_CURRENT_LIST_DIR}/timed_cli_test.py cli cli 300)
