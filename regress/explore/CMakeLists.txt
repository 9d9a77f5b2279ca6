# `mrca explore` (explore/): the sweep engine, driven through the real
# command line, in the venv the set-up creates (it holds Optuna). One synth
# cache for the whole suite: the first test fills it, the others reuse it.
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/explore_cli_test.py explore explore 900
  PYTHON ${MRCA_VENV_PYTHON} ENVIRONMENT "MRCA_EXPLORE_SYNTH_CACHE=${MRCA_TEST_SYNTH_CACHE}"
  FIXTURE explore_synth SETUP test_warm_synth_cache_returns_what_yosys_returns)
