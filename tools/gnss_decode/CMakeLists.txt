# gnss_decode: capture file (NMEA / UBX / SBF, gpsd logs) to CSV with local ENU. Host only.
find_package(CLI11 REQUIRED)
add_executable(gnss_decode main.cpp)
target_link_libraries(gnss_decode PRIVATE tt::drivers CLI11::CLI11)
target_include_directories(gnss_decode PRIVATE ${CMAKE_SOURCE_DIR}/board/sim)
tt_host_tool(gnss_decode)
