find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

# Unit tests: one group per paper equation, hand-computed expectations.
add_executable(swarm_unit_tests
  unit/config_test.cpp
  unit/encoding_test.cpp
  unit/recorder_test.cpp
  unit/graph_test.cpp
  unit/grid_test.cpp
  unit/maps_test.cpp
  unit/metrics_test.cpp
  unit/pheromone_test.cpp
  unit/planner_test.cpp
  unit/scenario_test.cpp
  unit/world_test.cpp
  unit/world_credit_test.cpp
  unit/radio_test.cpp
  unit/lockstep_test.cpp
  unit/step_driver_test.cpp
  unit/mcap_test.cpp
)
target_link_libraries(swarm_unit_tests PRIVATE swarm::engine swarm::record protobuf::libprotobuf nlohmann_json::nlohmann_json GTest::gtest_main GTest::gmock)
target_compile_definitions(swarm_unit_tests PRIVATE SWARM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/launch/scenarios")
gtest_discover_tests(swarm_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Property tests (RapidCheck). main.cpp fixes the RapidCheck seed unless RC_PARAMS is set,
# so ctest runs are deterministic.
add_executable(swarm_property_tests
  property/main.cpp
  property/encoding_property_test.cpp
  property/engine_property_test.cpp
  property/graph_property_test.cpp
  property/maps_property_test.cpp
  property/metrics_property_test.cpp
)
target_link_libraries(swarm_property_tests PRIVATE swarm::engine rapidcheck rapidcheck_gtest GTest::gtest)
gtest_discover_tests(swarm_property_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The DDS shells' conversions between the IDL and the core message structs.
add_executable(swarm_dds_unit_tests dds/convert_test.cpp dds/wire_check_test.cpp dds/type_support_test.cpp
               dds/oversize_test.cpp dds/discovery_test.cpp dds/timed_mutex_test.cpp)
target_link_libraries(swarm_dds_unit_tests PRIVATE swarm::dds GTest::gtest_main)
gtest_discover_tests(swarm_dds_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Benchmarks (Google Benchmark; optional): tests/bench/swarm_bench.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()

add_subdirectory(integration)
add_subdirectory(view)

# End-to-end checks of swarm-sim.
add_subdirectory(sim)
add_subdirectory(tools)
add_subdirectory(record)

# libFuzzer targets (-DSWARM_FUZZ=ON, clang).
if(SWARM_FUZZ)
  add_subdirectory(fuzz)
endif()

# Across namespaces and containers (root; skipped otherwise).
add_subdirectory(netns)
add_subdirectory(container)
