tt_add_gtest(test_tools_scenario SOURCES scenario_test.cpp LIBS tt::scenario)
target_compile_definitions(test_tools_scenario PRIVATE TT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
