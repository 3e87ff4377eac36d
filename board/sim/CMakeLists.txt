# Simulated board (host only): peripherals simulated at the level the drivers see them, for
# host tests and the simulator. May use the standard library. Sources: every *.cpp here
# (gnss_* = simulated GNSS receiver and UART; other peripherals add their own files).
file(GLOB TT_BOARD_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tt_board_sim STATIC ${TT_BOARD_SIM_SOURCES})
add_library(tt::board_sim ALIAS tt_board_sim)
target_include_directories(tt_board_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tt_board_sim PUBLIC tt_board_api tt::drivers)
tt_project_code(tt_board_sim)
