# The robot model (header only, no ODE): shared by the world, the wheel
# controllers and the scenario validation.
add_library(mrca_robot_model INTERFACE)
target_include_directories(mrca_robot_model INTERFACE ${PROJECT_SOURCE_DIR})

# The ODE world (docs/world.md). ODE stays a private dependency: world.hpp
# does not include it.
add_library(mrca_world STATIC
  contact_log.cpp
  ode_robot.cpp
  world.cpp
)
target_include_directories(mrca_world PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrca_world
  PUBLIC mrca_robot_model
  PRIVATE PkgConfig::ODE Eigen3::Eigen mrca_warnings)

# The worlds behind one interface (physics.hpp): ODE with its wheel
# controllers, and the kinematic discs. The closed loop links this.
add_library(mrca_worlds STATIC
  physics.cpp
  ode_physics.cpp
  kinematic_world.cpp
  pair_list.cpp
)
target_include_directories(mrca_worlds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrca_worlds
  PUBLIC mrca_world mrca_control mrca_robot_model Eigen3::Eigen
  PRIVATE mrca_warnings)
