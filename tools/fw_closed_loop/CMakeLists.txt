# tools/fw_closed_loop: the whole firmware (tt::fw::App with the real NMHE + CeNMPC) on a
# simulated board in closed loop with the nominal kinematic model of eq. (1) (host-only).
add_library(tt_fw_closed_loop STATIC src/closed_loop.cpp)
add_library(tt::fw_closed_loop ALIAS tt_fw_closed_loop)
target_include_directories(tt_fw_closed_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tt_fw_closed_loop PUBLIC tt::firmware tt::solver tt::board tt::recorder_decode)
tt_host_tool(tt_fw_closed_loop)

find_package(CLI11 REQUIRED)
add_executable(fw_closed_loop src/main.cpp)
target_link_libraries(fw_closed_loop PRIVATE tt_fw_closed_loop CLI11::CLI11)
tt_host_tool(fw_closed_loop)
