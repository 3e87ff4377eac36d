# Cortex-M7 board (QEMU mps2-an500). tt_mcu_image() turns an executable into a flashable
# image: linker script, map file, no-heap link guard, .bin/.hex and size report.
# Start-up code (vector table, reset and fault handlers) is linked into every image as objects,
# so nothing depends on archive member extraction to keep the vector table.
add_library(tt_board_m7_startup OBJECT startup.cpp)
target_link_libraries(tt_board_m7_startup PRIVATE tt_board_api)
tt_control_path(tt_board_m7_startup)
add_library(tt_board_m7 STATIC semihosting.cpp cycle_clock_systick.cpp stack_paint.cpp)
add_library(tt::board ALIAS tt_board_m7)
target_include_directories(tt_board_m7 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tt_board_m7 PUBLIC tt_board_api)
tt_control_path(tt_board_m7)

set(TT_M7_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld CACHE INTERNAL "")

# Every allocation entry point is wrapped and no wrapper exists: any reference from project
# code, libstdc++ or newlib fails the link and names its caller.
set(TT_HEAP_SYMBOLS
  malloc free calloc realloc memalign aligned_alloc posix_memalign valloc pvalloc
  _malloc_r _free_r _calloc_r _realloc_r _memalign_r _sbrk _sbrk_r
  _Znwj _Znaj _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t
  _ZnwjSt11align_val_t _ZnajSt11align_val_t _ZdlPvSt11align_val_t _ZdaPvSt11align_val_t
  _ZdlPvjSt11align_val_t _ZdaPvjSt11align_val_t
  __cxa_allocate_exception __cxa_throw)
set(TT_HEAP_WRAP_FLAGS "")
foreach(sym IN LISTS TT_HEAP_SYMBOLS)
  list(APPEND TT_HEAP_WRAP_FLAGS "-Wl,--wrap=${sym}")
endforeach()
set(TT_HEAP_WRAP_FLAGS "${TT_HEAP_WRAP_FLAGS}" CACHE INTERNAL "")

# Budgets of every image (named constants; the audits fail a test when one is exceeded).
set(TT_M7_STACK_BYTES 32768 CACHE STRING "Main stack of every Cortex-M7 image (bytes)")
set(TT_M7_FLASH_BUDGET_BYTES 524288 CACHE STRING "Flash budget of a Cortex-M7 image (bytes)")
set(TT_M7_RAM_BUDGET_BYTES 262144 CACHE STRING "Static RAM budget (data + bss, stack excluded) of a Cortex-M7 image (bytes)")
# The whole-firmware image holds tt::fw::App (about 490 KiB: flight recorder, NMHE window,
# condensed NMPC): its static RAM budget is sized for the named target, an i.MX RT1062
# (1 MiB on-chip SRAM: 512 KiB FlexRAM + 512 KiB OCRAM), leaving room for the stack, the
# board's buffers and growth. An STM32H743 (largest contiguous SRAM: 512 KiB AXI) would need
# the App split over two regions. docs/pil.md.
set(TT_M7_FW_RAM_BUDGET_BYTES 589824 CACHE STRING "Static RAM budget of the whole-firmware image m7_fw_app (bytes)")
set(TT_M7_FW_FLASH_BUDGET_BYTES 262144 CACHE STRING "Flash budget of the whole-firmware image m7_fw_app (bytes)")
set(TT_M7_AUDIT_DIR ${CMAKE_BINARY_DIR}/audit CACHE INTERNAL "")
set(TT_M7_INDIRECT_CALLS ${CMAKE_CURRENT_SOURCE_DIR}/indirect_calls.txt CACHE INTERNAL "")

