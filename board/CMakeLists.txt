# board/: one HAL implementation per target; owns main() of the deployable images.
#   include/board/  what every board provides (cycle clock, ...)
#   cortex_m7/      bare-metal start-up, linker script, semihosting, SysTick cycle counter
#   linux/          Linux PLC board (host x86-64 and aarch64): clock, termios, SocketCAN, IIO
#   sim/            simulated board for host tests and the simulator (host only)
add_library(tt_board_api INTERFACE)
target_include_directories(tt_board_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tt_board_api INTERFACE tt::base)

if(TT_IS_MCU)
  add_subdirectory(cortex_m7)
else()
  add_subdirectory(linux)
endif()
if(TT_IS_HOST AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
