# tools/plant: the independent tractor-trailer plant (host-only; see docs/sim.md).
file(GLOB _plant_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tt_plant STATIC ${_plant_src})
add_library(tt::plant ALIAS tt_plant)
target_include_directories(tt_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
tt_host_tool(tt_plant)
