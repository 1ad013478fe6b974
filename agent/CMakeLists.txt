# The Agent core class: no transport.
add_library(swarm_agent agent.cpp)
add_library(swarm::agent ALIAS swarm_agent)
target_include_directories(swarm_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_agent PUBLIC swarm::core)
