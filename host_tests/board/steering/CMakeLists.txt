# The Linux PLC controller (board/linux/main): its path file, and its 100 Hz I/O cycle on the
# simulated board (host only: board/sim).
if(TARGET tt_board_linux_main)
  tt_add_gtest(test_board_steering SOURCES path_file_test.cpp LIBS tt_board_linux_main)
  target_compile_definitions(test_board_steering PRIVATE
    TT_SHIPPED_PATH="${CMAKE_SOURCE_DIR}/board/linux/dist/path.csv")
endif()
if(TARGET tt_board_linux_main AND TARGET tt::board_sim)
  tt_add_gtest(test_board_steering_io SOURCES plc_io_test.cpp LIBS tt_board_linux_main tt::board tt::board_sim)
  target_compile_definitions(test_board_steering_io PRIVATE
    TT_EXAMPLE_CONFIG="${CMAKE_SOURCE_DIR}/board/linux/dist/steering.conf")
  if(TT_SANITIZE)
    target_compile_options(test_board_steering_io PRIVATE -fno-sanitize=vptr)
  endif()
endif()
