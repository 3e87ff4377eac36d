# The Linux PLC controller's path file (board/linux/main/path_file.hpp).
if(TARGET tt_board_linux_path)
  tt_add_gtest(test_board_steering SOURCES path_file_test.cpp LIBS tt_board_linux_path)
  target_compile_definitions(test_board_steering PRIVATE
    TT_SHIPPED_PATH="${CMAKE_SOURCE_DIR}/board/linux/dist/path.csv")
endif()
