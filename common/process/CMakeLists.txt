# swarm_process: what every executable's main() shares (exit codes, allocator tuning,
# logger, progress line, peak memory). No DDS.
add_library(swarm_process process.cpp)
add_library(swarm::process ALIAS swarm_process)
target_include_directories(swarm_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_process PUBLIC spdlog::spdlog fmt::fmt swarm::world)
