# Nmpc<S> failure paths: every rejected setting, guards before init, NaN data in solve(),
# iteration caps. Small and fast (no closed-loop runs).
tt_add_gtest(test_solver_nmpc_faults
  SOURCES nmpc_faults_test.cpp
  LIBS tt::solver)
