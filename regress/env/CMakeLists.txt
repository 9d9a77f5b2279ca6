# Tests of the robot world, the wheel controllers and the scenarios
# (env/, docs/world.md, docs/scenario.md). Plain GoogleTest: no SystemC here.
function(mrca_add_env_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mrca_world mrca_worlds mrca_control mrca_scenario mrca_warnings
                        Eigen3::Eigen GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS env)
endfunction()

mrca_add_env_test(contact_monitor_test contact_monitor_test.cpp)
mrca_add_env_test(world_test world_test.cpp)
mrca_add_env_test(wheel_controller_test wheel_controller_test.cpp)
mrca_add_env_test(closed_loop_drive_test closed_loop_drive_test.cpp)
mrca_add_env_test(scenario_validation_test scenario_validation_test.cpp)
mrca_add_env_test(scenario_generators_test scenario_generators_test.cpp)
mrca_add_env_test(kinematic_world_test kinematic_world_test.cpp)
