# drivers/: protocol parsers, sensor scaling, CAN frame encoding. Hardware is reached only
# through the HAL interfaces that board/ implements.
add_library(tt_drivers STATIC
  src/crc.cpp)
add_library(tt::drivers ALIAS tt_drivers)
target_include_directories(tt_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tt_drivers PUBLIC tt::base)
tt_control_path(tt_drivers)
