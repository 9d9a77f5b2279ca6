# The closed loop (docs/closed_loop.md): the ODE world as a SystemC module
# stepped inside the kernel, driving the timed accelerator through its port.
add_library(mrca_cosim STATIC
  sampler.cpp
  closed_loop.cpp
  report.cpp
)
target_include_directories(mrca_cosim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrca_cosim
  PUBLIC mrca_system mrca_world mrca_control mrca_scenario Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE mrca_warnings)
