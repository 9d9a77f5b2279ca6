# Benchmarks and measurements: run by hand (see README), never by ctest.
add_executable(cordic_error cordic_error.cpp)
target_link_libraries(cordic_error PRIVATE mrca_golden mrca_warnings nlohmann_json::nlohmann_json)

add_executable(tlm_step_rate tlm_step_rate.cpp)
target_link_libraries(tlm_step_rate PRIVATE mrca_system mrca_warnings)

# Closed-loop real-time factor, circle scene N = 3, 16, 64, all TLM (docs/closed_loop.md):
#   cmake --build build --target closed_loop_bench
add_custom_target(closed_loop_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_closed_loop_bench.py
          --mrca $<TARGET_FILE:mrca> --out ${CMAKE_CURRENT_BINARY_DIR}/closed_loop_rtf.json
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca run on circle scenes (N = 3, 16, 64), 3 repetitions each")

# The same at scale, with the 256-robot architecture and its neighbour
# selection (each robot's 8 nearest within 2 m), circles of 64 and 128:
#   cmake --build build --target closed_loop_scale_bench
add_custom_target(closed_loop_scale_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_closed_loop_bench.py
          --mrca $<TARGET_FILE:mrca> --robots 64,128
          --arch ${PROJECT_SOURCE_DIR}/arch/swarm_256.json
          --config ${CMAKE_CURRENT_SOURCE_DIR}/select_8_within_2m.json
          --out ${CMAKE_CURRENT_BINARY_DIR}/closed_loop_rtf_scale.json
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca run on circles of 64 and 128, swarm-256 with neighbour selection, 3 repetitions each")

# RTL twins against TLM and golden (docs/bridge.md): per-block evaluations per
# second, and mrca run all-TLM / --rtl mixes / all (wall, RTF, ratios):
#   cmake --build build --target rtl_bench
if(TARGET mrca_rtl)
  add_executable(rtl_block_rate rtl_block_rate.cpp)
  target_link_libraries(rtl_block_rate PRIVATE mrca_rtl mrca_system mrca_warnings)
  # The replay snapshot's cost per Verilated variant: build/regress/bench/snapshot_cost
  add_executable(snapshot_cost snapshot_cost.cpp)
  target_link_libraries(snapshot_cost PRIVATE mrca_rtl mrca_golden mrca_warnings nlohmann_json::nlohmann_json)

  add_custom_target(rtl_bench
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_rtl_bench.py
            --mrca $<TARGET_FILE:mrca> --block-rate $<TARGET_FILE:rtl_block_rate>
            --out ${CMAKE_CURRENT_BINARY_DIR}/rtl_bench.json
    DEPENDS mrca rtl_block_rate
    USES_TERMINAL
    COMMENT "mrca run all-TLM vs --rtl mixes and all (default scene, circle of 8), and rtl_block_rate")
endif()

# mrca (rvo, thesis) beside ORCA (RVO2, three symmetry breakings) in the
# kinematic world and ODE (docs/peer_orca.md; record in
# regress/bench/results/peer_orca/):
#   cmake --build build --target peer_orca_bench
add_custom_target(peer_orca_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/peer_orca.py
          --mrca $<TARGET_FILE:mrca> --out ${CMAKE_CURRENT_BINARY_DIR}/peer_orca
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca run: rvo, thesis and ORCA on circles, random scenes, thesis scenes, head-on and crossing")

# The closed loop at scale, given time: the circles of 64, 128 and 256 and
# random dense scenes of 128 and 256 run up to 400 s of robot time, robots
# home by the scene's duration and by then, makespan against the ideal
# (docs/closed_loop.md "At scale, given time"; record in
# regress/bench/results/scale_arrival/):
#   cmake --build build --target scale_arrival_bench
add_custom_target(scale_arrival_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scale_arrival.py
          --mrca $<TARGET_FILE:mrca> --out ${CMAKE_CURRENT_BINARY_DIR}/scale_arrival --ode-seeds 1
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca run: rvo on circles of 64 to 256 and random dense scenes of 128 and 256, up to 400 s each")

# The same with rvo make way on (regress/bench/make_way.json; seeds 1-3 in
# both worlds; record in regress/bench/results/scale_arrival_make_way/):
#   cmake --build build --target scale_arrival_make_way_bench
add_custom_target(scale_arrival_make_way_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scale_arrival.py
          --mrca $<TARGET_FILE:mrca> --out ${CMAKE_CURRENT_BINARY_DIR}/scale_arrival_make_way
          --config ${CMAKE_CURRENT_SOURCE_DIR}/make_way.json
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca run: rvo with make way on circles of 64 to 256 and random dense scenes of 128 and 256, up to 400 s each")

# The rvo policy in closed loop against one parameter, here the radius
# against parked robots (docs/closed_loop.md "The margin against parked
# robots"; record in regress/bench/results/policy_sweep_r2_reached/):
#   cmake --build build --target policy_sweep_bench
add_custom_target(policy_sweep_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/policy_sweep.py
          --mrca $<TARGET_FILE:mrca> --out ${CMAKE_CURRENT_BINARY_DIR}/policy_sweep
          --key r2_reached --values 429496,377487,352741,328834,283535 --ode-max-robots 64
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca run: rvo on the ORCA comparison's scenes for five radii against parked robots")

# 256 robots on arch/swarm_256.json, with and without neighbour selection:
# latency at 200 MHz, collision-unit work, the units' area (record in
# regress/bench/results/swarm_256.json):
#   cmake --build build --target swarm_bench
add_custom_target(swarm_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_swarm_bench.py
          --mrca $<TARGET_FILE:mrca> --out ${CMAKE_CURRENT_BINARY_DIR}/swarm_256.json
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca accel: 256 crowded robots and a circle of 256 on arch/swarm_256.json; mrca synth of its units")

# The same workloads with selection on arch/swarm_256_grid.json (the spatial
# grid instead of 8 distance lanes; record in
# regress/bench/results/swarm_256_grid.json):
#   cmake --build build --target swarm_grid_bench
add_custom_target(swarm_grid_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_swarm_bench.py
          --mrca $<TARGET_FILE:mrca> --arch ${PROJECT_SOURCE_DIR}/arch/swarm_256_grid.json --steps-all 0
          --out ${CMAKE_CURRENT_BINARY_DIR}/swarm_256_grid.json
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca accel: 256 crowded robots and a circle of 256 on arch/swarm_256_grid.json; mrca synth of its units")

# The same workloads with selection on swarm_256's units, one controller per
# robot against 128 ... 4 shared controllers reading a state memory (record
# in regress/bench/results/shared_controllers_256.json):
#   cmake --build build --target shared_controllers_bench
add_custom_target(shared_controllers_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_shared_controllers_bench.py
          --mrca $<TARGET_FILE:mrca> --out ${CMAKE_CURRENT_BINARY_DIR}/shared_controllers_256.json
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca accel: 256 robots on swarm_256's units with 256, 128, ..., 4 controllers")

# The RTL shared control plane's simulation speed against the TLM's: the
# closed loop on a circle of 64 on arch/swarm_256_16_controllers.json, all-TLM
# and --rtl controller,scheduler (record in
# regress/bench/results/rtl_bench_shared_controllers.json):
#   cmake --build build --target rtl_shared_controllers_bench
add_custom_target(rtl_shared_controllers_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_rtl_bench.py
          --mrca $<TARGET_FILE:mrca> --no-block-rate --reps 3 --circle 64 --only controller,scheduler
          --arch ${PROJECT_SOURCE_DIR}/arch/swarm_256_16_controllers.json
          --param-config ${CMAKE_CURRENT_SOURCE_DIR}/select_8_within_2m.json
          --out ${CMAKE_CURRENT_BINARY_DIR}/rtl_bench_shared_controllers.json
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca run: circle of 64 on 16 shared controllers, TLM against the RTL control plane")

# Area (mrca synth, Yosys) against step latency (mrca accel), per architecture
# (docs/synth.md):
#   cmake --build build --target area_bench
add_custom_target(area_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_area_bench.py
          --mrca $<TARGET_FILE:mrca> --out ${CMAKE_CURRENT_BINARY_DIR}/area_bench.json
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca synth all --robots 8 and mrca accel on 200 random steps, per architecture")

# Closed-loop step latency (mrca run, the thesis scenes) and area (mrca synth
# --robots 3) of thesis_parallel, serial_cordic and fast_3 (README "The
# fastest architecture for 3 robots"; record in
# regress/bench/results/step_latency_3.json):
#   cmake --build build --target step_latency_bench
add_custom_target(step_latency_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_step_latency_bench.py
          --mrca $<TARGET_FILE:mrca> --out ${CMAKE_CURRENT_BINARY_DIR}/step_latency.json
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca run on the thesis scenes and mrca synth all --robots 3, per architecture")

# The shipped exploration spaces, cold and warm, with their reports
# (docs/explore.md; record in regress/bench/results/explore/):
#   cmake --build build --target explore_bench
add_custom_target(explore_bench
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_explore_bench.py
          --mrca $<TARGET_FILE:mrca> --out ${CMAKE_CURRENT_BINARY_DIR}/explore
          --record ${CMAKE_CURRENT_BINARY_DIR}/explore-record
  DEPENDS mrca
  USES_TERMINAL
  COMMENT "mrca explore over arch/spaces/shared_vs_parallel.json and scaling.json, cold and warm")
