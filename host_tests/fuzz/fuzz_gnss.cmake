tt_add_fuzzer(fuzz_gnss_stream SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_gnss_stream.cpp LIBS tt::drivers
  SEEDS ${TT_GNSS_DATA})
