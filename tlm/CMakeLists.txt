# Number formats and the untimed bit-exact golden model (no SystemC).
add_library(mrca_golden STATIC
  fixed/formats.cpp
  golden/update_unit.cpp
  golden/collision_unit.cpp
  golden/cordic.cpp
  golden/cordic_error.cpp
  golden/velocity_selector.cpp
  golden/path_planner.cpp
  golden/robot_controller.cpp
  golden/neighbour_select.cpp
)
target_include_directories(mrca_golden PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrca_golden PRIVATE mrca_warnings)
add_subdirectory(config)
add_subdirectory(protocol)
add_subdirectory(blocks)
add_subdirectory(system)
