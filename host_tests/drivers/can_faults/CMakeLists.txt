# Actuator command configuration: every rejected field and the int16 raw saturation.
tt_add_gtest(test_drivers_actuator_config
  SOURCES actuator_config_test.cpp guidance_link_faults_test.cpp
  LIBS tt::drivers)
if(TT_SANITIZE AND TARGET test_drivers_actuator_config)
  target_compile_options(test_drivers_actuator_config PRIVATE -fno-sanitize=vptr)
endif()
