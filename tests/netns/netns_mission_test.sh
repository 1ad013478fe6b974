#!/usr/bin/env bash
# Cross-host tests without hosts: swarm-world and every swarm-agent in its own Linux
# network namespace, joined by veth pairs to a bridge in a namespace of their own,
# UDPv4 only (common/dds/profiles/*.xml: shared memory and data sharing off, an
# interface allow-list of the namespaces' addresses). Traffic never leaves the
# namespaces this test creates; they are deleted at exit, also on failure.
#
#   netns_mission_test.sh MODE BIN_DIR SCENARIO DOMAIN WORKDIR NET_PREFIX
#
#   MODE equivalence  Scenario run across namespaces (SIMPLE discovery over multicast
#                     on the bridge) == swarm-sim byte for byte (trajectories, metrics,
#                     events) for the same seed.
#        linkcut      after ~200 steps agent 2's cable is cut (its veth on the bridge
#                     set down): agent 2 must be reported LOST in events.csv and the
#                     mission must still finish (exit 0 or 3).
#        discovery    multicast blocked in every namespace (iptables); first a control
#                     run shows SIMPLE discovery cannot complete the handshake, then a
#                     `fastdds discovery` server in its own namespace: world and agents
#                     1-2 are clients through discovery_client.xml (address edited in
#                     a copy), agents 3-4 through udp.xml + ROS_DISCOVERY_SERVER;
#                     outputs == swarm-sim.
#   NET_PREFIX        first three octets of the private /24, e.g. 10.213.1
#
# Exit 77 (ctest SKIP) when the machine cannot do it (not root, no ip netns, ...).
set -u
(($# == 6)) || { echo "usage: $0 MODE BIN_DIR SCENARIO DOMAIN WORKDIR NET_PREFIX" >&2; exit 2; }
mode=$1 bin=$2 scenario=$3 domain=$4 work=$5 prefix=$6
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
profiles=$(cd "$here/../../common/dds/profiles" && pwd)
# shellcheck source=netns_lib.sh
source "$here/netns_lib.sh"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
t_start=$(date +%s.%N)
elapsed() { awk -v a="$t_start" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}'; }

nl_require
case $mode in
  equivalence | linkcut) nodes=(w 1 2 3 4) ;;
  discovery)
    command -v fastdds >/dev/null 2>&1 || nl_skip "fastdds (Debian package fastdds-tools) is not installed"
    command -v iptables >/dev/null 2>&1 || nl_skip "iptables is not installed (needed to block multicast)"
    nodes=(w 1 2 3 4 ds)
    ;;
  *) echo "unknown mode $mode" >&2; exit 2 ;;
esac
world_bin=$bin/world/swarm-world agent_bin=$bin/agent/swarm-agent sim_bin=$bin/world/swarm-sim
for b in "$world_bin" "$agent_bin" "$sim_bin"; do [[ -x $b ]] || fail "$b not built"; done

rm -rf "$work"
mkdir -p "$work/logs"
nl_setup "$prefix" "${nodes[@]}" || fail "cannot set up the namespaces"
addrs=()
for n in "${nodes[@]}"; do addrs+=("$(nl_addr "$n")"); done
echo "== namespaces ${NL_TAG}-{br,${nodes[*]// /,}} on $prefix.0/24: ${addrs[*]}"

# udp.xml with the allow-list filled in (each process finds its own address in it).
udp_xml=$work/udp.xml
nl_allow_list_xml "$profiles/udp.xml" "$udp_xml" "${addrs[@]}" || fail "cannot write $udp_xml"

seed=1
sets=()
[[ $mode == linkcut ]] && sets=(--set runtime.step_timeout_s=0.5 --set runtime.lost_after=3)

# run_mission OUT WAIT_S WORLD_ENV AGENT_ENV_FN [GRACE_S]: world + agents 1..4, each in
# its namespace; agents still running GRACE_S (5) s after the world exited are ended.
# Sets world_rc. AGENT_ENV_FN i prints the env assignments of agent i.
run_mission() {
  local out=$1 wait_s=$2 world_env=$3 agent_env_fn=$4 grace=${5:-5} i pids=() wid
  wid="netns-$mode-$$-$(date +%s%N)"
  mkdir -p "$out"
  # shellcheck disable=SC2086
  nl_spawn w "$out.world.out" env $world_env "$world_bin" "$scenario" --seed "$seed" --domain "$domain" \
    --world-id "$wid" --out "$out" --wait-timeout "$wait_s" "${sets[@]}"
  local world=$NL_PID
  for i in 1 2 3 4; do
    # shellcheck disable=SC2046
    nl_spawn "$i" "$out.agent-$i.out" env $($agent_env_fn "$i") "$agent_bin" --id "$i" --domain "$domain" \
      --world-id "$wid" --log-dir "$out" --wait-timeout "$((wait_s + 10))"
    pids+=("$NL_PID")
  done
  if [[ $mode == linkcut ]]; then
    # The world prints a progress line every 200 steps when its stderr is no terminal.
    nl_wait_for 60 "$out.world.out" '^step +200 ' || fail "the mission did not reach step 200 (see $out.world.out)"
    nl_link_down 2
    echo "   agent 2's link cut after $(elapsed) s: $(grep -E '^step' "$out.world.out" | tail -n 1)"
  fi
  wait "$world"
  world_rc=$?
  # The agents exit on DONE; a cut-off agent never sees it and is ended here.
  nl_reap "$grace" "${pids[@]}"
  local ended=$?
  ((ended)) && echo "   $ended agent(s) still running ${grace} s after the world exited: terminated"
  return 0
}

