tt_add_gtest(test_solver_mhe
  SOURCES qp_test.cpp arrival_test.cpp mhe_test.cpp
  LIBS tt::solver)
# Whole-lap and five-lap runs: several seconds in Debug, longer under sanitizers/qemu.
tt_add_gtest(test_solver_mhe_accuracy
  SOURCES mhe_accuracy_test.cpp
  LIBS tt::solver
  LABELS long)
