tt_add_gtest(test_fw_est_ctrl SOURCES est_ctrl_test.cpp LIBS tt::firmware tt_fw_test_support)
