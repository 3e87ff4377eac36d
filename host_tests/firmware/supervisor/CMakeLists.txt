tt_add_gtest(test_fw_supervisor SOURCES supervisor_test.cpp LIBS tt::firmware)
