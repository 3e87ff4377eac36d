# Linux PLC board (x86-64 host and aarch64). Sources: every *.cpp here.
file(GLOB TT_BOARD_LINUX_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tt_board_linux STATIC ${TT_BOARD_LINUX_SOURCES})
add_library(tt::board ALIAS tt_board_linux)
target_include_directories(tt_board_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tt_board_linux PUBLIC tt_board_api tt::drivers)
tt_control_path(tt_board_linux)

# A real Linux executable that exercises the board (configuration check, CAN / UART / ADC monitor).
add_executable(tt_io_monitor tools/tt_io_monitor.cpp)
target_link_libraries(tt_io_monitor PRIVATE tt::board)
tt_project_code(tt_io_monitor)
if(TT_SANITIZE)
  target_compile_options(tt_io_monitor PRIVATE -fno-sanitize=vptr)  # the board is built -fno-rtti
endif()

# Install ("flashing" for the Linux PLC): DESTDIR=<staging root> cmake --install <build>.
# The PLC image installs under /usr (unit and tool paths are fixed at configure time).
if(TT_TARGET STREQUAL "aarch64-linux" AND CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix" FORCE)
endif()
include(GNUInstallDirs)
install(TARGETS tt_io_monitor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT plc)
if(TARGET tt_steering)  # the deployable main(), provided by firmware/
  install(TARGETS tt_steering RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT plc)
endif()
configure_file(dist/tt-steering.service ${CMAKE_CURRENT_BINARY_DIR}/tt-steering.service @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tt-steering.service DESTINATION lib/systemd/system COMPONENT plc)
install(FILES dist/steering.conf DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/tt-steering COMPONENT plc)
