#!/usr/bin/env bash
# Benchmark of the step protocol over DDS, in one run (docs/PERFORMANCE.md):
#   * before/after: steps/s of two builds (e.g. before and after a change), alternating,
#     for N = 4 and 16 on 50 x 50 cells (Scenario 1, random placement, STEPS steps);
#   * isolation: one mission alone, then two missions at once on one domain (each with
#     its own world id), then one alone again; the pair's summed steps/s over the mean of
#     the two alone.
# Every figure is read from the run folders' summary.json ("process" steps_per_s).
#
#   bench_protocol.sh OUT.md STEPS BEFORE_ROOT BEFORE_BIN AFTER_ROOT AFTER_BIN
#   (ROOT: a source tree, for its launch/run_mission.sh; BIN: its build directory;
#    env ROUNDS: alternations per N, default 3; BENCH_DOMAIN, default 161)
set -u
(($# == 6)) || { echo "usage: $0 OUT.md STEPS BEFORE_ROOT BEFORE_BIN AFTER_ROOT AFTER_BIN" >&2; exit 2; }
out=$1 steps=$2
declare -A root=([before]=$3 [after]=$5) bin=([before]=$4 [after]=$6)
domain=${BENCH_DOMAIN:-161}
rounds=${ROUNDS:-3}
work=$(mktemp -d /tmp/bench_protocol.XXXXXX)
trap 'rm -rf "$work"' EXIT
sps() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["process"]["steps_per_s"])' "$1/summary.json"; }
mission() {  # which n out
  local which=$1 n=$2
  SWARM_BIN_DIR=${bin[$which]} SWARM_QOS_FILE=${root[$which]}/common/dds/swarm_qos.xml \
    "${root[$which]}/launch/run_mission.sh" "${root[$which]}/launch/scenarios/scenario1.yaml" --domain "$domain" \
    --out "$3" --quiet --set team.placement=random --set "team.size=$n" --set "time.max_steps=$steps" \
    --set mission.stop_uncertainty=1e-9 >/dev/null 2>&1
}
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
rows=()
for n in 4 16; do
  for round in $(seq 1 "$rounds"); do
    for which in before after; do
      mission "$which" "$n" "$work/$which-$n-$round"
      echo "N=$n round $round $which: $(sps "$work/$which-$n-$round") steps/s"
    done
  done
  rows+=("$(python3 - "$work" "$n" "$rounds" <<'PY'
import json, sys
w, n, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
v = {k: [json.load(open(f"{w}/{k}-{n}-{r}/summary.json"))["process"]["steps_per_s"] for r in range(1, rounds + 1)]
     for k in ("before", "after")}
print(f"| {n} | {', '.join(f'{x:.0f}' for x in v['before'])} | {', '.join(f'{x:.0f}' for x in v['after'])} | "
      f"{sum(v['after']) / sum(v['before']):.2f} |")
PY
)")
done
mission after 4 "$work/alone1"
mission after 4 "$work/pairA" &
a=$!
mission after 4 "$work/pairB" &
b=$!
wait "$a" "$b"
mission after 4 "$work/alone2"
iso=$(python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
s = {k: json.load(open(f"{w}/{k}/summary.json"))["process"]["steps_per_s"] for k in ("alone1", "pairA", "pairB", "alone2")}
alone = (s["alone1"] + s["alone2"]) / 2
pair = s["pairA"] + s["pairB"]
rej = sum(sum(json.load(open(f"{w}/{k}/summary.json"))["rejections"].values()) for k in ("pairA", "pairB"))
print(f"| {s['alone1']:.0f}, {s['alone2']:.0f} | {s['pairA']:.0f} + {s['pairB']:.0f} = {pair:.0f} | {pair / alone:.2f} | {rej} |")
PY
)
echo "isolation: $iso"
{
  echo "Run $(date -u +%Y-%m-%dT%H:%M:%SZ) on $(hostname): nproc $(nproc), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'),"
  echo "load average before $load_before, after $(cut -d' ' -f1-3 /proc/loadavg). $steps steps per mission, 50 x 50 cells."
  echo
  echo "| N | before steps/s (each run) | after steps/s (each run) | after / before (sums) |"
  echo "|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  echo
  echo "| one mission alone, steps/s (before, after the pair) | two at once on one domain | pair / alone | rejections in the pair |"
  echo "|---|---|---|---|"
  echo "$iso"
} >"$out"
echo "written $out"
