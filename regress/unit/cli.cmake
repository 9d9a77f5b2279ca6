# Tests of the `mrca` command line: the golden blocks, the timed model, synth.
mrca_add_python_tests(${CMAKE_CURRENT_LIST_DIR}/eval_cli_test.py cli cli 120)
# 900 s (the test's own limit): synth all runs Yosys on every block, about a
# minute on an idle 2-core machine and over five when it is shared.
mrca_add_python_tests(${CMAKE_CURRENT_LIST_DIR}/timed_cli_test.py cli cli 900)
