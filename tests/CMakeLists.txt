find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

add_executable(swarm_unit_tests
  unit/config_test.cpp
)
target_link_libraries(swarm_unit_tests PRIVATE swarm::engine GTest::gtest_main GTest::gmock)
gtest_discover_tests(swarm_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Benchmarks (Google Benchmark; optional): tests/bench/swarm_bench.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()

add_subdirectory(integration)
