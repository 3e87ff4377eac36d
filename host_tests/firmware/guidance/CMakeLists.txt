tt_add_gtest(test_fw_guidance SOURCES path_test.cpp reference_test.cpp LIBS tt::firmware)
