#!/usr/bin/env bash
# reproduce.sh: the whole Section 5 reproduction, one experiment after the other.
#   reproduce.sh [OUT] [RUNS] [JOBS] [EXPERIMENT...]
# OUT (default runs/repro), RUNS per group (default 100), JOBS (default 2); experiments
# default to every launch/experiments/s[0-9]*.yaml (the Section 5 studies and ours, s61_...); NAME:R gives one experiment R runs per group
# instead of RUNS. Binaries: $SWARM_BIN_DIR (default build/).
# Writes OUT/<experiment>/ (see experiment.py) and OUT/reproduction.json (revision,
# machine, wall time of each experiment and the total). Interrupted? Run it again: the
# finished runs are kept. Then: launch/tools/results.py --collect OUT
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out=${1:-$root/runs/repro}
runs=${2:-100}
jobs=${3:-2}
shift $(( $# < 3 ? $# : 3 ))
exps=("$@")
if ((${#exps[@]} == 0)); then
  for f in "$root"/launch/experiments/s[0-9]*.yaml; do exps+=("$(basename "$f" .yaml)"); done
fi
mkdir -p "$out"
bin=${SWARM_BIN_DIR:-$root/build}
rev=${SWARM_REVISION:-$(git -C "$root" rev-parse HEAD 2>/dev/null || echo unknown)}
load0=$(cut -d' ' -f1-3 /proc/loadavg)
t0=$(date +%s.%N)
times=()
rs=()
for spec in "${exps[@]}"; do
  e=${spec%%:*}
  r=$runs
  [[ $spec == *:* ]] && r=${spec#*:}
  s=$(date +%s.%N)
  SWARM_BIN_DIR=$bin /usr/bin/python3 "$root/launch/tools/experiment.py" "$root/launch/experiments/$e.yaml" \
    --runs "$r" --jobs "$jobs" --out "$out/$e" > "$out/$e.table"
  times+=("\"$e\": $(printf '%.1f' "$(echo "$(date +%s.%N) - $s" | bc)")")
  rs+=("\"$e\": $r")
done
total=$(printf '%.1f' "$(echo "$(date +%s.%N) - $t0" | bc)")
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')
IFS=,
cat > "$out/reproduction.json" <<JSON
{
 "revision": "$rev",
 "runs": {${rs[*]}},
 "jobs": $jobs,
 "wall_time_s": {${times[*]}},
 "total_wall_time_s": $total,
 "loadavg_start": "$load0",
 "loadavg_end": "$(cut -d' ' -f1-3 /proc/loadavg)",
 "machine": {"nproc": $(nproc), "cpu_model": "$cpu", "platform": "$(uname -srm)"}
}
JSON
echo "reproduce: done in ${total} s; now: launch/tools/results.py --collect $out" >&2
