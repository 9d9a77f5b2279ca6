# Parameters as JSON (docs/config.md) and the strict JSON field reader that the
# CLI's inputs share.
add_library(mrca_config STATIC
  json_fields.cpp
  params_json.cpp
)
target_include_directories(mrca_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrca_config PUBLIC mrca_golden nlohmann_json::nlohmann_json PRIVATE mrca_warnings)
