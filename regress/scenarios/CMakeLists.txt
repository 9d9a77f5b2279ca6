# Closed-loop scenario tests (docs/closed_loop.md): `mrca run` on real scenes.
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_test.py scenarios scenarios 300)
# RTL swap in the closed loop (docs/bridge.md): all-TLM and --rtl um / cd /
# um,cd give identical trajectories, summaries and traces.
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/rtl_swap_test.py scenarios "scenarios;rtl" 300)
