# One approximately-timed TLM-2.0 module per block, computing through tlm/golden.
add_library(mrca_blocks STATIC
  update_unit.cpp
  collision_unit.cpp
  cordic.cpp
  velocity_selector.cpp
  neighbour_select.cpp
)
target_link_libraries(mrca_blocks PUBLIC mrca_protocol mrca_golden PRIVATE mrca_warnings)
