# Scenario files, their validation and the built-in scenes (docs/scenario.md).
add_library(mrca_scenario STATIC
  scenario.cpp
  validate.cpp
  scenario_json.cpp
  generators.cpp
)
target_include_directories(mrca_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrca_scenario
  PUBLIC mrca_control mrca_robot_model Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE mrca_config mrca_warnings)
