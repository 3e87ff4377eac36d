# drivers/: protocol parsers, sensor scaling, CAN frame encoding. Hardware is reached only
# through the HAL interfaces in include/drivers/hal/, which board/ implements.
# Sources: every src/**/*.cpp (src/gnss/, src/sensors/, src/can/, ...).
file(GLOB_RECURSE TT_DRIVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tt_drivers STATIC ${TT_DRIVERS_SOURCES})
add_library(tt::drivers ALIAS tt_drivers)
target_include_directories(tt_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tt_drivers PUBLIC tt::base)
tt_control_path(tt_drivers)
