# NMPC benchmarks (host only; build with the host-release preset):
#   bench_nmpc       Google Benchmark: prepare, feedback, whole step; float and double;
#                    plus an unconstrained LQ Riccati of the same size for comparison
#   nmpc_callgrind   one figure-8 lap with callgrind client requests around every phase;
#                    run through callgrind_nmpc.sh for instruction counts per step
find_package(benchmark REQUIRED)
add_executable(bench_nmpc bench_nmpc.cpp bench_riccati.cpp)
target_include_directories(bench_nmpc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../solver/nmpc)
target_link_libraries(bench_nmpc PRIVATE tt::solver benchmark::benchmark)
tt_project_code(bench_nmpc)

add_executable(nmpc_callgrind nmpc_callgrind.cpp)
target_include_directories(nmpc_callgrind PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../solver/nmpc)
target_link_libraries(nmpc_callgrind PRIVATE tt::solver)
tt_project_code(nmpc_callgrind)
