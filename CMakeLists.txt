cmake_minimum_required(VERSION 3.25)
project(mrca VERSION 0.1.0 LANGUAGES CXX)

# SystemC 2.3.4 from Debian is built as C++17 (docs/design.md, Toolchain).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# The Python environment with the PyPI packages (Optuna) that `mrca explore`
# and its tests run in; the Makefile's set-up creates it (cmake/install-venv.sh).
set(MRCA_VENV_DIR "${CMAKE_BINARY_DIR}/venv" CACHE PATH "Python environment of mrca explore")
set(MRCA_VENV_PYTHON "${MRCA_VENV_DIR}/bin/python3")

include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)

enable_testing()

add_subdirectory(tlm)
add_subdirectory(rtl)
add_subdirectory(app)
add_subdirectory(regress)
add_subdirectory(env)
