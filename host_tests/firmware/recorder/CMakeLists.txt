tt_add_gtest(test_fw_recorder SOURCES recorder_test.cpp LIBS tt::firmware)
