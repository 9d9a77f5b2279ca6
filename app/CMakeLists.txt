# The `mrca` command line (docs/design.md, Command line; docs/eval.md).
add_executable(mrca
  main.cpp
  eval.cpp
  eval_blocks.cpp
  eval_tlm.cpp
  eval_rtl.cpp
  options.cpp
  rtl_options.cpp
  accel.cpp
  synth.cpp
  run.cpp
  scenario_cmd.cpp
  explore.cpp
  spec.cpp
  spec_tb.cpp
  spec_diagram.cpp
  spec_control.cpp
  spec_wave.cpp
  spec_html.cpp
)
target_compile_definitions(mrca PRIVATE MRCA_VERSION="${PROJECT_VERSION}" MRCA_RTL_DIR="${PROJECT_SOURCE_DIR}/rtl/src"
                                        MRCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(mrca PRIVATE mrca_rtl mrca_cosim mrca_scenario mrca_system mrca_golden mrca_config mrca_warnings CLI11::CLI11 nlohmann_json::nlohmann_json
                           mrca_cmark_gfm)
# `mrca run` draws its plot with this script, found beside the binary (or,
# failing that, in the source tree through the definition below).
configure_file(plot_trajectories.py ${CMAKE_CURRENT_BINARY_DIR}/plot_trajectories.py COPYONLY)
target_compile_definitions(mrca PRIVATE MRCA_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_trajectories.py")
# `mrca explore` runs the sweep engine (explore/) with the venv that the
# set-up creates (cmake/install-venv.sh, from the Makefile's configure step).
target_compile_definitions(mrca PRIVATE MRCA_EXPLORE_DIR="${PROJECT_SOURCE_DIR}/explore"
                                        MRCA_VENV_PYTHON="${MRCA_VENV_DIR}/bin/python3")
# `mrca spec` renders its timing diagrams with WaveDrom from the same venv.
target_compile_definitions(mrca PRIVATE MRCA_VENV_WAVEDROM="${MRCA_VENV_DIR}/bin/yowasp-wavedrom")
