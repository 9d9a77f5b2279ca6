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
