#!/usr/bin/env bash
# An agent killed during the mission becomes LOST after runtime.lost_after missed
# steps; restarted with the same id it announces READY and REJOINs (DESIGN.md sec. 3).
#
#   rejoin_test.sh BIN_DIR SCENARIO DOMAIN WORKDIR
set -u
(($# == 4)) || { echo "usage: $0 BIN_DIR SCENARIO DOMAIN WORKDIR" >&2; exit 2; }
bin=$1 scenario=$2 domain=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  wait 2>/dev/null
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
wait_for() {  # seconds file pattern
  local t
  for ((t = 0; t < $1 * 10; t++)); do
    grep -q -- "$3" "$2" 2>/dev/null && return 0
    sleep 0.1
  done
  return 1
}

wid="rejoin-test-$$-$(date +%s%N)"
"$bin/world/swarm-world" "$scenario" --domain "$domain" --world-id "$wid" --realtime --out "$work/run" --quiet \
  --set runtime.step_timeout_s=0.3 --set runtime.lost_after=3 >"$work/world.out" 2>&1 &
world=$!
pids+=("$world")
for i in 1 2 3 4; do
  "$bin/agent/swarm-agent" --id "$i" --domain "$domain" --world-id "$wid" --log-dir "$work/logs" >/dev/null 2>&1 &
  pids+=($!)
  [[ $i == 2 ]] && victim=$!
done
wait_for 30 "$work/run/world.log" "all 4 agents READY" || fail "handshake did not complete"
sleep 1
kill -KILL "$victim"
# world.log, not events.csv: the CSVs are buffered until the run ends.
wait_for 20 "$work/run/world.log" "agent 2 lost" || fail "agent 2 was not reported LOST"
"$bin/agent/swarm-agent" --id 2 --domain "$domain" --world-id "$wid" --log-dir "$work/logs2" >/dev/null 2>&1 &
pids+=($!)
wait_for 20 "$work/run/world.log" "agent 2 rejoin" || fail "agent 2 did not REJOIN"
sleep 1  # a few steps with the rejoined agent
kill -INT "$world"
wait "$world"
rc=$?
((rc == 130)) || fail "swarm-world exited with $rc, expected 130"
grep -E ',(lost|rejoin),' "$work/run/events.csv"
# The rejoined agent flew again: trajectory rows of agent 2 after the rejoin step.
rejoin_step=$(awk -F, '$3 == "rejoin" && $4 == 2 {print $1; exit}' "$work/run/events.csv")
after=$(awk -F, -v s="$rejoin_step" 'NR > 1 && $1 > s && $3 == 2 && $10 != "a"' "$work/run/trajectories.csv" | wc -l)
((after > 0)) || fail "no commanded step of agent 2 after the rejoin at step $rejoin_step"
echo "PASS (rejoined at step $rejoin_step, $after commanded steps after it)"
