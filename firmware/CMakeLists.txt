# firmware/: scheduler, tasks, guidance, low-level loops, supervisor, flight recorder.
# Uses solver/ and the driver interfaces; no heap, no threads, no Linux headers.
add_library(tt_firmware INTERFACE)
add_library(tt::firmware ALIAS tt_firmware)
target_include_directories(tt_firmware INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tt_firmware INTERFACE tt::solver tt::drivers tt::base)
tt_control_path(tt_firmware)
