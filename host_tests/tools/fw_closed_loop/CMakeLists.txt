tt_add_gtest(test_fw_closed_loop SOURCES closed_loop_test.cpp LIBS tt::fw_closed_loop)
tt_add_gtest(test_fw_closed_loop_lap SOURCES closed_loop_lap_test.cpp LIBS tt::fw_closed_loop LABELS long)
