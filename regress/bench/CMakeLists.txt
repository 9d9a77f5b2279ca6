# Benchmarks and measurements: run by hand (see README), never by ctest.
add_executable(cordic_error cordic_error.cpp)
target_link_libraries(cordic_error PRIVATE mrca_golden mrca_warnings nlohmann_json::nlohmann_json)

add_executable(tlm_step_rate tlm_step_rate.cpp)
target_link_libraries(tlm_step_rate PRIVATE mrca_system mrca_warnings)
