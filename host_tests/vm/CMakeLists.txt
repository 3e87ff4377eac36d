# Real-kernel test (host only): the guest program is linked statically and runs in
# qemu-system-x86_64 on Debian's own kernel with vcan (see run_vm_test.sh).
if(NOT TT_IS_HOST OR TT_SANITIZE OR TT_COVERAGE)
  return()
endif()
add_executable(vm_guest_test guest_main.cpp kernel_smoke_test.cpp)
target_link_libraries(vm_guest_test PRIVATE GTest::gtest)
target_link_options(vm_guest_test PRIVATE -static)
tt_project_code(vm_guest_test)
add_test(NAME vm.socketcan_and_uart
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_vm_test.sh $<TARGET_FILE:vm_guest_test>
          ${CMAKE_SOURCE_DIR}/../shared/data/gnss/nmea-rtk.log ${CMAKE_CURRENT_BINARY_DIR}/vm)
set_tests_properties(vm.socketcan_and_uart PROPERTIES LABELS "vm;slow" TIMEOUT 400
  FAIL_REGULAR_EXPRESSION "vm: FAIL")
