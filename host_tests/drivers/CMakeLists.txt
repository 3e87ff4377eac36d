tt_add_gtest(test_drivers
  SOURCES crc_test.cpp
  LIBS tt::drivers)
