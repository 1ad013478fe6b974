# Integration tests: real processes (swarm-world + N swarm-agent over DDS), each on its
# own DDS domain so parallel ctest runs never cross-talk, each with a timeout.
set(_run_mission ${PROJECT_SOURCE_DIR}/launch/run_mission.sh)
set(_driver ${CMAKE_CURRENT_SOURCE_DIR}/equivalence_test.sh)
set(_scenarios ${PROJECT_SOURCE_DIR}/launch/scenarios)

function(swarm_equivalence_test name scenario domain)
  add_test(NAME integration.equivalence.${name}
    COMMAND bash ${_driver} ${_run_mission} $<TARGET_FILE:swarm-sim> ${scenario} ${domain}
            ${CMAKE_CURRENT_BINARY_DIR}/${name} 1 ${ARGN})
  set_tests_properties(integration.equivalence.${name} PROPERTIES
    TIMEOUT 300
    LABELS integration
    ENVIRONMENT "SWARM_BIN_DIR=${CMAKE_BINARY_DIR};SWARM_QOS_FILE=${PROJECT_SOURCE_DIR}/common/dds/swarm_qos.xml")
endfunction()

# Scenario 1 (Sec. 5.1): R_c = 4000 m, the team is always connected.
swarm_equivalence_test(scenario1 ${_scenarios}/scenario1.yaml 101)
# Scenario 2 (Sec. 5.2): R_c = 1000 m, range-limited relaying and connectivity control.
swarm_equivalence_test(scenario2 ${_scenarios}/scenario1.yaml 102 --set comm.range_m=1000)
# With loss and delay on the links (the world decides both from its counter-based
# generator, so the distributed run still equals the embedded one).
swarm_equivalence_test(loss_delay ${_scenarios}/scenario1.yaml 115 --set comm.range_m=1000 --set comm.loss_prob=0.2
                       --set comm.delay_steps=2)
# The link models of issue 10 (docs/CONFIG.md, "Link models"): the world decides every
# delivery from its own poses and the counter-based generator, so with path loss,
# shadowing, fragments, bursts, queues and scheduled events the distributed run still
# writes the embedded engine's files (radio.csv included) byte for byte.
swarm_equivalence_test(radio_preset ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/radio_preset.yaml 172)
swarm_equivalence_test(radio_events ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/radio_events.yaml 173)

# The recording with every map layer, every 3rd step: the world, which gets the
# pheromone and revisit maps in the telemetry, writes the same recording.mcap as
# swarm-sim (compare_runs.sh compares it with every equivalence test).
swarm_equivalence_test(recording ${_scenarios}/scenario1.yaml 184 --set comm.range_m=1000 --set time.max_steps=120
                       --set recording.every_steps=3)

# Every share encoding (docs/CONFIG.md "Share encodings") with loss and delay on the
# links, so that delta copies go stale and recover at keyframes in the agent processes
# exactly as in the embedded engine. Domains 176-179; int8 and int16 one after the other
# on 176.
set(_lossy --set comm.range_m=1000 --set comm.loss_prob=0.2 --set comm.delay_steps=1 --set time.max_steps=300)
add_test(NAME integration.equivalence.encoding_int8_int16
  COMMAND bash -c "bash \"$0\" \"$1\" \"$2\" \"$3\" 176 \"$4/int8\" 1 \"\${@:5}\" --set comm.encoding.kind=int8 && bash \"$0\" \"$1\" \"$2\" \"$3\" 176 \"$4/int16\" 1 \"\${@:5}\" --set comm.encoding.kind=int16"
          ${_driver} ${_run_mission} $<TARGET_FILE:swarm-sim> ${_scenarios}/scenario1.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/encoding_int8_int16 ${_lossy})
set_tests_properties(integration.equivalence.encoding_int8_int16 PROPERTIES
  TIMEOUT 300
  LABELS integration
  ENVIRONMENT "SWARM_BIN_DIR=${CMAKE_BINARY_DIR};SWARM_QOS_FILE=${PROJECT_SOURCE_DIR}/common/dds/swarm_qos.xml")
swarm_equivalence_test(encoding_delta8 ${_scenarios}/scenario1.yaml 177 ${_lossy}
                       --set comm.encoding.kind=delta8 --set comm.encoding.keyframe_every=7)
swarm_equivalence_test(encoding_delta16_evidence ${_scenarios}/scenario1.yaml 178 ${_lossy}
                       --set comm.encoding.kind=delta16 --set comm.encoding.keyframe_every=5 --set maps.fusion=evidence)
