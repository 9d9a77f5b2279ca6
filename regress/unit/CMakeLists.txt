mrca_add_gtest(fixed_formats_test fixed_formats_test.cpp)
mrca_add_gtest(update_unit_test update_unit_test.cpp)
mrca_add_gtest(collision_unit_test collision_unit_test.cpp)
mrca_add_gtest(cordic_test cordic_test.cpp)
mrca_add_gtest(velocity_selector_test velocity_selector_test.cpp)
mrca_add_gtest(robot_controller_test robot_controller_test.cpp)
mrca_add_gtest(neighbour_select_test neighbour_select_test.cpp)
include(cli.cmake)
# The repository documents itself: no external citations, no dangling doc paths.
mrca_add_python_tests(${CMAKE_CURRENT_LIST_DIR}/repo_docs_test.py docs docs 60)
# A file's folder says what it may include (docs/design.md "Repository layout").
mrca_add_python_tests(${CMAKE_CURRENT_LIST_DIR}/layout_test.py layout unit 60)
