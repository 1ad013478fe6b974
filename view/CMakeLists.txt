# The view (docs/VIEW.md): the page, the feed of recorded messages, the HTTP server
# (cpp-httplib, Debian libcpp-httplib-dev, header-only) and swarm-view (DDS observer and
# replay).
set(_page ${CMAKE_CURRENT_SOURCE_DIR}/page/index.html)
set(_page_cpp ${CMAKE_CURRENT_BINARY_DIR}/view_page.cpp)
add_custom_command(OUTPUT ${_page_cpp}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${_page} -DOUTPUT=${_page_cpp} -DNAME=kPage -DNAMESPACE=swarm::view
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${_page} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the view's page"
  VERBATIM)

# Debian builds cpp-httplib as a shared library (libcpp-httplib.so, with its TLS and
# compression flags in the .pc file): link it through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)

add_library(swarm_view feed.cpp server.cpp assembler.cpp view_recorder.cpp replay_source.cpp ${_page_cpp})
add_library(swarm::view ALIAS swarm_view)
target_include_directories(swarm_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_view PUBLIC swarm::record swarm::world Threads::Threads PkgConfig::HTTPLIB PRIVATE nlohmann_json::nlohmann_json)

# swarm-view: the DDS observer and the replay, in the browser or onto DDS (docs/VIEW.md).
add_executable(swarm-view view_main.cpp replay_dds.cpp)
target_link_libraries(swarm-view PRIVATE swarm::view swarm::dds swarm::process CLI11::CLI11 spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json)