swarm_equivalence_test(encoding_observations ${_scenarios}/scenario1.yaml 179 ${_lossy}
                       --set comm.encoding.kind=observations --set maps.fusion=evidence)

# 32 agent processes (random placement, R_c = 1000 m so deliveries differ per agent),
# 150 steps: the relay and deliveries give the same files as the embedded engine.
swarm_equivalence_test(n32 ${_scenarios}/scenario1.yaml 171 --set team.size=32 --set team.placement=random
                       --set time.max_steps=150 --set comm.range_m=1000)
# 33 processes: alone, so that the others' step deadlines do not starve (a parallel
# integration.rejoin lost all its agents at once while this ran beside it).
set_tests_properties(integration.equivalence.n32 PROPERTIES RUN_SERIAL TRUE)
# The sanitizer stages' DDS tests (launch/swarm test, docs/HARDENING.md): a short mission,
# world + agents, equal to the embedded engine. build-asan/: under ASan/UBSan (domain 116).
# build-tsan/: under TSan (domain 210), the agents' listener threads and the world's loop
# with its recording writer thread; a report ends the process (halt_on_error) and fails it.
if(SWARM_SANITIZE STREQUAL "thread")
  swarm_equivalence_test(tsan ${_scenarios}/scenario1.yaml 210 --set time.max_steps=60 --set comm.range_m=1000
                         --set runtime.step_timeout_s=10)
  set_tests_properties(integration.equivalence.tsan PROPERTIES LABELS "integration;tsan")
elseif(SWARM_SANITIZE)
  swarm_equivalence_test(sanitized ${_scenarios}/scenario1.yaml 116 --set time.max_steps=150)
  set_tests_properties(integration.equivalence.sanitized PROPERTIES LABELS "integration;sanitizer")
endif()

# Ctrl-C to the launcher: exit 130, run folder written, nothing left behind.
add_test(NAME integration.interrupt
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.sh ${_run_mission} ${_scenarios}/scenario1.yaml 103
          ${CMAKE_CURRENT_BINARY_DIR}/interrupt)
# A killed agent (SIGKILL) becomes LOST, the mission completes; restarted, it rejoins
# and its map re-converges.
add_test(NAME integration.rejoin
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rejoin_test.sh ${CMAKE_BINARY_DIR} ${_scenarios}/scenario1.yaml 104
          ${CMAKE_CURRENT_BINARY_DIR}/rejoin)
# The world killed mid-mission (SIGABRT, SIGKILL): exit 128 + signal, the run folder
# complete up to its last checkpoint, summary.json status "crashed" with the signal, its
# recording.mcap finished and read by @mcap/core.
add_test(NAME integration.crash
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crash_test.sh ${_run_mission} ${_scenarios}/scenario1.yaml 136
          ${CMAKE_CURRENT_BINARY_DIR}/crash ${PROJECT_SOURCE_DIR}/tests/record/check_mcap.mjs ${CMAKE_BINARY_DIR}/npm)
set_tests_properties(integration.interrupt integration.rejoin integration.crash PROPERTIES
  TIMEOUT 120
  LABELS integration
  ENVIRONMENT "SWARM_BIN_DIR=${CMAKE_BINARY_DIR};SWARM_QOS_FILE=${PROJECT_SOURCE_DIR}/common/dds/swarm_qos.xml")

# Test-only executables (this directory is built only with BUILD_TESTING).
add_executable(swarm-spoof spoof_main.cpp)
target_link_libraries(swarm-spoof PRIVATE swarm::agent swarm::dds CLI11::CLI11)
add_executable(swarm-ddsping ddsping_main.cpp)
target_link_libraries(swarm-ddsping PRIVATE swarm::dds CLI11::CLI11)

set(_env "SWARM_BIN_DIR=${CMAKE_BINARY_DIR};SWARM_QOS_FILE=${PROJECT_SOURCE_DIR}/common/dds/swarm_qos.xml")
# Bad DDS input (swarm-spoof): refused, counted, logged once; the run equals swarm-sim.
add_test(NAME integration.spoof
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spoof_test.sh ${CMAKE_BINARY_DIR} $<TARGET_FILE:swarm-sim>
          ${_scenarios}/scenario1.yaml 105 ${CMAKE_CURRENT_BINARY_DIR}/spoof)
# Two missions on one domain: each refuses the other's samples and equals swarm-sim.
add_test(NAME integration.two_worlds
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/two_worlds_test.sh ${CMAKE_BINARY_DIR} $<TARGET_FILE:swarm-sim>
          ${_scenarios}/scenario1.yaml 106 ${CMAKE_CURRENT_BINARY_DIR}/two_worlds)
