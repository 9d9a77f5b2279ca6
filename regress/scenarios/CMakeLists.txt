# Closed-loop scenario tests (docs/closed_loop.md): `mrca run` on real scenes.
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_test.py scenarios scenarios 300)
# RTL swap in the closed loop (docs/bridge.md): all-TLM and --rtl um / cd /
# um,cd give identical trajectories, summaries and traces.
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/rtl_swap_test.py scenarios "scenarios;rtl" 300)
# Byte-identical outputs: a handful of scenes against the SHA-256 digests in
# reference_outputs.json (recorded before a refactoring that must not change
# behaviour; re-record with reference_outputs_test.py --record).
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/reference_outputs_test.py scenarios "scenarios;reference" 120)
# The kinematic world and the software policies (orca, direct) in the closed
# loop: disc overlaps, command latency, determinism, head-on pairs.
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/world_policy_test.py scenarios "scenarios;world" 120)
# The ORCA comparison's --quick scenes (regress/bench/peer_orca.py): every
# row, numbers equal to the runs' summaries.
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/peer_orca_test.py scenarios "scenarios;peer" 300)
