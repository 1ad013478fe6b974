# The recording (docs/RECORDING.md) read by the official MCAP library (@mcap/core from
# npm, installed into build/npm by launch/swarm test).
add_test(NAME record.independent_reader
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/independent_reader_test.sh $<TARGET_FILE:swarm-sim>
          ${PROJECT_SOURCE_DIR}/launch/scenarios/scenario1.yaml ${CMAKE_CURRENT_BINARY_DIR}/independent_reader
          ${CMAKE_CURRENT_SOURCE_DIR}/check_mcap.mjs ${CMAKE_BINARY_DIR}/npm --set time.max_steps=120)
set_tests_properties(record.independent_reader PROPERTIES TIMEOUT 120 LABELS record)
# Every 7th step, two layers: the counts follow recording.every_steps and recording.maps.
add_test(NAME record.independent_reader_every_7
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/independent_reader_test.sh $<TARGET_FILE:swarm-sim>
          ${PROJECT_SOURCE_DIR}/launch/scenarios/scenario2.yaml ${CMAKE_CURRENT_BINARY_DIR}/every_7
          ${CMAKE_CURRENT_SOURCE_DIR}/check_mcap.mjs ${CMAKE_BINARY_DIR}/npm --set time.max_steps=100
          --set recording.every_steps=7 "--set=recording.maps=[revisit, probability]")
set_tests_properties(record.independent_reader_every_7 PROPERTIES TIMEOUT 120 LABELS record ENVIRONMENT DUMP_STEP=42)
