#!/usr/bin/env bash
# The discovery settings (docs/DEPLOYMENT.md "Discovery"): for each of simple, peers and
# server, a Scenario 1 mission through run_mission.sh --discovery MODE equals swarm-sim
# byte for byte, and the processes listen where that setting says while it runs:
#   simple  every process on the domain's SPDP multicast port 7400 + 250 d; nobody on the
#           hub port 7400 + 250 d + 2
#   peers, server  nobody on the multicast port; the world alone on the hub port
# Then: a second world with peers discovery on the domain while the first runs exits 1
# naming the taken port, and a bad value is refused (exit 2) naming the option and value.
#
#   discovery_test.sh BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR
set -u
(($# == 5)) || { echo "usage: $0 BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR" >&2; exit 2; }
bin=$1 sim=$2 scenario=$3 domain=$4 work=$5
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
rm -rf "$work"
mkdir -p "$work"
pid=""
fail() {
  echo "FAIL: $*" >&2
  [[ -n $pid ]] && kill -TERM "$pid" 2>/dev/null && wait "$pid"  # run_mission.sh stops its processes
  exit 1
}
mcast=$((7400 + 250 * domain)) hub=$((7400 + 250 * domain + 2))
steps=(--set time.max_steps=150)

# listeners PORT: the names of the processes with a UDP socket bound to PORT.
listeners() {
  ss -uanpH "sport = :$1" 2>/dev/null | grep -o '(("[^"]*"' | sed 's/(("//; s/"//' | sort | uniq -c | tr '\n' ' '
}

"$sim" "$scenario" --seed 1 --out "$work/sim" --quiet "${steps[@]}"
sim_rc=$?
for mode in simple peers server; do
  echo "== $mode"
  SWARM_BIN_DIR=$bin "$root/launch/run_mission.sh" "$scenario" --discovery "$mode" --domain "$domain" --seed 1 \
    --out "$work/$mode" --quiet --pace 0.02 "${steps[@]}" &
  pid=$!
  for ((t = 0; t < 300; t++)); do
    grep -q "READY after" "$work/$mode/world.log" 2>/dev/null && break
    sleep 0.1
  done
  grep -q "READY after" "$work/$mode/world.log" 2>/dev/null || fail "$mode: no handshake within 30 s"
  m=$(listeners "$mcast") h=$(listeners "$hub")
  echo "   multicast port $mcast: ${m:-nobody}; hub port $hub: ${h:-nobody}"
  if [[ $mode == simple ]]; then
    [[ $m == *" 1 swarm-world"* && $m == *" 4 swarm-agent"* ]] || fail "simple: not every process on the multicast port ($m)"
    [[ -z $h ]] || fail "simple: someone listens on the hub port ($h)"
  else
    [[ -z $m ]] || fail "$mode: processes on the multicast port ($m)"
    [[ $h == *" 1 swarm-world"* && $h != *agent* ]] || fail "$mode: the world is not alone on the hub port ($h)"
    if [[ $mode == peers ]]; then
      out=$("$bin/world/swarm-world" "$scenario" --discovery peers --domain "$domain" --out "$work/second" --quiet \
        --wait-timeout 5 2>&1)
      rc=$?
      ((rc == 1)) && [[ $out == *"UDP port $hub"*"is taken"* ]] || fail "second peers world: exit $rc, '$out'"
      echo "   a second world: exit 1, '$out'"
    fi
  fi
  wait "$pid"
  rc=$? pid=""
  ((rc == sim_rc)) || fail "$mode: run_mission.sh exited with $rc, swarm-sim with $sim_rc (see $work/$mode/world.log)"
  grep -q "discovery $mode" "$work/$mode/world.log" || fail "$mode: world.log does not name the discovery"
  "$root/tests/compare_runs.sh" "$work/$mode" "$work/sim" || fail "$mode: the distributed run differs from swarm-sim"
done

out=$("$bin/agent/swarm-agent" --id 1 --domain "$domain" --discovery multicast 2>&1)
rc=$?
((rc == 2)) && [[ $out == *"--discovery=multicast: expected simple, peers or server"* ]] || fail "bad value: exit $rc, '$out'"
out=$(SWARM_DISCOVERY=none "$bin/agent/swarm-agent" --id 1 --domain "$domain" 2>&1)
rc=$?
((rc == 2)) && [[ $out == *"SWARM_DISCOVERY=none: expected"* ]] || fail "bad SWARM_DISCOVERY: exit $rc, '$out'"
out=$(SWARM_BIN_DIR=$bin "$root/launch/run_mission.sh" "$scenario" --discovery none --domain "$domain" 2>&1)
rc=$?
((rc == 2)) && [[ $out == *"--discovery 'none': expected simple, peers or server"* ]] || fail "run_mission bad value: exit $rc, '$out'"
# The launcher's default (launch/cli.sh run_discovery): simple, peers above 64 agents,
# whatever --discovery or $SWARM_DISCOVERY says before either.
got=$(bash -c 'source "$1/launch/cli.sh"; unset SWARM_DISCOVERY; opt_discovery=""
  echo "$(run_discovery) $(run_discovery 4) $(run_discovery 64) $(run_discovery 65)"
  SWARM_DISCOVERY=server; echo "$(run_discovery 65)"; opt_discovery=simple; echo "$(run_discovery 128)"' _ "$root")
[[ $got == "simple simple simple peers"$'\n'"server"$'\n'"simple" ]] || fail "run_discovery defaults: '$got'"
echo "run_discovery: none/4/64/65 agents -> simple simple simple peers; SWARM_DISCOVERY and --discovery win"
left=$(pgrep -f -- "swarm-(agent|world) .*--domain $domain( |\$)" || true)
[[ -z $left ]] || fail "processes left behind on domain $domain"
echo "PASS"
