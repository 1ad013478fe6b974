# Tests of the experiment and plot tools (launch/tools): Python unittest, run by the
# system interpreter (/usr/bin/python3 with Debian's python3-matplotlib), each test class
# one ctest test, against the swarm-sim of this build.
set(_py /usr/bin/python3)
set(_script ${CMAKE_CURRENT_SOURCE_DIR}/test_experiment_tools.py)
foreach(_case StatsTest ResumeTest DeterminismTest PlotTest)
  add_test(NAME tools.${_case}
    COMMAND ${_py} -W ignore::ResourceWarning ${_script} ${_case})
  set_tests_properties(tools.${_case} PROPERTIES
    TIMEOUT 300
    LABELS tools
    ENVIRONMENT "SWARM_SIM=$<TARGET_FILE:swarm-sim>;SWARM_TEST_DIR=${CMAKE_CURRENT_BINARY_DIR}/${_case}")
endforeach()

# results.py, the statistics and the metric registry: no simulation, the committed docs/results.
foreach(_case StatisticsTest RegistryTest ClaimsTest ReportTest CalibrationTest)
  add_test(NAME tools.${_case}
    COMMAND ${_py} -W ignore::ResourceWarning ${CMAKE_CURRENT_SOURCE_DIR}/test_results.py ${_case})
  set_tests_properties(tools.${_case} PROPERTIES TIMEOUT 120 LABELS tools)
endforeach()

# --distributed: run_mission.sh (swarm-world + swarm-agent over DDS, domains 140..) against swarm-sim.
if(TARGET swarm-world AND TARGET swarm-agent)
  add_test(NAME tools.DistributedTest
    COMMAND ${_py} -W ignore::ResourceWarning ${_script} DistributedTest)
  set_tests_properties(tools.DistributedTest PROPERTIES
    TIMEOUT 300
    LABELS "tools;integration"
    ENVIRONMENT "SWARM_SIM=$<TARGET_FILE:swarm-sim>;SWARM_BIN_DIR=${CMAKE_BINARY_DIR};SWARM_TEST_DOMAIN=140;SWARM_QOS_FILE=${PROJECT_SOURCE_DIR}/common/dds/swarm_qos.xml;SWARM_TEST_DIR=${CMAKE_CURRENT_BINARY_DIR}/DistributedTest")
endif()

# The front door (launch/swarm, cli.sh, run_mission.sh) and swarm experiment's checks and
# provenance (test_cli.py), against this build's swarm-sim.
foreach(_case CliTest StaleBuildTest ExperimentCheckTest)
  add_test(NAME tools.${_case}
    COMMAND ${_py} -W ignore::ResourceWarning ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py ${_case})
  set_tests_properties(tools.${_case} PROPERTIES
    TIMEOUT 300
    LABELS tools
    ENVIRONMENT "SWARM_BIN_DIR=${CMAKE_BINARY_DIR};SWARM_TEST_DOMAIN=150;SWARM_TEST_DIR=${CMAKE_CURRENT_BINARY_DIR}/${_case}")
endforeach()

# launch/tools/compose.py: compose files for any N; the committed ones are its output for N = 4.
add_test(NAME tools.ComposeTest
  COMMAND ${_py} -W ignore::ResourceWarning ${CMAKE_CURRENT_SOURCE_DIR}/test_compose.py)
set_tests_properties(tools.ComposeTest PROPERTIES TIMEOUT 60 LABELS tools)

# Issue 11, the Python side (test_pytools.py): mcapread.py against MCAP files written and
# read back by the official @mcap/core (node, installed into build/npm by the test
# command), load_run, swarm plot --video (ffprobe counts the frames) and --format svg|pdf.
foreach(_case McapReaderTest LoadRunTest VideoTest FormatTest)
  add_test(NAME tools.${_case}
    COMMAND ${_py} -W ignore::ResourceWarning ${CMAKE_CURRENT_SOURCE_DIR}/test_pytools.py ${_case})
  set_tests_properties(tools.${_case} PROPERTIES
    TIMEOUT 300
    LABELS tools
    ENVIRONMENT "SWARM_SIM=$<TARGET_FILE:swarm-sim>;SWARM_NPM_DIR=${CMAKE_BINARY_DIR}/npm;SWARM_TEST_DIR=${CMAKE_CURRENT_BINARY_DIR}/${_case}")
endforeach()
