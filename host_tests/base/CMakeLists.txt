tt_add_gtest(test_base
  SOURCES fixed_point_test.cpp perf_counter_test.cpp alloc_guard_test.cpp fixed_point_digest_test.cpp counter_test.cpp
  LIBS tt::base tt::solver)
