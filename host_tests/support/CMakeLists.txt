# OBJECT library: the guard's objects go straight into every test executable, so the
# __wrap_* definitions are present whatever the archive order (gtest calls free too).
add_library(tt_test_support OBJECT alloc_guard.cpp)
target_include_directories(tt_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tt_test_support PUBLIC GTest::gtest)
tt_project_code(tt_test_support)
# Route the C allocation functions through the guard (operator new/delete are replaced in
# alloc_guard.cpp, which works across shared libraries too).
target_link_options(tt_test_support INTERFACE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free)
