# libswarm_core: the whole algorithm of the paper. Pure C++: no DDS, no threads, no
# clocks, no files except config loading.
add_library(swarm_core
  src/config.cpp
  src/encoding.cpp
  src/grid.cpp
  src/graph.cpp
  src/maps.cpp
  src/metrics.cpp
  src/planner.cpp
  src/protocol.cpp
  src/radio.cpp
  src/scenario.cpp
)
add_library(swarm::core ALIAS swarm_core)
target_include_directories(swarm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_core PRIVATE Eigen3::Eigen yaml-cpp)
target_compile_features(swarm_core PUBLIC cxx_std_20)
