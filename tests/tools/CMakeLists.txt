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
