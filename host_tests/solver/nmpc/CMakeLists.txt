tt_add_gtest(test_solver_nmpc
  SOURCES nmpc_test.cpp box_qp_test.cpp
  LIBS tt::solver)
