# swarm_idl: type support for every DDS message (swarm.idl), generated at build time.
include(${PROJECT_SOURCE_DIR}/cmake/SwarmIdl.cmake)
swarm_generate_idl(TARGET swarm_idl IDL swarm.idl)
add_library(swarm::idl ALIAS swarm_idl)
