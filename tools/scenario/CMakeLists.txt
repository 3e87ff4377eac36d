# tools/scenario: TOML scenario files for the field run (host-only; format in scenarios/README.md).
find_package(tomlplusplus REQUIRED)
add_library(tt_scenario STATIC src/scenario.cpp)
add_library(tt::scenario ALIAS tt_scenario)
target_include_directories(tt_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tt_scenario PUBLIC tt::plant tt::course PRIVATE tomlplusplus::tomlplusplus)
tt_host_tool(tt_scenario)