# The discovery settings (docs/DEPLOYMENT.md "Discovery"): simple, peers and server each
# == swarm-sim, each listening where it says; a second peers world on the domain refused.
add_test(NAME integration.discovery
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/discovery_test.sh ${CMAKE_BINARY_DIR} $<TARGET_FILE:swarm-sim>
          ${_scenarios}/scenario1.yaml 227 ${CMAKE_CURRENT_BINARY_DIR}/discovery)
set_tests_properties(integration.discovery PROPERTIES TIMEOUT 180 LABELS integration ENVIRONMENT "${_env}")
# Range limit over DDS: R_c = 600 m, no connectivity control, 600 steps.
add_test(NAME integration.range
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/range_test.sh ${_run_mission} $<TARGET_FILE:swarm-sim>
          ${_scenarios}/scenario1.yaml 107 ${CMAKE_CURRENT_BINARY_DIR}/range 600 600)
set_tests_properties(integration.spoof integration.two_worlds integration.range PROPERTIES
  TIMEOUT 180
  LABELS integration
  ENVIRONMENT "${_env}")
# Admission of processes by sender (docs/DDS.md, "Admission"): a forged DONE, a READY
# that pre-empts an unstarted agent, a restart inside the dead process's lease.
foreach(_case forged_done preempt restart_in_lease)
  if(_case STREQUAL forged_done)
    set(_domain 108)
  elseif(_case STREQUAL preempt)
    set(_domain 109)
  else()
    set(_domain 110)
  endif()
  add_test(NAME integration.admission.${_case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/admission_test.sh ${_case} ${CMAKE_BINARY_DIR} $<TARGET_FILE:swarm-sim>
            ${_scenarios}/scenario1.yaml ${_domain} ${CMAKE_CURRENT_BINARY_DIR}/admission_${_case})
  set_tests_properties(integration.admission.${_case} PROPERTIES TIMEOUT 150 LABELS integration ENVIRONMENT "${_env}")
endforeach()
# DDS Security (docs/DEPLOYMENT.md "DDS Security"): a secure mission == swarm-sim; a
# participant without credentials gets and injects nothing; agent 2's credentials cannot
# read agent 3's topics or write the world's; bad credentials are refused naming the file.
set(_secure_domain 120)
foreach(_case equivalence intruder agent2 credentials)
  add_test(NAME integration.secure.${_case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/secure_test.sh ${_case} ${CMAKE_BINARY_DIR} $<TARGET_FILE:swarm-sim>
            ${_scenarios}/scenario1.yaml ${_secure_domain} ${CMAKE_CURRENT_BINARY_DIR}/secure_${_case})
  set_tests_properties(integration.secure.${_case} PROPERTIES TIMEOUT 120 LABELS "integration;security"
                       ENVIRONMENT "${_env}")
  math(EXPR _secure_domain "${_secure_domain} + 1")
endforeach()
# ... and the live view follows a secure mission with the observer's credentials only.
add_test(NAME integration.secure.view
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/secure_test.sh view ${CMAKE_BINARY_DIR} $<TARGET_FILE:swarm-sim>
          ${_scenarios}/scenario1.yaml 118 ${CMAKE_CURRENT_BINARY_DIR}/secure_view)
set_tests_properties(integration.secure.view PROPERTIES TIMEOUT 150 LABELS "integration;security;view"
                     ENVIRONMENT "${_env}")
# Resource bounds under abuse (docs/DDS.md, "Bad input"): a flood of 10^5 samples on every
# step topic; single samples of 10^7 elements and raw CDR with false length fields; 400
# fake writers (allocation limits); an observer started late with --wait-observers. Each compares with an unabused mission.
foreach(_case flood bounded observer writers)
  if(_case STREQUAL flood)
    set(_domain 128)
  elseif(_case STREQUAL bounded)
    set(_domain 129)
  elseif(_case STREQUAL writers)
    set(_domain 131)
  else()
    set(_domain 130)
  endif()
  add_test(NAME integration.abuse.${_case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/abuse_test.sh ${_case} ${CMAKE_BINARY_DIR} $<TARGET_FILE:swarm-sim>
            ${_scenarios}/scenario1.yaml ${_domain} ${CMAKE_CURRENT_BINARY_DIR}/abuse_${_case})
  set_tests_properties(integration.abuse.${_case} PROPERTIES TIMEOUT 180 LABELS integration ENVIRONMENT "${_env}")
endforeach()
