#!/usr/bin/env bash
# The world dies mid-mission (SIGABRT, then SIGKILL in a second mission): the launcher
# exits 128 + signal and the run folder is complete up to the world's last checkpoint:
# summary.json status "crashed" with the signal, `steps` = S > 0, metrics.csv rows for
# steps 0..S-1 exactly, trajectories.csv N rows for each of them, links.csv and
# events.csv only steps < S, events.csv ending with mission_end "crashed: ...". The
# recording.mcap the world left without its footer is finished by the launcher
# (finish_crashed.py): the official @mcap/core (CHECKER, node, NPM_DIR) reads it, every
# CRC and index, and finds exactly the steps 0..K-1 of crash.recording_steps = K, with
# 0 < K <= S and every map channel one message per step.
#
#   crash_test.sh RUN_MISSION SCENARIO DOMAIN WORKDIR CHECKER NPM_DIR
set -u
(($# == 6)) || { echo "usage: $0 RUN_MISSION SCENARIO DOMAIN WORKDIR CHECKER NPM_DIR" >&2; exit 2; }
run_mission=$1 scenario=$2 domain=$3 work=$4 checker=$5
export SWARM_NPM_DIR=$6
[[ -d $SWARM_NPM_DIR/node_modules/@mcap/core ]] || { echo "FAIL: no @mcap/core in $SWARM_NPM_DIR (launch/swarm test installs it)" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

steps_on_disk() {  # DIR: summary.json's steps (0 while there is none)
  python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["steps"])' "$1/summary.json" 2>/dev/null || echo 0
}

crash_once() {  # SIGNAL NUMBER
  local sig=$1 num=$2 run=$work/$1 pid world t rc
  # 200 steps/s: the world checkpoints (every 0.1 s) many times before the signal.
  "$run_mission" "$scenario" --domain "$domain" --pace 0.005 --out "$run" --quiet &
  pid=$!
  pids+=("$pid")
  for ((t = 0; t < 300; t++)); do
    (($(steps_on_disk "$run") >= 40)) && break
    kill -0 "$pid" 2>/dev/null || fail "$sig: run_mission.sh ended before the signal"
    sleep 0.1
  done
  (($(steps_on_disk "$run") >= 40)) || fail "$sig: no 40 steps on disk within 30 s"
  # The world is the launcher's child running swarm-world (by pid, not by name).
  world=$(ps -o pid=,comm= --ppid "$pid" | awk '$2 == "swarm-world" {print $1}')
  [[ -n $world ]] || fail "$sig: no swarm-world child of the launcher"
  kill -s "$sig" "$world"
  wait "$pid"
  rc=$?
  ((rc == 128 + num)) || fail "$sig: launcher exit code $rc, expected $((128 + num))"
  python3 - "$run" "$sig" "$num" <<'PY' || fail "$sig: run folder not complete (above)"
import csv, json, sys
run, name, num = sys.argv[1], sys.argv[2], int(sys.argv[3])
s = json.load(open(f"{run}/summary.json"))
def check(cond, what):
    if not cond:
        print(f"  {name}: {what}", file=sys.stderr)
        sys.exit(1)
check(s["status"] == "crashed", f"status {s['status']}")
K = s["crash"].pop("recording_steps", None)
check(s["crash"] == {"exit_status": 128 + num, "signal": num, "signal_name": "SIG" + name}, f"crash {s['crash']}")
check(s["reason"].startswith(f"swarm-world killed by SIG{name}"), f"reason {s['reason']}")
S = s["steps"]
rows = lambda f: list(csv.DictReader(open(f"{run}/{f}")))
metrics = rows("metrics.csv")
check([int(r["step"]) for r in metrics] == list(range(S)), f"metrics.csv steps are not 0..{S - 1}")
check(float(metrics[-1]["avg_uncertainty"]) == float(s["final_uncertainty"]), "summary and metrics.csv disagree")
traj = rows("trajectories.csv")
team = len({r["agent"] for r in traj})
check(team == 4 and [int(r["step"]) for r in traj] == [k for k in range(S) for _ in range(team)],
      "trajectories.csv is not 4 rows per step 0..S-1")
check(all(int(r["step"]) < S for r in rows("links.csv")), "links.csv has rows past the last step")
events = rows("events.csv")
check(all(int(r["step"]) < S for r in events), "events.csv has rows past the last step")
check(events[-1]["event"] == "mission_end" and events[-1]["detail"].startswith("crashed: "),
      f"events.csv ends with {events[-1]}")
check(K is not None and 0 < K <= S, f"recording_steps {K} (steps {S})")
json.dump({"team_size": 4, "steps": list(range(K)), "layers": ["probability", "uncertainty", "pheromone", "revisit"],
           "cells_x": 50, "cells_y": 50}, open(f"{run}/expect.json", "w"))
print(f"  SIG{name}: {S} steps on disk, every file consistent; recording.mcap finished at {K} steps")
PY
  node "$checker" "$run/recording.mcap" --expect "$run/expect.json" >"$run/check.json" ||
    fail "$sig: @mcap/core does not accept the finished recording: $(cat "$run/check.json")"
  echo "  SIG$sig: @mcap/core reads the recording: $(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["checks"]))' "$run/check.json") checks"
}

crash_once ABRT 6
crash_once KILL 9
left=$(pgrep -f -- "swarm-(agent|world) .*--domain $domain( |\$)" || true)
[[ -z $left ]] || fail "processes left behind: $(ps -o pid=,args= -p $left | tr '\n' ';')"
echo PASS
