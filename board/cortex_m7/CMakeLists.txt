# Cortex-M7 board (QEMU mps2-an500). tt_mcu_image() turns an executable into a flashable
# image: linker script, map file, no-heap link guard, .bin/.hex and size report.
# Start-up code (vector table, reset and fault handlers) is linked into every image as objects,
# so nothing depends on archive member extraction to keep the vector table.
add_library(tt_board_m7_startup OBJECT startup.cpp)
target_link_libraries(tt_board_m7_startup PRIVATE tt_board_api)
tt_control_path(tt_board_m7_startup)
add_library(tt_board_m7 STATIC semihosting.cpp cycle_clock_systick.cpp)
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

function(tt_mcu_image target)
  target_sources(${target} PRIVATE $<TARGET_OBJECTS:tt_board_m7_startup>)
  target_link_libraries(${target} PRIVATE tt_board_m7)
  target_link_options(${target} PRIVATE
    -T${TT_M7_LINKER_SCRIPT}
    -Wl,-Map=$<TARGET_FILE:${target}>.map
    -Wl,--print-memory-usage
    ${TT_HEAP_WRAP_FLAGS})
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${TT_M7_LINKER_SCRIPT})
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${target}> $<TARGET_FILE_DIR:${target}>/${target}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${target}> $<TARGET_FILE_DIR:${target}>/${target}.hex
    COMMAND sha256sum ${target}.elf ${target}.bin ${target}.hex > ${target}.sha256
    WORKING_DIRECTORY $<TARGET_FILE_DIR:${target}>
    VERBATIM)
endfunction()
