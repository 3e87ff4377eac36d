# MHE benchmarks (host only; build with the host-release preset):
#   bench_mhe       Google Benchmark: whole estimate (prepare + feedback, the arrival-cost
#                   update is inside prepare), prepare and feedback alone; float and double;
#                   horizons 10, 15, 20 for the horizon study
#   mhe_callgrind   one figure-8 lap with callgrind client requests around every phase;
#                   run through callgrind_mhe.sh for instruction counts per estimate
find_package(benchmark REQUIRED)
add_executable(bench_mhe bench_mhe.cpp)
target_include_directories(bench_mhe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../solver/mhe)
target_link_libraries(bench_mhe PRIVATE tt::solver benchmark::benchmark)
tt_project_code(bench_mhe)

add_executable(mhe_callgrind mhe_callgrind.cpp)
target_include_directories(mhe_callgrind PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../solver/mhe)
target_link_libraries(mhe_callgrind PRIVATE tt::solver)
tt_project_code(mhe_callgrind)
