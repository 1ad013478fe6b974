# The `swarm` launcher is a script; the build puts a copy next to the executables.
configure_file(swarm ${CMAKE_BINARY_DIR}/swarm COPYONLY)
