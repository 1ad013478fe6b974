# Cross-host tests in Linux network namespaces (DESIGN.md sec. 7): world and agents in
# separate namespaces joined by veth pairs to a bridge, UDP only through the transport
# profiles of common/dds/profiles/. They need root and `ip netns`; otherwise they exit
# 77 and ctest reports them as skipped with the reason. Each uses its own DDS domain
# and its own private /24, and cleans up every namespace, veth and bridge it made.
set(_netns_driver ${CMAKE_CURRENT_SOURCE_DIR}/netns_mission_test.sh)
set(_scenario1 ${PROJECT_SOURCE_DIR}/launch/scenarios/scenario1.yaml)
set(_profiles ${PROJECT_SOURCE_DIR}/common/dds/profiles)

# The profile files define every profile of swarm_qos.xml with the same QoS.
add_test(NAME netns.profiles
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/profiles_test.sh ${PROJECT_SOURCE_DIR}/common/dds/swarm_qos.xml
          ${_profiles}/udp.xml ${_profiles}/discovery_client.xml)
set_tests_properties(netns.profiles PROPERTIES TIMEOUT 30 LABELS netns)

function(swarm_netns_test name mode domain net_prefix timeout)
  add_test(NAME netns.${name}
    COMMAND bash ${_netns_driver} ${mode} ${CMAKE_BINARY_DIR} ${_scenario1} ${domain}
            ${CMAKE_CURRENT_BINARY_DIR}/${name} ${net_prefix})
  # RUN_SERIAL: five or six DDS processes in lock-step; sharing the two cores with
  # other integration tests would only stretch the step deadlines.
  set_tests_properties(netns.${name} PROPERTIES
    TIMEOUT ${timeout}
    RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77
    LABELS netns
    DEPENDS netns.profiles)
endfunction()

# Scenario 1 across namespaces (SIMPLE discovery, multicast on the bridge) == swarm-sim.
swarm_netns_test(equivalence equivalence 111 10.213.11 180)
# Agent 2's cable cut after ~200 steps: LOST in events.csv, the mission still finishes.
swarm_netns_test(linkcut linkcut 112 10.213.12 180)
# Multicast blocked; discovery through `fastdds discovery` (discovery_client.xml and
# ROS_DISCOVERY_SERVER) == swarm-sim.
swarm_netns_test(discovery_server discovery 113 10.213.13 240)
