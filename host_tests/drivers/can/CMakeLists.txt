tt_add_gtest(test_drivers_can
  SOURCES j1939_test.cpp isobus_guidance_test.cpp tx_mailbox_test.cpp actuator_command_test.cpp
          guidance_link_sim_test.cpp
  LIBS tt::drivers tt::board_sim)
