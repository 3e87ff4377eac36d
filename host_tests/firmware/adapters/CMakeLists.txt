tt_add_gtest(test_fw_adapters SOURCES driver_adapters_test.cpp solver_adapters_test.cpp LIBS tt::firmware)
# CanLink against the drivers' CanNode on board/sim's simulated bus and valve (host only).
if(TARGET tt::board_sim)
  tt_add_gtest(test_fw_can_link SOURCES can_link_test.cpp LIBS tt::firmware tt::board_sim)
endif()
