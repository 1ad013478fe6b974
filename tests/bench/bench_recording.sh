#!/usr/bin/env bash
# The cost of recording (issue 11, docs/RECORDING.md): Scenario 1 embedded with
# recording.mcap (maps every step) and without, alternated A/B in one run so the
# neighbours' load hits both alike; wall time from summary.json (the mission loop,
# file writes included) and the file size. Acceptance: ratio < 2, file < 30 MB.
#
#   tests/bench/bench_recording.sh OUT.md [ROUNDS]   (OUT.json next to it; ROUNDS default 3)
# Environment: SWARM_BIN_DIR (default build/), SWARM_SCENARIO (default scenario1).
set -euo pipefail
(($# >= 1)) || { sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
out=$1 rounds=${2:-3}
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=${SWARM_BIN_DIR:-$src/build}
sim=$bin/world/swarm-sim
scenario=${SWARM_SCENARIO:-$src/launch/scenarios/scenario1.yaml}
work=$(mktemp -d /tmp/swarm-bench-recording.XXXXXX)
trap 'rm -rf "$work"' EXIT
json="${out%.md}.json"
mkdir -p "$(dirname "$out")"
rows=()
for ((r = 1; r <= rounds; ++r)); do
  for mode in off on; do
    dir=$work/$mode-$r
    sets=()
    [[ $mode == off ]] && sets=(--set recording.enabled=false)
    # CPU seconds (user + sys) of the process besides the wall time: on a loaded machine
    # the wall time measures the neighbours as much as the run.
    cpu=$(python3 -c '
import resource, subprocess, sys
rc = subprocess.call(sys.argv[1:])
if rc not in (0, 3): sys.exit(rc)
u = resource.getrusage(resource.RUSAGE_CHILDREN)
print(u.ru_utime + u.ru_stime)' "$sim" "$scenario" --out "$dir" -q "${sets[@]}")
    wall=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["process"]["wall_time_s"])' "$dir/summary.json")
    bytes=0
    [[ -f $dir/recording.mcap ]] && bytes=$(stat -c %s "$dir/recording.mcap")
    steps=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["steps"])' "$dir/summary.json")
    rows+=("$r $mode $wall $bytes $steps $cpu")
    echo "   round $r recording $mode: $wall s wall, $cpu s CPU, $bytes bytes" >&2
    rm -rf "$dir"
  done
done
printf '%s\n' "${rows[@]}" >"$work/rows.txt"
python3 - "$out" "$json" "$scenario" "$work/rows.txt" <<'PY'
import json, os, platform, statistics, sys
out, js, scenario, rows_file = sys.argv[1:5]
rows = [l.split() for l in open(rows_file).read().split("\n") if l.strip()]
runs = [{"round": int(r), "recording": m == "on", "wall_s": float(w), "bytes": int(b), "steps": int(s), "cpu_s": float(c)}
        for r, m, w, b, s, c in rows]
on = [x["wall_s"] for x in runs if x["recording"]]
off = [x["wall_s"] for x in runs if not x["recording"]]
pairs = list(zip([x for x in runs if x["recording"]], [x for x in runs if not x["recording"]]))
ratios = [a["wall_s"] / b["wall_s"] for a, b in pairs]
cpu_ratios = [a["cpu_s"] / b["cpu_s"] for a, b in pairs]
size = max(x["bytes"] for x in runs if x["recording"])
res = {"scenario": os.path.basename(scenario), "steps": runs[0]["steps"], "rounds": len(on), "runs": runs,
       "median_wall_on_s": statistics.median(on), "median_wall_off_s": statistics.median(off),
       "ratio_median": statistics.median(ratios), "ratio_max": max(ratios), "file_bytes": size,
       "median_cpu_on_s": statistics.median(x["cpu_s"] for x in runs if x["recording"]),
       "median_cpu_off_s": statistics.median(x["cpu_s"] for x in runs if not x["recording"]),
       "cpu_ratio_median": statistics.median(cpu_ratios), "cpu_ratio_max": max(cpu_ratios),
       "host": platform.node(), "cpus": os.cpu_count(), "load_avg": os.getloadavg()[0],
       "pass": statistics.median(ratios) < 2 and size < 30e6}
json.dump(res, open(js, "w"), indent=1)
with open(out, "w") as f:
    f.write(f"# Recording cost: {res['scenario']} embedded, {res['steps']} steps, maps every step\n\n")
    f.write("| | wall (median) | CPU user+sys (median) | file |\n|---|---|---|---|\n")
    f.write(f"| recording off | {res['median_wall_off_s']:.2f} s | {res['median_cpu_off_s']:.2f} s | - |\n")
    f.write(f"| recording on | {res['median_wall_on_s']:.2f} s | {res['median_cpu_on_s']:.2f} s | {size / 1e6:.1f} MB |\n\n")
    f.write(f"Ratio on/off per round (A/B alternated): wall median {res['ratio_median']:.2f} (max {res['ratio_max']:.2f}), "
            f"CPU median {res['cpu_ratio_median']:.2f} (max {res['cpu_ratio_max']:.2f}) over {res['rounds']} rounds; "
            f"host {res['host']}, {res['cpus']} CPUs, load average {res['load_avg']:.1f}.\n")
print(open(out).read())
sys.exit(0 if res["pass"] else 1)
PY
