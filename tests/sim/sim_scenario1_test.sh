#!/usr/bin/env bash
# Scenario 1 in the embedded engine: the mission completes, all three targets are
# confirmed, no collision, every pose inside the region, and the same seed gives
# byte-identical output files twice.
set -euo pipefail
sim=$1 scenario=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$sim" "$scenario" --out "$work/a" -q
"$sim" "$scenario" --out "$work/b" -q

for f in trajectories.csv metrics.csv events.csv config.yaml; do
  cmp "$work/a/$f" "$work/b/$f" || { echo "FAIL: $f differs between two runs of the same seed"; exit 1; }
done

python3 - "$work/a" <<'PY'
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
errors = []
if s["status"] != "complete": errors.append(f"status {s['status']}")
if not s["all_targets_confirmed"]: errors.append("not all targets confirmed: " + str(s["targets"]))
if s["collisions"] != 0: errors.append(f"{s['collisions']} collisions")
if s["min_distance_m"] < 40: errors.append(f"min distance {s['min_distance_m']} < one cell")
rows = list(csv.DictReader(open(d + "/trajectories.csv")))
if not rows: errors.append("no trajectory rows")
for r in rows:
    m, n = int(r["m"]), int(r["n"])
    if not (1 <= m <= 50 and 1 <= n <= 50): errors.append(f"pose outside the region: {r}")
steps = {int(r["step"]) for r in rows}
if len(rows) != 4 * len(steps): errors.append("missing trajectory rows")
if errors:
    print("FAIL:", *errors, sep="\n  ")
    sys.exit(1)
print(f"ok: complete at {s['mission_time_s']} s, targets confirmed at",
      [t["confirmed_s"] for t in s["targets"]], f"min distance {s['min_distance_m']} m")
PY