# How the processes get a profile file: SWARM_QOS_FILE (the executables load it) by
# default. FASTRTPS_DEFAULT_PROFILES_FILE works once swarm::dds loads Fast DDS's default
# profiles before looking up swarm_participant (PROFILE_VAR=FASTRTPS_DEFAULT_PROFILES_FILE).
PROFILE_VAR=${PROFILE_VAR:-SWARM_QOS_FILE}
udp_env() { echo "$PROFILE_VAR=$udp_xml"; }

if [[ $mode == discovery ]]; then
  nl_block_multicast || fail "cannot block multicast with iptables in the namespaces"
  echo "== control: SIMPLE discovery with multicast blocked must not complete the handshake"
  run_mission "$work/control" 4 "$PROFILE_VAR=$udp_xml" udp_env 0
  ((world_rc == 1)) || fail "with multicast blocked the SIMPLE run exited $world_rc (expected 1: handshake timeout); is multicast really blocked?"
  grep -h "handshake\|missing\|READY" "$work/control/world.log" 2>/dev/null | tail -n 1 | sed 's/^/   /'
  echo "   ok: exit 1 after $(elapsed) s"

  ds_ip=$(nl_addr ds) ds_port=11811
  nl_spawn ds "$work/logs/discovery-server.out" fastdds discovery -i 0 -l "$ds_ip" -p "$ds_port"
  ds_pid=$NL_PID
  sleep 1
  kill -0 "$ds_pid" 2>/dev/null || { cat "$work/logs/discovery-server.out" >&2; fail "fastdds discovery did not start"; }
  echo "== discovery server 0 at $ds_ip:$ds_port"
  client_xml=$work/discovery_client.xml
  sed -e "s|<address>[^<]*</address><!-- SWARM_DISCOVERY_SERVER address -->|<address>$ds_ip</address>|" \
      -e "s|<port>[^<]*</port><!-- SWARM_DISCOVERY_SERVER port -->|<port>$ds_port</port>|" \
      "$profiles/discovery_client.xml" >"$client_xml"
  grep -q "<address>$ds_ip</address>" "$client_xml" || fail "could not set the server address in $client_xml"
  ds_env() {
    if (($1 <= 2)); then echo "$PROFILE_VAR=$client_xml"
    else echo "$PROFILE_VAR=$udp_xml ROS_DISCOVERY_SERVER=$ds_ip:$ds_port"; fi
  }
  echo "== distributed through the discovery server: world, agents 1-2 discovery_client.xml; agents 3-4 ROS_DISCOVERY_SERVER"
  t1=$(date +%s.%N)
  run_mission "$work/dds" 30 "$PROFILE_VAR=$client_xml" ds_env
else
  echo "== distributed across namespaces, UDP only, SIMPLE discovery (multicast on the bridge)${sets:+, ${sets[*]}}"
  t1=$(date +%s.%N)
  run_mission "$work/dds" 30 "$PROFILE_VAR=$udp_xml" udp_env
fi
echo "   swarm-world exit code $world_rc, mission $(awk -v a="$t1" -v b="$(date +%s.%N)" 'BEGIN{printf "%.2f", b-a}') s wall"
grep -h '"steps_per_s"\|"wall_time_s"' "$work/dds/summary.json" 2>/dev/null | sed 's/^ */   /'

if [[ $mode == linkcut ]]; then
  [[ $world_rc == 0 || $world_rc == 3 ]] || fail "swarm-world exited $world_rc (see $work/dds/world.log)"
  grep -q ',lost,2,' "$work/dds/events.csv" || fail "agent 2 was not reported LOST in events.csv"
  grep -E ',(lost|rejoin),|mission' "$work/dds/events.csv" | sed 's/^/   /'
  grep -q ',lost,[134],' "$work/dds/events.csv" && fail "an agent whose link was up was reported LOST"
  echo "PASS ($(elapsed) s)"
  exit 0
fi

echo "== embedded: swarm-sim --seed $seed"
"$sim_bin" "$scenario" --seed "$seed" --out "$work/sim" --quiet "${sets[@]}"
sim_rc=$?
[[ $world_rc == 0 || $world_rc == 3 ]] || fail "swarm-world exited $world_rc (see $work/dds/world.log and $work/dds.*.out)"
[[ $world_rc == "$sim_rc" ]] || fail "exit codes differ: distributed $world_rc, embedded $sim_rc"
"$here/../compare_runs.sh" "$work/dds" "$work/sim" || fail "the run across namespaces differs from swarm-sim"
echo "PASS ($(elapsed) s)"
