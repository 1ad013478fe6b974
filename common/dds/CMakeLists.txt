# libswarm_dds: participant/QoS setup, topic names, IDL <-> core conversions. With the
# two executables' main files, the only code that includes Fast DDS headers.
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)  # credential checks (security.cpp); Fast DDS links it anyway
add_library(swarm_dds participant.cpp convert.cpp discovery.cpp options.cpp oversize.cpp security.cpp signals.cpp wire_check.cpp)
add_library(swarm::dds ALIAS swarm_dds)
target_include_directories(swarm_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(swarm_dds PUBLIC swarm::core swarm::world swarm::idl fastrtps fastcdr Threads::Threads PRIVATE CLI11::CLI11 OpenSSL::Crypto)
target_compile_definitions(swarm_dds PRIVATE SWARM_QOS_SOURCE_PATH="${CMAKE_CURRENT_SOURCE_DIR}/swarm_qos.xml")
# The profile file next to the executables' build root (found at run time).
configure_file(swarm_qos.xml ${CMAKE_BINARY_DIR}/swarm_qos.xml COPYONLY)

# ASan build: the narrow skip of Fast DDS's new-delete-type-mismatch at exit, in every
# executable that links Fast DDS (tests/sanitizers/fastdds_delete_mismatch.cpp says why).
if(SWARM_SANITIZE MATCHES "address" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_sources(swarm_dds INTERFACE ${PROJECT_SOURCE_DIR}/tests/sanitizers/fastdds_delete_mismatch.cpp)
  target_link_libraries(swarm_dds PUBLIC ${CMAKE_DL_LIBS})
endif()
# TSan build: Fast DDS's timed lock (pthread_mutex_clocklock), which TSan does not
# intercept, made visible to it in every executable that links Fast DDS
# (tests/sanitizers/tsan_clocklock.cpp says why).
if(SWARM_SANITIZE STREQUAL "thread")
  target_sources(swarm_dds INTERFACE ${PROJECT_SOURCE_DIR}/tests/sanitizers/tsan_clocklock.cpp)
  target_link_libraries(swarm_dds PUBLIC ${CMAKE_DL_LIBS})
endif()
