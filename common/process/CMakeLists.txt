# swarm_version: the project version, git revision, build type and Fast DDS version of
# this build (version.hpp). The revision comes from a header generated at every build.
set(SWARM_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
add_custom_target(swarm_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${SWARM_GENERATED_DIR}/swarm/version.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/Version.cmake
  BYPRODUCTS ${SWARM_GENERATED_DIR}/swarm/version.hpp
  COMMENT "Checking the git revision"
  VERBATIM)
add_library(swarm_version version.cpp)
add_library(swarm::version ALIAS swarm_version)
add_dependencies(swarm_version swarm_version_header)
target_include_directories(swarm_version PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${SWARM_GENERATED_DIR})
target_compile_definitions(swarm_version PRIVATE
  SWARM_VERSION="${PROJECT_VERSION}"
  SWARM_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  SWARM_FASTDDS_VERSION="${fastrtps_VERSION}")

# swarm_process: what every executable's main() shares (exit codes, allocator tuning,
# logger, progress line, peak memory, provenance). No DDS.
add_library(swarm_process process.cpp)
add_library(swarm::process ALIAS swarm_process)
target_include_directories(swarm_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_process PUBLIC spdlog::spdlog fmt::fmt swarm::world swarm::version)
