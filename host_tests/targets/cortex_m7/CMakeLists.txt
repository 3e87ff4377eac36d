# Cortex-M7 image tests, run under qemu-system-arm (mps2-an500) by CTest through the
# toolchain's CMAKE_CROSSCOMPILING_EMULATOR. Pass = exit code 0 and no "FAIL" in the output.

# 1. Self-test image: fixed-point digest (bit-exact with the host), timing probes on SysTick.
add_executable(m7_selftest selftest_main.cpp)
target_include_directories(m7_selftest PRIVATE ${CMAKE_SOURCE_DIR}/host_tests/support)
target_link_libraries(m7_selftest PRIVATE tt::firmware tt::solver tt::drivers tt::board)
tt_control_path(m7_selftest)
tt_mcu_image(m7_selftest)
add_test(NAME m7.selftest COMMAND m7_selftest)
set_tests_properties(m7.selftest PROPERTIES LABELS "target;m7" TIMEOUT 120
  FAIL_REGULAR_EXPRESSION "FAIL|FAULT")
tt_mcu_audit(m7_selftest MEASURE)

# 2. Negative link test: a translation unit that allocates must not link into an image.
add_executable(m7_heap_violation EXCLUDE_FROM_ALL heap_violation.cpp)
target_link_libraries(m7_heap_violation PRIVATE tt::board)
tt_mcu_image(m7_heap_violation)
add_test(NAME m7.no_heap_link_guard
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target m7_heap_violation)
set_tests_properties(m7.no_heap_link_guard PROPERTIES LABELS "target;m7;guard" TIMEOUT 300
  PASS_REGULAR_EXPRESSION "undefined reference to `__wrap_(malloc|_Znwj|_Znaj)'")

# 3. NMPC processor-in-the-loop image (float32 RTI controller, timing probes on SysTick).
add_executable(m7_nmpc_pil nmpc_pil.cpp)
target_link_libraries(m7_nmpc_pil PRIVATE tt::solver tt::board)
tt_control_path(m7_nmpc_pil)
tt_mcu_image(m7_nmpc_pil)
add_test(NAME m7.nmpc_pil COMMAND m7_nmpc_pil)
set_tests_properties(m7.nmpc_pil PROPERTIES LABELS "target;m7" TIMEOUT 300
  FAIL_REGULAR_EXPRESSION "FAIL|FAULT")
