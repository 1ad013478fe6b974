#!/usr/bin/env bash
# Admission of processes over DDS (docs/DDS.md, "Admission"), Scenario 1, each case a
# mission that must still complete (world exit 0, summary "complete"), nothing left behind:
#   forged_done       another participant publishes DONE with the world's id and hash
#                     (both readable by anyone): every agent ignores it and counts
#                     status.foreign_participant; the run equals swarm-sim byte for byte.
#   preempt           a participant announces READY for agent 3, with every endpoint the
#                     world checks, before the real agent 3 starts, and then stays silent:
#                     the real agent waits as the candidate, takes over when the impostor
#                     is LOST, and REJOINs.
#   restart_in_lease  agent 2 is killed with SIGKILL and restarted at once, while its dead
#                     participant is still inside its lease: the new process waits as the
#                     candidate, takes over when the old one is LOST, and REJOINs; the
#                     killed process's log is kept (appended, not overwritten).
#
#   admission_test.sh CASE BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR
set -u
(($# == 6)) || { echo "usage: $0 CASE BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR" >&2; exit 2; }
case_=$1 bin=$2 sim=$3 scenario=$4 domain=$5 work=$6
rm -rf "$work"
mkdir -p "$work"
# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
agent() {  # id [env...]
  local id=$1
  shift
  env "$@" "$bin/agent/swarm-agent" --id "$id" --domain "$domain" --world-id "$wid" --log-dir "$work/logs" \
    >/dev/null 2>&1 &
  pids+=($!)
  last_agent=$!
}
spoof="$bin/tests/integration/swarm-spoof"
wid="admission-$case_-$$-$(date +%s%N)"
"$bin/world/swarm-world" "$scenario" --domain "$domain" --world-id "$wid" --pace 0.01 --out "$work/run" --quiet \
  --set runtime.step_timeout_s=0.3 --set runtime.lost_after=3 >"$work/world.out" 2>&1 &
world=$!
pids+=("$world")
udp_qos=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/common/dds/profiles/udp.xml

case $case_ in
  forged_done)
    for i in 1 2 3 4; do agent "$i"; done
    "$spoof" --domain "$domain" --world-id "$wid" --forge-done --timeout 60 >"$work/spoof.out" 2>&1 &
    pids+=($!)
    ;;
  preempt)
    "$spoof" --domain "$domain" --world-id "$wid" --preempt 3 --timeout 90 >"$work/spoof.out" 2>&1 &
    pids+=($!)
    wait_for 20 "$work/spoof.out" "READY for agent 3 announced" || fail "the impostor did not announce READY"
    for i in 1 2 4; do agent "$i"; done
    sleep 1
    agent 3
    ;;
  restart_in_lease)
    for i in 1 2 3 4; do
      agent "$i"
      [[ $i == 2 ]] && victim=$last_agent
    done
    wait_for 30 "$work/run/world.log" "all 4 agents READY" || fail "handshake did not complete"
    sleep 1
    kill -KILL "$victim"
    # At once: the dead participant stays alive for the lease (6 s). UDP only, as in
    # rejoin_test.sh (Fast-DDS#2811: a zombie shared-memory port after SIGKILL).
    agent 2 SWARM_QOS_FILE="$udp_qos"
    ;;
  *) fail "unknown case $case_" ;;
esac

wait "$world"
rc=$?
for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
left=$(pgrep -f -- "swarm-(agent|world|spoof) .*--world-id $wid( |\$)" || true)
[[ -z $left ]] || fail "processes left behind: $(ps -o pid=,args= -p $left | tr '\n' ';')"
((rc == 0)) || fail "swarm-world exited with $rc, expected 0 (see $work/run/world.log)"
grep -q '"status": "complete"' "$work/run/summary.json" || fail "summary.json does not say complete"

case $case_ in
  forged_done)
    grep -q "forged DONE" "$work/spoof.out" || fail "the forger did not publish (mission too short?)"
    "$sim" "$scenario" --out "$work/sim" --quiet --set runtime.step_timeout_s=0.3 --set runtime.lost_after=3 ||
      fail "swarm-sim failed"
    bash "$(dirname "${BASH_SOURCE[0]}")/../compare_runs.sh" "$work/run" "$work/sim" || fail "run differs from swarm-sim"
    python3 - "$work/logs" <<'PY' || fail "the forged DONE was not refused by every agent"
import json, sys
for i in range(1, 5):
    s = json.load(open(f"{sys.argv[1]}/agent-{i}.stats.json"))
    n = s["rejections"].get("status.foreign_participant", 0)
    print(f"agent {i}: exit {s['exit_code']}, steps {s['steps']}, status.foreign_participant {n}")
    assert n >= 1 and s["exit_code"] == 0
PY
    ;;
  preempt | restart_in_lease)
    id=3
    [[ $case_ == restart_in_lease ]] && id=2
    grep -E ",(lost|rejoin),$id," "$work/run/events.csv" || true
    awk -F, -v a=$id '$3 == "lost" && $4 == a' "$work/run/events.csv" | grep -q . || fail "agent $id was not LOST"
    awk -F, -v a=$id '$3 == "rejoin" && $4 == a' "$work/run/events.csv" | grep -q . || fail "agent $id did not REJOIN"
    grep -q "agent $id: process .* replaces" "$work/run/world.log" || fail "no takeover of agent $id in world.log"
    if [[ $case_ == restart_in_lease ]]; then
      starts=$(grep -c "swarm-agent 2 (pid" "$work/logs/agent-2.log")
      ((starts == 2)) || fail "agent-2.log holds $starts process starts, expected 2 (the killed one's log kept)"
    fi
    ;;
esac
echo "PASS ($case_)"
