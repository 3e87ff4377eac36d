# tools/recorder_decode: flight-recorder binary (firmware/recorder.hpp) -> CSV (host-only).
add_library(tt_recorder_decode STATIC src/recorder_decode.cpp)
add_library(tt::recorder_decode ALIAS tt_recorder_decode)
target_include_directories(tt_recorder_decode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tt_recorder_decode PUBLIC tt::firmware)
tt_host_tool(tt_recorder_decode)

find_package(CLI11 REQUIRED)
add_executable(recorder_decode src/main.cpp)
target_link_libraries(recorder_decode PRIVATE tt_recorder_decode CLI11::CLI11)
tt_host_tool(recorder_decode)
