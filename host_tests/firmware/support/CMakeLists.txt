# Header-only firmware test doubles (fw_fakes.hpp).
add_library(tt_fw_test_support INTERFACE)
target_include_directories(tt_fw_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
