add_library(tt_board_linux STATIC cycle_clock_linux.cpp)
add_library(tt::board ALIAS tt_board_linux)
target_link_libraries(tt_board_linux PUBLIC tt_board_api)
tt_control_path(tt_board_linux)
