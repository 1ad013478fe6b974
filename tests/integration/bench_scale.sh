#!/usr/bin/env bash
# Scale benchmark (docs/PERFORMANCE.md "Scale"), before and after builds alternated in one
# run so the ratios share the machine's load: Scenario 1, team.placement=random,
# stop_uncertainty 1e-9 (no early end), lock-step, for the cases
#   50x50 N=4 (1000 steps), 100x100 N=16 (300), 50x50 N=32 (200), 50x50 N=64 (200)
# and, after build only, 50x50 N=128 (200), each with every encoding of BENCH_ENCODINGS.
# Per run, from the world's summary.json and agent-1.stats.json: status, steps, steps/s,
# CDR payload world -> agents per step, handshake_s (all agents READY), agent 1 peak RSS,
# the load average (1 min) when the run ended.
# Then REPEAT more N=64 missions of the after build (first encoding), each checked for a
# complete run folder. OUT.md starts with the command, the load and every override used.
#
#   bench_scale.sh OUT.md [BEFORE_BIN_DIR] [REPEAT=0]
#   (env: SWARM_BIN_DIR = after build, default build/; BENCH_DOMAIN, default 137;
#    BENCH_CASES = "grid:n:steps[:discovery] ..." to run other cases (discovery: simple,
#    peers or server for run_mission.sh --discovery; default its own choice); BENCH_ENCODINGS = comm.encoding.kind
#    values, default "float32" (observations adds maps.fusion=evidence); BENCH_SET = more
#    KEY=VALUE overrides for every run, e.g. "recording.enabled=false")
set -u
(($# >= 1)) || { echo "usage: $0 OUT.md [BEFORE_BIN_DIR] [REPEAT]" >&2; exit 2; }
out=$1 before=${2:-} repeat=${3:-0}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
after=$(cd "${SWARM_BIN_DIR:-$root/build}" && pwd)
export SWARM_QOS_FILE=${SWARM_QOS_FILE:-$root/common/dds/swarm_qos.xml}
domain=${BENCH_DOMAIN:-137}
scenario=$root/launch/scenarios/scenario1.yaml
work=$(mktemp -d /tmp/bench_scale.XXXXXX)
cases=${BENCH_CASES:-"50:4:1000 100:16:300 50:32:200 50:64:200 50:128:200"}
encodings=${BENCH_ENCODINGS:-float32}
common_sets=(team.placement=random mission.stop_uncertainty=1e-9)
for kv in ${BENCH_SET:-}; do common_sets+=("$kv"); done

row() {  # LABEL BIN GRID N STEPS ENCODING [DISCOVERY]
  local label=$1 bin=$2 grid=$3 n=$4 steps=$5 enc=$6 disc=${7:-} run=$work/$1-$3-$4-$6-$RANDOM rc kv
  local sets=("${common_sets[@]}" "team.size=$n" "time.max_steps=$steps" "grid.cells_x=$grid" "grid.cells_y=$grid"
              "comm.encoding.kind=$enc")
  [[ $enc == observations ]] && sets+=(maps.fusion=evidence)
  local args=()
  for kv in "${sets[@]}"; do args+=(--set "$kv"); done
  [[ -n $disc ]] && args+=(--discovery "$disc")
  SWARM_BIN_DIR=$bin "$root/launch/run_mission.sh" "$scenario" --domain "$domain" --out "$run" --quiet "${args[@]}" \
    >/dev/null 2>&1
  rc=$?
  /usr/bin/python3 - "$run" "$label" "$grid" "$n" "$steps" "$rc" "$enc" "${disc:-default}" "$(cut -d' ' -f1 /proc/loadavg)" <<'PY'
import json, os, sys
run, label, grid, n, steps, rc, enc, disc, load = sys.argv[1:]
try:
    s = json.load(open(f"{run}/summary.json"))
except (OSError, ValueError):
    print(f"| {grid}x{grid} | {n} | {enc} | {disc} | {label} | no summary (exit {rc}) | | | | | | {load} |")
    sys.exit()
p = s.get("process", {})
a1 = {}
if os.path.exists(f"{run}/agent-1.stats.json"):
    a1 = json.load(open(f"{run}/agent-1.stats.json"))
fmt = lambda v, f: "-" if v is None else format(v, f)
print(f"| {grid}x{grid} | {n} | {enc} | {disc} | {label} | {s['status']} (exit {rc}) | {s['steps']} | {fmt(p.get('steps_per_s'), '.1f')} "
      f"| {fmt(p.get('payload_bytes_to_agents_per_step', 0) / 1024, '.0f')} | {fmt(p.get('handshake_s'), '.2f')} "
      f"| {fmt(a1.get('peak_rss_kb', 0) / 1024, '.1f')} | {load} |")
PY
  # Keep only the folders of failed runs (for a look), the rest is large.
  [[ $rc == 0 || $rc == 3 ]] && rm -rf "$run"
}

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
start=$(date -u +%Y-%m-%dT%H:%M:%SZ)
rows=()
for c in $cases; do
  IFS=: read -r grid n steps disc <<<"$c"
  for enc in $encodings; do
    if [[ -n $before ]] && ((n <= 64)); then
      r=$(row before "$before" "$grid" "$n" "$steps" "$enc" "$disc"); echo "$r"; rows+=("$r")
    fi
    r=$(row after "$after" "$grid" "$n" "$steps" "$enc" "$disc"); echo "$r"; rows+=("$r")
  done
done
complete=0
for ((i = 1; i <= repeat; i++)); do
  r=$(row "repeat-$i" "$after" 50 64 200 "${encodings%% *}"); echo "$r"; rows+=("$r")
  [[ $r == *"| step_limit (exit 3) | 200 |"* ]] && ((complete++))
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
{
  echo "Run $start on $(hostname): nproc $(nproc), load average (1, 5, 15 min) before $load_before, after"
  echo "$load_after. Command: \`BENCH_CASES='$cases' BENCH_ENCODINGS='$encodings' BENCH_SET='${BENCH_SET:-}'"
  echo "tests/integration/bench_scale.sh OUT.md ${before:-} $repeat\` (after: $after)."
  echo "Scenario $scenario with, for every run: ${common_sets[*]}, and per row team.size, time.max_steps,"
  echo "grid.cells_x/y, comm.encoding.kind (observations: also maps.fusion=evidence)."
  echo
  echo "| grid | N | encoding | discovery | build | status | steps | steps/s | world -> agents KB/step | all READY after s | agent 1 VmHWM MB | load (1 min, at the end) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  ((repeat)) && { echo; echo "N = 64 repeated: $complete of $repeat complete run folders (status step_limit, 200 steps)."; }
} >"$out"
echo "written $out (failed runs kept in $work)"
