#!/usr/bin/env bash
# SIGINT to launch/run_mission.sh stops every child, still writes the run folder
# (summary.json status "aborted", reason "interrupted"; events.csv ending with its
# mission_end row) and exits 130; no process of
# the mission is left behind.
#
#   interrupt_test.sh RUN_MISSION SCENARIO DOMAIN WORKDIR
set -u
(($# == 4)) || { echo "usage: $0 RUN_MISSION SCENARIO DOMAIN WORKDIR" >&2; exit 2; }
run_mission=$1 scenario=$2 domain=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# Job control: the launcher gets its own process group, and SIGINT is not ignored as
# it would be for a background command of a non-interactive shell.
set -m
# Realtime: 10 steps/s, so the mission is still running when the signal comes.
"$run_mission" "$scenario" --domain "$domain" --realtime --out "$work/run" --quiet &
pid=$!
# Wait until the handshake is done (at most 30 s), then let a few steps run.
for ((t = 0; t < 300; t++)); do
  grep -q "agents READY" "$work/run/world.log" 2>/dev/null && break
  kill -0 "$pid" 2>/dev/null || fail "run_mission.sh ended before the signal"
  sleep 0.1
done
grep -q "agents READY" "$work/run/world.log" || fail "the handshake did not complete within 30 s"
sleep 2
kill -INT "$pid"
wait "$pid"
rc=$?
echo "run_mission.sh exit code $rc"
left=$(pgrep -f -- "swarm-(agent|world) .*--domain $domain( |\$)" || true)
[[ -z $left ]] || fail "processes left behind: $(ps -o pid=,args= -p $left | tr '\n' ';')"
((rc == 130)) || fail "expected exit code 130, got $rc"
grep -q '"status": "aborted"' "$work/run/summary.json" || fail "summary.json does not say aborted"
grep -q '"reason": "interrupted"' "$work/run/summary.json" || fail "summary.json does not say interrupted"
last=$(tail -n 1 "$work/run/events.csv")
[[ $last == *,mission_end,*"aborted: interrupted" ]] || fail "events.csv does not end with its mission_end row: $last"
steps=$(($(wc -l <"$work/run/metrics.csv") - 1))
((steps > 10)) || fail "only $steps steps recorded"
for i in 1 2 3 4; do
  [[ -s $work/run/agent-$i.log ]] || fail "no log of agent $i"
done
echo "PASS ($steps steps recorded before the interrupt)"
