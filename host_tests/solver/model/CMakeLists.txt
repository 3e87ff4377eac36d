tt_add_gtest(test_solver_model
  SOURCES model_test.cpp integrator_test.cpp status_test.cpp
  LIBS tt::solver)
