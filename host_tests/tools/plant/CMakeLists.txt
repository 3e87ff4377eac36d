tt_add_gtest(test_tools_plant SOURCES plant_test.cpp LIBS tt::plant)
