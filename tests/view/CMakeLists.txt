# The view: the feed and the HTTP server (unit, loopback), and the browser and DDS
# tests (docs/VIEW.md "Tests").
add_executable(swarm_view_tests feed_test.cpp assembler_test.cpp replay_source_test.cpp)
target_link_libraries(swarm_view_tests PRIVATE swarm::view swarm::engine GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(swarm_view_tests PRIVATE SWARM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/launch/scenarios")
gtest_discover_tests(swarm_view_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 LABELS view)

# Over DDS (domain 188): starting and stopping swarm-view during a distributed run leaves
# its run folder byte-identical to swarm-sim's. Domain 189: the same with headless
# Chromium opening the live view and then the replay (browser_check.py), screenshots in
# the build tree (tests/view/browser/browser-*.png).
set(_view_env "SWARM_BIN_DIR=${CMAKE_BINARY_DIR};SWARM_QOS_FILE=${PROJECT_SOURCE_DIR}/common/dds/swarm_qos.xml")
add_test(NAME integration.view.start_stop
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_dds_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}/launch/run_mission.sh
          $<TARGET_FILE:swarm-sim> ${PROJECT_SOURCE_DIR}/launch/scenarios/scenario1.yaml 188 ${CMAKE_CURRENT_BINARY_DIR}/start_stop)
add_test(NAME integration.view.browser
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_dds_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}/launch/run_mission.sh
          $<TARGET_FILE:swarm-sim> ${PROJECT_SOURCE_DIR}/launch/scenarios/scenario1.yaml 189 ${CMAKE_CURRENT_BINARY_DIR}/browser
          browser)
set_tests_properties(integration.view.start_stop integration.view.browser PROPERTIES
  TIMEOUT 90
  LABELS "integration;view"
  ENVIRONMENT "${_view_env}")

# swarm replay --dds (domains 205, 206): a swarm-sim recording replayed onto DDS while
# swarm-view --record observes it: every message it rebuilt equals the file's, its poses
# and metrics the CSVs (replay_dds_check.py); SIGINT mid-replay: exit 130, nothing left.
foreach(_mode equivalence interrupt)
  if(_mode STREQUAL "equivalence")
    set(_domain 205)
  else()
    set(_domain 206)
  endif()
  add_test(NAME integration.replay_dds.${_mode}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_dds_test.sh ${CMAKE_BINARY_DIR} $<TARGET_FILE:swarm-sim>
            ${PROJECT_SOURCE_DIR}/launch/scenarios/scenario1.yaml ${_domain} ${CMAKE_CURRENT_BINARY_DIR}/replay_dds_${_mode}
            ${_mode})
  # ~10 s alone; 23-44 s measured at load average 50-80 on the shared 2 cores.
  set_tests_properties(integration.replay_dds.${_mode} PROPERTIES
    TIMEOUT 180
    LABELS "integration;view"
    ENVIRONMENT "${_view_env}")
endforeach()
