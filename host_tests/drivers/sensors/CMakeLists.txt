tt_add_gtest(test_drivers_sensors
  SOURCES calibration_test.cpp angle_sensors_test.cpp angle_sensors_sim_test.cpp
  LIBS tt::drivers tt::board_sim)
