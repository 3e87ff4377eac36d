tt_add_gtest(test_fw_scheduler SOURCES scheduler_test.cpp LIBS tt::firmware)
