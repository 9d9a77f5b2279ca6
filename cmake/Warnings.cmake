# Project targets compile warning-clean under -Wall -Wextra.
add_library(mrca_warnings INTERFACE)
target_compile_options(mrca_warnings INTERFACE -Wall -Wextra -Wshadow)
