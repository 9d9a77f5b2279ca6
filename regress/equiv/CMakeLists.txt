# RTL against the golden model: Verilated (--cc) models driven by C++
# testbenches, one GoogleTest binary per block family, plus a lint check of
# every RTL file. Each block family keeps its rules in its own .cmake file.
option(MRCA_RTL_TESTS "Build the RTL equivalence, lint and synthesis tests" ON)
if(NOT MRCA_RTL_TESTS)
  return()
endif()
file(GLOB MRCA_EQUIV_PARTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(part ${MRCA_EQUIV_PARTS})
  include(${part})
endforeach()
