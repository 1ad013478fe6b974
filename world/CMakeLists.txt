# The World core class and the run recorder: no transport.
add_library(swarm_world world.cpp lockstep.cpp recorder.cpp run_options.cpp)
add_library(swarm::world ALIAS swarm_world)
target_include_directories(swarm_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_world PUBLIC swarm::core swarm::record PRIVATE swarm::version fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)

# The embedded engine: World + N Agents in one process.
add_library(swarm_engine engine.cpp)
add_library(swarm::engine ALIAS swarm_engine)
target_include_directories(swarm_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_engine PUBLIC swarm::world swarm::agent)

add_executable(swarm-sim sim_main.cpp)
target_link_libraries(swarm-sim PRIVATE swarm::engine swarm::view swarm::process CLI11::CLI11 spdlog::spdlog fmt::fmt)

# swarm-world: the world process of the distributed system (DDS shell around World).
add_executable(swarm-world world_main.cpp)
target_link_libraries(swarm-world PRIVATE swarm::world swarm::dds swarm::process CLI11::CLI11 spdlog::spdlog fmt::fmt)
