#!/usr/bin/env bash
# `swarm replay --dds` (docs/VIEW.md "Replay onto DDS").
#
#   replay_dds_test.sh BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR equivalence|interrupt
#
# A short Scenario 1 run recorded by swarm-sim is replayed onto DDS while swarm-view
# observes the domain and writes what it sees (--record).
#   equivalence: unpaced (--speed 0); replay_dds_check.py: every recorded message the
#     observer rebuilt equals the file's byte for byte (/links aside), and its poses and
#     metrics equal trajectories.csv and metrics.csv at every step.
#   interrupt: paced (--speed 1, real time); SIGINT mid-replay: exit 130 within 5 s,
#     the process gone, the observer got DONE and only the steps played so far.
set -u
(($# == 6)) || { echo "usage: $0 BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR equivalence|interrupt" >&2; exit 2; }
bin=$1 sim=$2 scenario=$3 domain=$4 work=$5 mode=$6
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
view=$bin/view/swarm-view
rm -rf "$work"
mkdir -p "$work"
# shellcheck source=../integration/lib.sh
source "$here/../integration/lib.sh"
wid="replay-test-$$-$(date +%s%N)"
steps=300

echo "== recorded: $sim, $steps steps"
"$sim" "$scenario" --out "$work/run" --quiet --set comm.range_m=1000 --set time.max_steps=$steps ||
  [[ $? == 3 ]] || fail "swarm-sim failed"

info() { python3 -c 'import json,sys,urllib.request
u=json.load(open(sys.argv[1]))["url"]
print(json.load(urllib.request.urlopen(u + "api/info", timeout=5))[sys.argv[2]])' "$work/view.url.json" "$1"; }

echo "== observer: swarm-view --domain $domain --record"
"$view" --domain "$domain" --world-id "$wid" --port 0 --url-file "$work/view.url.json" --record "$work/observed.mcap" \
  --quiet >"$work/view.out" 2>&1 &
view_pid=$!
pids+=("$view_pid")
for ((t = 0; t < 100; t++)); do [[ -f $work/view.url.json ]] && break; sleep 0.1; done
[[ -f $work/view.url.json ]] || fail "swarm-view did not start serving (see $work/view.out)"

if [[ $mode == equivalence ]]; then
  echo "== replay --dds --speed 0"
  timeout 60 "$view" --replay "$work/run" --dds --domain "$domain" --world-id "$wid" --speed 0 --wait-observers 1 \
    >"$work/replay.out" 2>&1
  rc=$?
  ((rc == 0)) || fail "the replay exited with $rc (see $work/replay.out)"
else
  echo "== replay --dds --speed 1, SIGINT after 2 s"
  "$view" --replay "$work/run" --dds --domain "$domain" --world-id "$wid" --speed 1 --wait-observers 1 \
    >"$work/replay.out" 2>&1 &
  replay_pid=$!
  pids+=("$replay_pid")
  wait_for 20 "$work/replay.out" "replaying" || fail "the replay did not start (see $work/replay.out)"
  sleep 2
  kill -0 "$replay_pid" 2>/dev/null || fail "the replay ended before the signal"
  t0=$(date +%s%N)
  kill -INT "$replay_pid"
  wait "$replay_pid"
  rc=$?
  ms=$((($(date +%s%N) - t0) / 1000000))
  ((rc == 130)) || fail "the interrupted replay exited with $rc, expected 130 (see $work/replay.out)"
  ((ms < 5000)) || fail "the replay took $ms ms to stop"
  kill -0 "$replay_pid" 2>/dev/null && fail "the replay process is still there"
  echo "   exit 130 after $ms ms; $(tail -1 "$work/replay.out")"
fi

for ((t = 0; t < 100; t++)); do [[ $(info done) == True ]] && break; sleep 0.1; done
[[ $(info done) == True ]] || fail "the observer did not see the replay's DONE"
seen=$(info steps)
kill -TERM "$view_pid"
wait "$view_pid"
rc=$?
((rc == 130)) || fail "swarm-view stopped with $rc, expected 130 (see $work/view.out)"

if [[ $mode == equivalence ]]; then
  /usr/bin/python3 "$here/replay_dds_check.py" "$work/run" "$work/observed.mcap" || fail "the observer saw another run"
else
  # Paced at 1 recorded second per second (dt = 0.1 s): about 20 of the 300 steps in 2 s.
  ((seen >= 5 && seen <= 60)) || fail "the observer saw $seen steps in ~2 s of a paced replay (expected ~20)"
  echo "   the observer saw $seen of $steps steps, then DONE"
fi
echo "PASS"
