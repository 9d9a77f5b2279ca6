# The accelerator: controllers, scheduler, unit pools per the architecture,
# the world port, tracing and the latency report.
add_library(mrca_system STATIC
  architecture.cpp
  trace_recorder.cpp
  step_payload.cpp
  robot_controller.cpp
  scheduler.cpp
  control_plane.cpp
  accelerator.cpp
  accelerator_report.cpp
  timed_session.cpp
)
target_link_libraries(mrca_system PUBLIC mrca_blocks mrca_protocol mrca_config mrca_golden
  nlohmann_json::nlohmann_json PRIVATE mrca_warnings)
