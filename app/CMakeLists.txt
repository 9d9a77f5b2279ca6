# The `mrca` command line (DESIGN.md section 5, docs/eval.md).
add_executable(mrca
  main.cpp
  eval.cpp
  eval_blocks.cpp
  eval_tlm.cpp
  options.cpp
  accel.cpp
)
target_compile_definitions(mrca PRIVATE MRCA_VERSION="${PROJECT_VERSION}")
target_link_libraries(mrca PRIVATE mrca_system mrca_golden mrca_config mrca_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
