#!/usr/bin/env bash
# The view over DDS and in a real browser (docs/VIEW.md "Tests").
#
#   view_dds_test.sh BIN_DIR RUN_MISSION SWARM_SIM SCENARIO DOMAIN WORKDIR [browser]
#
# A distributed mission (paced, so that it lasts a few seconds) runs while swarm-view
# observes it; the view is stopped mid-mission and another one started and stopped
# again. The run folder must equal swarm-sim's byte for byte (the observer only reads).
# With `browser`, headless Chromium opens the live view during the mission and the
# replay of the run folder afterwards (browser_check.py: from the page's own state and
# canvas pixels); screenshots stay in WORKDIR. Loopback only.
set -u
(($# >= 6)) || { echo "usage: $0 BIN_DIR RUN_MISSION SWARM_SIM SCENARIO DOMAIN WORKDIR [browser]" >&2; exit 2; }
bin=$1 run_mission=$2 sim=$3 scenario=$4 domain=$5 work=$6 browser=${7:-}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
view=$bin/view/swarm-view
rm -rf "$work"
mkdir -p "$work"
# shellcheck source=../integration/lib.sh
source "$here/../integration/lib.sh"

# R_c = 1000 m: the team splits now and then, so the UAVs' maps differ (the browser
# check switches UAV and expects another heat map).
sets=(--set comm.range_m=1000 --set time.max_steps=400)
wid="view-test-$$-$(date +%s%N)"

# diagnose WHAT: fails with the world's log and the views' output (a view that never
# matched or never exited says why there: "following world ...", its errors).
diagnose() {
  local f
  for f in "$work/dds/world.log" "$work"/view*.out; do
    [[ -f $f ]] && { echo "--- $f (tail)" >&2; tail -n 15 "$f" >&2; }
  done
  fail "$1"
}
# start_view NAME: a view on the domain, its address in $work/NAME.url.json.
start_view() {
  "$view" --domain "$domain" --world-id "$wid" --port 0 --url-file "$work/$1.url.json" \
    >"$work/$1.out" 2>&1 &
  view_pid=$!
  pids+=("$view_pid")
  for ((t = 0; t < 100; t++)); do
    [[ -f $work/$1.url.json ]] && return 0
    sleep 0.1
  done
  fail "$1: swarm-view did not start serving (see $work/$1.out)"
}
url_of() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["url"])' "$work/$1.url.json"; }
# stop_view: SIGTERM; the view must exit 130 within 10 s (a deadlocked view does not).
stop_view() {
  local t
  kill -TERM "$view_pid"
  for ((t = 0; t < 100; t++)); do
    kill -0 "$view_pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$view_pid" 2>/dev/null; then
    kill -KILL "$view_pid"
    diagnose "swarm-view $view_pid did not exit within 10 s of SIGTERM"
  fi
  wait "$view_pid"
  local rc=$?
  ((rc == 130)) || diagnose "swarm-view stopped with exit code $rc, expected 130"
}

echo "== view 1 started before the mission (the world waits for it: --wait-observers 1)"
start_view view1
SWARM_WORLD_ID=$wid "$run_mission" "$scenario" --domain "$domain" --out "$work/dds" --quiet --pace 0.04 \
  --wait-observers 1 "${sets[@]}" &
mission=$!
pids+=("$mission")
wait_for 60 "$work/dds/world.log" "observer(s) matched" || diagnose "the world did not see the view within 60 s"
if [[ $browser == browser ]]; then
  /usr/bin/python3 "$here/browser_check.py" live "$(url_of view1)" "$work/browser" || fail "the live view in the browser"
else
  sleep 2
fi
echo "== view 1 stopped mid-mission; views 2-5 join the running mission and are stopped"
kill -0 "$mission" 2>/dev/null || fail "the mission ended before the view was stopped (not a mid-mission stop)"
stop_view
# Joining mid-mission is when the view creates its readers while samples arrive (the
# deadlock of docs/DDS.md "Threads"); stopped after 0.2-1 s, at different moments of it.
v=1
for s in 0.2 0.5 0.8 1; do
  start_view "view$((++v))"
  sleep "$s"
  stop_view
done
kill -0 "$mission" 2>/dev/null || echo "   (the mission ended while views 2-5 ran)"
wait "$mission"
rc=$?
((rc == 0 || rc == 3)) || diagnose "the mission exited with $rc"

echo "== embedded: $sim (the same seed and overrides)"
"$sim" "$scenario" --out "$work/sim" --quiet "${sets[@]}" || [[ $? == 3 ]] || fail "swarm-sim failed"
bash "$here/../compare_runs.sh" "$work/dds" "$work/sim" || fail "the observed run differs from swarm-sim"
if [[ $browser == browser ]]; then
  /usr/bin/python3 "$here/browser_check.py" check-live "$work/browser.json" "$work/dds" || fail "the live view drew other cells"
  echo "== replay of $work/dds in the browser"
  "$view" --replay "$work/dds" --paused --port 0 --url-file "$work/replay.url.json" --quiet >"$work/replay.out" 2>&1 &
  view_pid=$!
  pids+=("$view_pid")
  for ((t = 0; t < 100; t++)); do
    [[ -f $work/replay.url.json ]] && break
    sleep 0.1
  done
  [[ -f $work/replay.url.json ]] || fail "the replay did not start serving (see $work/replay.out)"
  /usr/bin/python3 "$here/browser_check.py" replay "$(url_of replay)" "$work/browser" "$work/dds" 123 ||
    fail "the replay in the browser"
  stop_view
  ls "$work"/browser-*.png
fi
echo "PASS"
