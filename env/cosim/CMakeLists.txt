# The closed loop (docs/closed_loop.md): the robot world (ODE or kinematic) as
# a SystemC module stepped inside the kernel, driving the timed accelerator
# through its port, or a software policy (orca, direct).
add_library(mrca_cosim STATIC
  sampler.cpp
  closed_loop.cpp
  report.cpp
  software_policy.cpp
)
target_include_directories(mrca_cosim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrca_cosim
  PUBLIC mrca_system mrca_worlds mrca_control mrca_scenario Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE mrca_warnings)
# orca: RVO2 from the pyrvo wheel in the venv (cmake/Dependencies.cmake).
# Without it the library has no orca policy and says how to get one.
if(MRCA_HAVE_RVO2)
  target_sources(mrca_cosim PRIVATE orca_policy.cpp)
  target_compile_definitions(mrca_cosim PRIVATE MRCA_HAVE_RVO2=1)
  target_link_libraries(mrca_cosim PRIVATE mrca_rvo2)
endif()
