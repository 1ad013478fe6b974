# The Agent core class: no transport.
add_library(swarm_agent agent.cpp step_driver.cpp)
add_library(swarm::agent ALIAS swarm_agent)
target_include_directories(swarm_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_agent PUBLIC swarm::core PRIVATE fmt::fmt)

# swarm-agent: one UAV as its own process (DDS shell around Agent).
add_executable(swarm-agent agent_main.cpp)
target_link_libraries(swarm-agent PRIVATE swarm::agent swarm::dds swarm::process CLI11::CLI11 spdlog::spdlog fmt::fmt)
