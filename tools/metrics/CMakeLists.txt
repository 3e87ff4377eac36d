# tools/metrics: path-following error statistics (host-only).
add_library(tt_metrics STATIC src/metrics.cpp)
add_library(tt::metrics ALIAS tt_metrics)
target_include_directories(tt_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tt_metrics PUBLIC tt::course)
tt_host_tool(tt_metrics)
