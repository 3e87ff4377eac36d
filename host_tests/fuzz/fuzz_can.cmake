tt_add_fuzzer(fuzz_can_decoders SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_can_decoders.cpp LIBS tt::drivers)
