tt_add_gtest(test_tools_metrics SOURCES metrics_test.cpp LIBS tt::metrics)
