tt_add_gtest(test_recorder_decode SOURCES recorder_decode_test.cpp LIBS tt::recorder_decode)
