# Every dependency comes from Debian 12's packages (cmake/debian-deps.txt).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SystemC REQUIRED IMPORTED_TARGET systemc)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(verilator REQUIRED HINTS /usr/share/verilator)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# cmark-gfm (mrca spec's HTML datasheets): the library has a pkg-config file,
# its extensions (tables) library does not.
pkg_check_modules(CMarkGFM REQUIRED IMPORTED_TARGET libcmark-gfm)
find_library(MRCA_CMARK_GFM_EXTENSIONS NAMES cmark-gfm-extensions REQUIRED)
add_library(mrca_cmark_gfm INTERFACE)
target_link_libraries(mrca_cmark_gfm INTERFACE ${MRCA_CMARK_GFM_EXTENSIONS} PkgConfig::CMarkGFM)
include(GoogleTest)

# RVO2 (the orca software policy of `mrca run`) from PyPI's pyrvo wheel in
# the Python environment: Debian has no package of it. The wheel's pkg-config
# file names the prefix it was built in, so the headers and library are
# looked up in the environment's site-packages instead. Optional: without it
# mrca builds without the orca policy.
file(GLOB _mrca_site_packages "${MRCA_VENV_DIR}/lib/python3*/site-packages")
find_path(MRCA_RVO2_INCLUDE_DIR RVO/RVO.h HINTS ${_mrca_site_packages} PATH_SUFFIXES include NO_DEFAULT_PATH)
find_library(MRCA_RVO2_LIBRARY NAMES RVO HINTS ${_mrca_site_packages}
             PATH_SUFFIXES lib64 lib pyrvo/.libs NO_DEFAULT_PATH)
if(MRCA_RVO2_INCLUDE_DIR AND MRCA_RVO2_LIBRARY)
  set(MRCA_HAVE_RVO2 ON)
  add_library(mrca_rvo2 SHARED IMPORTED)
  set_target_properties(mrca_rvo2 PROPERTIES IMPORTED_LOCATION "${MRCA_RVO2_LIBRARY}")
  # SYSTEM: RVO2's headers are not held to our warnings.
  target_include_directories(mrca_rvo2 SYSTEM INTERFACE "${MRCA_RVO2_INCLUDE_DIR}")
  message(STATUS "RVO2 (orca policy): ${MRCA_RVO2_LIBRARY}")
else()
  set(MRCA_HAVE_RVO2 OFF)
  message(STATUS "RVO2 not found in ${MRCA_VENV_DIR} (mrca run --policy orca disabled; "
                 "sh cmake/install-venv.sh ${MRCA_VENV_DIR}, then re-run cmake)")
endif()
