cmake_minimum_required(VERSION 3.22)
project(swarmsearch VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(CTest)  # defines BUILD_TESTING (ON by default)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(common/dds)
add_subdirectory(agent)
add_subdirectory(world)
add_subdirectory(common/process)
add_subdirectory(launch)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
