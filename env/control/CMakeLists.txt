# Wheel controllers: commanded (vx, vy) -> wheel speeds (docs/world.md).
# Pure math on Eigen; no ODE.
add_library(mrca_control STATIC
  diff_drive.cpp
  smooth_controller.cpp
  turn_then_drive.cpp
  wheel_controller.cpp
)
target_include_directories(mrca_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrca_control PUBLIC mrca_robot_model Eigen3::Eigen PRIVATE mrca_warnings)
