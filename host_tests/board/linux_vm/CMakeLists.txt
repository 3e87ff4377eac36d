# Real-kernel test of the Linux board (host only): SocketCanBus, CanNode and LinuxUart run in
# qemu-system-x86_64 on Debian's kernel with vcan0 and a GNSS capture on /dev/ttyS1, using the
# harness in host_tests/vm/ (run_vm_test.sh, guest_main.cpp).
if(NOT TT_IS_HOST OR TT_SANITIZE OR TT_COVERAGE OR TT_FUZZ)
  return()
endif()
if(NOT EXISTS ${CMAKE_SOURCE_DIR}/host_tests/vm/run_vm_test.sh)
  return()
endif()
add_executable(vm_board_linux_test ${CMAKE_SOURCE_DIR}/host_tests/vm/guest_main.cpp board_linux_vm_test.cpp)
target_link_libraries(vm_board_linux_test PRIVATE tt::board GTest::gtest)
target_link_options(vm_board_linux_test PRIVATE -static)
tt_project_code(vm_board_linux_test)
add_test(NAME vm.board_linux
  COMMAND ${CMAKE_SOURCE_DIR}/host_tests/vm/run_vm_test.sh $<TARGET_FILE:vm_board_linux_test>
          ${CMAKE_SOURCE_DIR}/../shared/data/gnss/nmea-rtk.log ${CMAKE_CURRENT_BINARY_DIR}/vm)
set_tests_properties(vm.board_linux PROPERTIES LABELS "vm;slow" TIMEOUT 400
  FAIL_REGULAR_EXPRESSION "vm: FAIL")