function(tt_mcu_image target)
  target_sources(${target} PRIVATE $<TARGET_OBJECTS:tt_board_m7_startup>)
  target_link_libraries(${target} PRIVATE tt_board_m7)
  target_link_options(${target} PRIVATE
    -T${TT_M7_LINKER_SCRIPT}
    -Wl,-Map=$<TARGET_FILE:${target}>.map
    -Wl,--print-memory-usage
    -Wl,--defsym=TT_STACK_SIZE=${TT_M7_STACK_BYTES}
    ${TT_HEAP_WRAP_FLAGS})
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${TT_M7_LINKER_SCRIPT})
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${target}> $<TARGET_FILE_DIR:${target}>/${target}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${target}> $<TARGET_FILE_DIR:${target}>/${target}.hex
    COMMAND sha256sum ${target}.elf ${target}.bin ${target}.hex > ${target}.sha256
    WORKING_DIRECTORY $<TARGET_FILE_DIR:${target}>
    VERBATIM)
endfunction()

# tt_mcu_audit(<image> [HANDLERS <isr>...] [TASKS <fn>...] [MEASURE]
#              [RAM_BUDGET <bytes>] [FLASH_BUDGET <bytes>]): CTest cases
#   m7.<image>.memory  text/rodata/data/bss per module, largest objects, flash and RAM budgets
#   m7.<image>.stack   worst-case stack per entry point from .ci/.su and disassembly; fails on
#                      recursion, unbounded frames or a bound above TT_M7_STACK_BYTES; with
#                      MEASURE also runs the image and compares with its painted high-water mark
# Reports go to build/cortex-m7/audit/<image>-{memory,stack}.{md,json}.
function(tt_mcu_audit target)
  cmake_parse_arguments(ARG "MEASURE" "RAM_BUDGET;FLASH_BUDGET" "HANDLERS;TASKS" ${ARGN})
  if(NOT ARG_RAM_BUDGET)
    set(ARG_RAM_BUDGET ${TT_M7_RAM_BUDGET_BYTES})
  endif()
  if(NOT ARG_FLASH_BUDGET)
    set(ARG_FLASH_BUDGET ${TT_M7_FLASH_BUDGET_BYTES})
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  file(MAKE_DIRECTORY ${TT_M7_AUDIT_DIR})
  add_test(NAME m7.${target}.memory
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/audit/memory_audit.py
      --map $<TARGET_FILE:${target}>.map --elf $<TARGET_FILE:${target}>
      --budget-flash ${ARG_FLASH_BUDGET} --budget-ram ${ARG_RAM_BUDGET}
      --out-md ${TT_M7_AUDIT_DIR}/${target}-memory.md --out-json ${TT_M7_AUDIT_DIR}/${target}-memory.json)
  set(_handlers SysTick_Handler _ZN12_GLOBAL__N_117hardfault_handlerEv ${ARG_HANDLERS})
  set(_args)
  foreach(h IN LISTS _handlers)
    list(APPEND _args --handler ${h})
  endforeach()
  foreach(t IN LISTS ARG_TASKS)
    list(APPEND _args --task ${t})
  endforeach()
  if(ARG_MEASURE)
    list(APPEND _args --measure ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:${target}>)
  endif()
  add_test(NAME m7.${target}.stack
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/audit/stack_audit.py
      --elf $<TARGET_FILE:${target}> --ci-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/${target}.dir
      --ci-dir ${CMAKE_BINARY_DIR}/solver --ci-dir ${CMAKE_BINARY_DIR}/drivers
      --ci-dir ${CMAKE_BINARY_DIR}/firmware --ci-dir ${CMAKE_BINARY_DIR}/board
      --indirect ${TT_M7_INDIRECT_CALLS} --stack-size ${TT_M7_STACK_BYTES}
      --out-md ${TT_M7_AUDIT_DIR}/${target}-stack.md --out-json ${TT_M7_AUDIT_DIR}/${target}-stack.json
      ${_args})
  set_tests_properties(m7.${target}.memory m7.${target}.stack PROPERTIES LABELS "target;m7;audit" TIMEOUT 600)
endfunction()
