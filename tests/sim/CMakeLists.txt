# End-to-end checks of swarm-sim (one process, no DDS).
add_test(NAME sim.scenario1_complete_and_deterministic
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_scenario1_test.sh $<TARGET_FILE:swarm-sim>
          ${PROJECT_SOURCE_DIR}/launch/scenarios/scenario1.yaml)
set_tests_properties(sim.scenario1_complete_and_deterministic PROPERTIES TIMEOUT 120)

add_test(NAME sim.bad_config_is_rejected
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_bad_input_test.sh $<TARGET_FILE:swarm-sim>
          ${PROJECT_SOURCE_DIR}/launch/scenarios/scenario1.yaml)
set_tests_properties(sim.bad_config_is_rejected PROPERTIES TIMEOUT 60)

add_test(NAME sim.scenario2_mst_connected_30_seeds
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenario2_connectivity_test.sh $<TARGET_FILE:swarm-sim>
          ${PROJECT_SOURCE_DIR}/launch/scenarios/scenario2.yaml 30)
set_tests_properties(sim.scenario2_mst_connected_30_seeds PROPERTIES TIMEOUT 600)

add_test(NAME sim.command_line
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:swarm-sim> $<TARGET_FILE:swarm-world>
          $<TARGET_FILE:swarm-agent> ${PROJECT_SOURCE_DIR}/launch/scenarios/scenario1.yaml)
set_tests_properties(sim.command_line PROPERTIES TIMEOUT 120)
