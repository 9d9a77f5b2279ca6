# Tests of the `mrca` command line: the golden blocks, the timed model, synth.
mrca_add_python_tests(${CMAKE_CURRENT_LIST_DIR}/eval_cli_test.py cli cli 120)
# 900 s (the test's own limit): synth all runs Yosys on every block, about a
# minute on an idle 2-core machine and over five when it is shared.
mrca_add_python_tests(${CMAKE_CURRENT_LIST_DIR}/timed_cli_test.py cli cli 900)
# These synthesise the explore suite's variants through its cache, after
# its fixture has filled it with Yosys's results (the shared controllers'
# point is its controllers axis test's: whichever runs first synthesises it,
# the other waits for it on the cache's lock).
foreach(name test_synth_all_every_block_synthesises_and_totals_for_n_robots
             test_synth_scheduler_with_neighbour_selection_holds_the_block
             test_synth_scheduler_with_shared_controllers_is_the_state_memory_scheduler)
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "MRCA_TEST_SYNTH_CACHE=${MRCA_TEST_SYNTH_CACHE}"
                       FIXTURES_REQUIRED explore_synth)
endforeach()
