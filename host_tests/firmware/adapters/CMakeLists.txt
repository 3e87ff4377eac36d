tt_add_gtest(test_fw_adapters SOURCES driver_adapters_test.cpp LIBS tt::firmware)
