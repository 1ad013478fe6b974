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

python3 - "$json" "$out" "$command_line" "$cpu_model" "$machine_nproc" "$machine_date" "$machine_kernel" \
  "$load_before" "$load_after" "$revision" <<'PY'
import json
import sys

json_path, out_path, command, cpu, nproc, date, kernel, load_before, load_after, revision = sys.argv[1:11]
with open(json_path) as f:
    data = json.load(f)

# Targets of the issue: one agent step on 50x50 with T = 3, and a whole Scenario 1 mission.
TARGETS = {
    "BM_AgentStep/cells:50/T:3": (100.0, "us"),
    "BM_Scenario1Mission/iterations:3": (1000.0, "ms"),
}
TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
SKIP = {"name", "run_name", "run_type", "family_index", "per_family_instance_index", "repetitions",
        "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit",
        "aggregate_name", "aggregate_unit", "error_occurred", "error_message"}

rows = {}
order = []
for b in data.get("benchmarks", []):
    name = b.get("run_name", b["name"])
    if name not in rows:
        rows[name] = {"runs": []}
        order.append(name)
    if b.get("run_type") == "aggregate":
        rows[name][b.get("aggregate_name")] = b
    else:
        rows[name]["runs"].append(b)


def fmt_time(value, unit):
    if value >= 100:
        text = f"{value:.0f}"
    elif value >= 10:
        text = f"{value:.1f}"
    else:
        text = f"{value:.2f}"
    return f"{text} {unit}"


def fmt_counter(key, value):
    if key == "items_per_second":
        return f"cells/s={value / 1e6:.0f}M"
    if float(value).is_integer():
        return f"{key}={int(value)}"
    return f"{key}={value:.3g}"


lines = []
lines.append("| Benchmark | Time (median) | Time (min) | CV | CPU (median) | Iterations | Counters | Target | Ratio |")
lines.append("|---|---:|---:|---:|---:|---:|---|---:|---:|")
for name in order:
    r = rows[name]
    runs = r["runs"]
    main = r.get("median") or (runs[0] if runs else None)
    if main is None:
        continue
    unit = main.get("time_unit", "ns")
    real, cpu_t = main["real_time"], main["cpu_time"]
    best = min((x["real_time"] for x in runs), default=real)
    iterations = runs[0]["iterations"] if runs else main.get("iterations", "")
    cv = r.get("cv")
    cv_text = f"{100 * cv['real_time']:.0f}%" if cv else "-"
    counters = ", ".join(fmt_counter(k, v) for k, v in main.items()
                         if k not in SKIP and isinstance(v, (int, float)) and not isinstance(v, bool))
    target, ratio = "", ""
    if name in TARGETS:
        t_value, t_unit = TARGETS[name]
        target = f"< {t_value:g} {t_unit}"
        ratio = f"{real * TO_NS[unit] / (t_value * TO_NS[t_unit]):.2f}"
    display = name.replace("/manual_time", "")
    lines.append(f"| `{display}` | {fmt_time(real, unit)} | {fmt_time(best, unit)} | {cv_text} | "
                 f"{fmt_time(cpu_t, unit)} | {iterations} | {counters} | {target} | {ratio} |")

ctx = data.get("context", {})
caches = ", ".join(f"L{c['level']} {c['type'][0].lower()} {c['size'] // 1024} KiB"
                   for c in ctx.get("caches", []))
reps = next((b.get("repetitions") for b in data.get("benchmarks", []) if "repetitions" in b), 1)

md = []
md.append(f"- Machine: {cpu or 'unknown CPU'}, nproc = {nproc}, {ctx.get('mhz_per_cpu', '?')} MHz"
          + (f", caches: {caches}" if caches else ""))
md.append(f"- Kernel: {kernel}; load average (1/5/15 min) before {load_before}, after {load_after}")
md.append(f"- Date: {date}; source revision {revision} (-dirty: uncommitted changes in the tree)")
version = ctx.get("library_version") or ""
md.append(f"- Google Benchmark {version + ' ' if version else ''}(library build type: "
          f"{ctx.get('library_build_type', '?')}); {reps} repetitions; Time = wall time per iteration "
          "(manual_time benchmarks time only the measured call), CV = standard deviation / mean of "
          "the wall time over the repetitions, CPU = process CPU time per iteration (includes the "
          "untimed setup of manual_time benchmarks)")
md.append(f"- Command: `{command}`")
md.append("- Ratio = median wall time / target (< 1 meets the target)")
md.append("")
md.extend(lines)
with open(out_path, "w") as f:
    f.write("\n".join(md) + "\n")
print(f"run_bench.sh: wrote {out_path} and {json_path}", file=sys.stderr)
PY
