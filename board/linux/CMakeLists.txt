# Linux PLC board (x86-64 host and aarch64). Sources: every *.cpp here.
file(GLOB TT_BOARD_LINUX_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tt_board_linux STATIC ${TT_BOARD_LINUX_SOURCES})
add_library(tt::board ALIAS tt_board_linux)
target_include_directories(tt_board_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tt_board_linux PUBLIC tt_board_api tt::drivers)
tt_control_path(tt_board_linux)
