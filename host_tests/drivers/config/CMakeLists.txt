tt_add_gtest(test_drivers_config
  SOURCES board_config_test.cpp
  LIBS tt::drivers)
target_compile_definitions(test_drivers_config PRIVATE
  TT_EXAMPLE_CONFIG="${CMAKE_SOURCE_DIR}/board/linux/dist/steering.conf")
