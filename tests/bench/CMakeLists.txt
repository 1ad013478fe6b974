# swarm_bench: Google Benchmark figures for the core (agent step, fusion, pheromone,
# planner, a whole Scenario 1 mission). Run it with tests/bench/run_bench.sh, which
# writes the table that goes into docs/PERFORMANCE.md.
add_executable(swarm_bench bench_core.cpp)
target_link_libraries(swarm_bench PRIVATE swarm::engine benchmark::benchmark)
target_compile_definitions(swarm_bench PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# swarm_bench_encodings: bytes per share of every share encoding in Scenario 1 at 50 x 50
# and 100 x 100 (docs/PERFORMANCE.md "Share encodings"): swarm_bench_encodings OUT.md.
add_executable(swarm_bench_encodings bench_encodings.cpp)
target_link_libraries(swarm_bench_encodings PRIVATE swarm::engine)
target_compile_definitions(swarm_bench_encodings PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
