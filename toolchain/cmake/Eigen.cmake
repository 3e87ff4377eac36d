# Eigen 3.4 from the Debian package (libeigen3-dev). Header-only, so one copy serves every
# target; it is looked up outside any cross sysroot on purpose. Fixed-size use only in the
# control path (EIGEN_NO_MALLOC is added by tt_control_path()).
find_path(TT_EIGEN_INCLUDE_DIR Eigen/Core
  PATHS /usr/include/eigen3 /usr/local/include/eigen3
  NO_CMAKE_FIND_ROOT_PATH REQUIRED)
add_library(tt_eigen INTERFACE)
add_library(tt::eigen ALIAS tt_eigen)
target_include_directories(tt_eigen SYSTEM INTERFACE "${TT_EIGEN_INCLUDE_DIR}")
# No vectorisation differences between targets in the results that are compared bit-exactly:
# the solvers are compared to tolerances, the fixed-point code does not use Eigen.
