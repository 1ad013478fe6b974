#!/usr/bin/env bash
# Benchmark of the distributed system on this machine, in one run (docs/PERFORMANCE.md):
#   * steps/s of the lock-step DDS system (launch/run_mission.sh) and of swarm-sim for
#     N = 4, 8, 16 agents on 50 x 50 and 100 x 100 cells (Scenario 1 with
#     team.placement=random, time.max_steps=STEPS, stop_uncertainty 1e-9 so no run ends
#     early), with the world's per-phase timing;
#   * CDR payload bytes per step (world -> agents, agents -> world; from the world's
#     summary.json, computed from the serialized sizes of the samples it wrote/accepted);
#   * peak resident memory of agent 1 (peak_rss_kb of its agent-1.stats.json);
#   * the world's time per phase (summary.json "process" phase_ms_per_step.*);
#   * DDS round-trip time between two processes (swarm-ddsping, swarm step QoS,
#     RELIABLE) with 10 KB and 160 KB samples: median and p99.
#
#   bench_dds.sh OUT.md [STEPS=1000] (env: SWARM_BIN_DIR = build dir, default build/;
#                                     BENCH_DOMAIN, default 160)
set -u
(($# >= 1)) || { echo "usage: $0 OUT.md [STEPS]" >&2; exit 2; }
out=$1
steps=${2:-1000}  # long enough that start-up (first samples, page faults) is noise
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=${SWARM_BIN_DIR:-$root/build}
bin=$(cd "$bin" && pwd)
export SWARM_BIN_DIR=$bin
export SWARM_QOS_FILE=${SWARM_QOS_FILE:-$root/common/dds/swarm_qos.xml}
domain=${BENCH_DOMAIN:-160}
scenario=$root/launch/scenarios/scenario1.yaml
work=$(mktemp -d /tmp/bench_dds.XXXXXX)
ping_bin=$bin/tests/integration/swarm-ddsping
[[ -x $ping_bin && -x $bin/world/swarm-world && -x $bin/world/swarm-sim ]] ||
  { echo "bench_dds: build first (swarm-world, swarm-sim, swarm-ddsping in $bin)" >&2; exit 2; }
pong=""
trap '[[ -n $pong ]] && kill "$pong" 2>/dev/null; wait 2>/dev/null' EXIT

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
start=$(date -u +%Y-%m-%dT%H:%M:%SZ)
rows=()
for grid in 50 100; do
  for n in 4 8 16; do
    sets=(--set team.placement=random --set "team.size=$n" --set "time.max_steps=$steps"
          --set mission.stop_uncertainty=1e-9 --set "grid.cells_x=$grid" --set "grid.cells_y=$grid")
    run=$work/dds-$grid-$n
    "$root/launch/run_mission.sh" "$scenario" --domain "$domain" --out "$run" --quiet "${sets[@]}" >/dev/null 2>&1
    rc=$?
    "$bin/world/swarm-sim" "$scenario" --out "$work/sim-$grid-$n" --quiet "${sets[@]}" >/dev/null 2>&1
    row=$(/usr/bin/python3 "$root/launch/tools/bench_report.py" dds-row "$run" "$work/sim-$grid-$n" "$grid" "$n" "$rc")
    echo "$row"
    rows+=("$row")
  done
done

"$ping_bin" --domain "$domain" --pong --timeout 300 >/dev/null 2>&1 &
pong=$!
sleep 0.5
ping_rows=()
for bytes in 10240 163840; do
  count=2000
  ((bytes > 100000)) && count=500
  line=$("$ping_bin" --domain "$domain" --ping --bytes "$bytes" --count "$count" 2>&1 | tail -n 1)
  echo "$line"
  ping_rows+=("$(echo "$line" | awk '{printf "| %d KB | %d | %s | %s | %s |", $2/1024, $4, $6, $8, $10}')")
done
kill "$pong" 2>/dev/null
wait "$pong" 2>/dev/null
pong=""
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

{
  echo "Run $start on $(hostname): nproc $(nproc), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'),"
  echo "load average (1, 5, 15 min) before $load_before, after $load_after. Command:"
  echo "\`tests/integration/bench_dds.sh OUT.md $steps\` (SWARM_BIN_DIR=$bin, Release)."
  echo
  echo "| grid | N | DDS steps/s | swarm-sim steps/s | DDS / sim | payload to agents KB/step | payload from agents KB/step | agent 1 VmHWM MB | world ms/step: readings, wait shares, relay, inboxes, wait acts, finish | DDS == sim |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  echo
  echo "DDS round trip (swarm-ddsping, swarm_step_writer/reader QoS, two processes):"
  echo
  echo "| sample | round trips | median us | p99 us | mean us |"
  echo "|---|---|---|---|---|"
  printf '%s\n' "${ping_rows[@]}"
} >"$out"
rm -rf "$work"
echo "written $out"
