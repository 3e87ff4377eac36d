tt_add_gtest(test_drivers_crc
  SOURCES crc_test.cpp
  LIBS tt::drivers)
