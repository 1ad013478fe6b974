# The view: the feed and the HTTP server (unit, loopback), and the browser and DDS
# tests (docs/VIEW.md "Tests").
add_executable(swarm_view_tests feed_test.cpp)
target_link_libraries(swarm_view_tests PRIVATE swarm::view GTest::gtest_main nlohmann_json::nlohmann_json)
gtest_discover_tests(swarm_view_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 LABELS view)
