# solver/: model, integrator with sensitivities, Gauss-Newton RTI, QP, NMPC, NMHE, EKF.
# Depends on Eigen (fixed-size only) and the header-only base/ (timing probes); no I/O, no OS.
# Sources: every src/*.cpp (one file per component; headers in include/solver/).
file(GLOB TT_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tt_solver STATIC ${TT_SOLVER_SOURCES})
add_library(tt::solver ALIAS tt_solver)
target_include_directories(tt_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tt_solver PUBLIC tt::eigen tt::base)
tt_control_path(tt_solver)
