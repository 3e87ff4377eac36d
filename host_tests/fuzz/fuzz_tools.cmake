# rel: the scenario loader (host-only, toml++), seeded with the shipped scenarios.
tt_add_fuzzer(fuzz_scenario SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_scenario.cpp LIBS tt::scenario
  SEEDS ${CMAKE_SOURCE_DIR}/scenarios ${CMAKE_SOURCE_DIR}/scenarios/campaign)
