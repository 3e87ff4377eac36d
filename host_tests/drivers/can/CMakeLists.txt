tt_add_gtest(test_drivers_can
  SOURCES j1939_test.cpp isobus_guidance_test.cpp
  LIBS tt::drivers)
# Against the simulated board (host builds only: board/sim is host-only).
if(TARGET tt::board_sim)
  tt_add_gtest(test_drivers_can_sim
    SOURCES tx_mailbox_test.cpp actuator_command_test.cpp guidance_link_sim_test.cpp
    LIBS tt::drivers tt::board_sim)
endif()
