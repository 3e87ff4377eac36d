# Simulated board for host tests and the simulator (host only): every *.cpp here.
file(GLOB TT_BOARD_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tt_board_sim STATIC ${TT_BOARD_SIM_SOURCES})
add_library(tt::board_sim ALIAS tt_board_sim)
target_include_directories(tt_board_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tt_board_sim PUBLIC tt_board_api tt::drivers)
tt_control_path(tt_board_sim)
