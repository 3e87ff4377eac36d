tt_add_gtest(test_fw_app SOURCES app_test.cpp LIBS tt::firmware tt_fw_test_support)
