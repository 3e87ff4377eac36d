tt_add_gtest(test_fw_control SOURCES pid_fx_test.cpp LIBS tt::firmware)
