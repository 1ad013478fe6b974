#!/usr/bin/env bash
# Runs swarm_bench and writes a markdown table of the results, with the machine they
# came from, for docs/PERFORMANCE.md.
#
# Usage: tests/bench/run_bench.sh OUTPUT.md [swarm_bench flags...]
#   OUTPUT.md        markdown written here; the raw Google Benchmark JSON goes next to
#                    it as OUTPUT.json
#   swarm_bench flags are passed through after the defaults below and override them,
#                    e.g. --benchmark_filter=AgentStep --benchmark_repetitions=1
# Environment:
#   SWARM_BENCH      the swarm_bench binary (default: build-bench/tests/bench/swarm_bench,
#                    then build/tests/bench/swarm_bench, under the source tree)
#
# Defaults: 5 repetitions of every benchmark (the console shows only the aggregates, the
# JSON has every repetition); the table shows the median, the minimum and the
# coefficient of variation of the wall time over the repetitions.
set -euo pipefail

if [[ $# -lt 1 || "$1" == -* ]]; then
  sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
out=$1
shift

src_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=${SWARM_BENCH:-}
if [[ -z "$bin" ]]; then
  for candidate in "$src_dir/build-bench/tests/bench/swarm_bench" "$src_dir/build/tests/bench/swarm_bench"; do
    if [[ -x "$candidate" ]]; then bin=$candidate; break; fi
  done
fi
if [[ -z "$bin" || ! -x "$bin" ]]; then
  echo "run_bench.sh: swarm_bench not found; build it (ninja swarm_bench) or set SWARM_BENCH" >&2
  exit 2
fi

json="${out%.md}.json"
[[ "$json" == "$out" ]] && json="$out.json"
mkdir -p "$(dirname "$out")"

args=(--benchmark_repetitions=5 --benchmark_display_aggregates_only=true
      --benchmark_out="$json" --benchmark_out_format=json "$@")
command_line="$bin ${args[*]}"

cpu_model=$(grep -m1 '^model name' /proc/cpuinfo | sed 's/^model name[[:space:]]*:[[:space:]]*//' || true)
machine_nproc=$(nproc)
machine_date=$(date -u '+%Y-%m-%d %H:%M:%S UTC')
machine_kernel=$(uname -sr)
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
revision=$(git -C "$src_dir" describe --always --dirty 2>/dev/null || echo unknown)

echo "run_bench.sh: $command_line" >&2
"$bin" "${args[@]}" >&2
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

/usr/bin/python3 "$src_dir/launch/tools/bench_report.py" engine "$json" "$out" "$command_line" "$cpu_model" \
  "$machine_nproc" "$machine_date" "$machine_kernel" "$load_before" "$load_after" "$revision"
