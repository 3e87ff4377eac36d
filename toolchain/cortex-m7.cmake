# Cortex-M7 bare metal, hard-float single-precision FPU (FPv5-SP-D16), Thumb-2.
# Image runs on qemu-system-arm -M mps2-an500 (a Cortex-M7 whose FPU also has double
# precision; we compile for the single-precision subset so the image fits an SP-only M7 too).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(TT_TARGET cortex-m7)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(TT_MCU_FLAGS "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-sp-d16 -mfloat-abi=hard -ffunction-sections -fdata-sections -Wno-psabi")
set(CMAKE_C_FLAGS_INIT   "${TT_MCU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${TT_MCU_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${TT_MCU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs -nostartfiles -Wl,--gc-sections")

# -O0 instantiates Eigen's blocked (allocating) paths; target builds are never below -Og.
set(CMAKE_CXX_FLAGS_DEBUG_INIT "-Og -g")
set(CMAKE_C_FLAGS_DEBUG_INIT "-Og -g")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# CTest runs images in QEMU. -icount shift=0: one virtual ns per instruction, so SysTick
# (25 MHz on mps2) becomes a deterministic instruction clock (1 tick = 40 instructions).
set(CMAKE_CROSSCOMPILING_EMULATOR
  qemu-system-arm;-M;mps2-an500;-nographic;-monitor;none;-serial;none;
  -semihosting-config;enable=on,target=native;-icount;shift=0;-kernel)
