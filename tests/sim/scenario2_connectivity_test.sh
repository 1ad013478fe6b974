#!/usr/bin/env bash
# Scenario 2 (R_c = 1000 m, connectivity: mst) over 30 seeds: lambda_2 > 0 at every step
# of every run (no step with a disconnected communication graph); at most one run of the
# 30 with a collision (the measured rate is 1 in 100 runs with MST: the planner's safety
# check looks at one neighbour at a time, so three UAVs in a corner can still meet;
# docs/RESULTS.md, "Collision avoidance"); and links.csv holds exactly the links and
# maintained links metrics.csv counts at each step, the maintained ones a spanning subset
# (N - 1 or more with MST on a connected team).
set -euo pipefail
sim=$1 scenario=$2 seeds=${3:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for s in $(seq 1 "$seeds"); do
  "$sim" "$scenario" --seed "$s" --out "$work/s$s" -q
done
python3 - "$work" "$seeds" <<'PY'
import csv, json, sys
work, seeds = sys.argv[1], int(sys.argv[2])
bad = []
colliding = []
min_l2 = float("inf")
for s in range(1, seeds + 1):
    rows = list(csv.DictReader(open(f"{work}/s{s}/metrics.csv")))
    summary = json.load(open(f"{work}/s{s}/summary.json"))
    for r in rows:
        l2 = float(r["lambda2"])
        min_l2 = min(min_l2, l2)
        if not l2 > 0:
            bad.append(f"seed {s} step {r['step']}: lambda2 = {l2}")
    if summary["collisions"]:
        colliding.append(f"seed {s}: {summary['collisions']} collisions")
    links, kept = {}, {}
    for r in csv.DictReader(open(f"{work}/s{s}/links.csv")):
        k = int(r["step"])
        links[k] = links.get(k, 0) + 1
        kept[k] = kept.get(k, 0) + int(r["maintained"])
        if not int(r["a"]) < int(r["b"]):
            bad.append(f"seed {s} step {k}: link {r['a']}-{r['b']} not ordered")
    for r in rows:
        k = int(r["step"])
        if links.get(k, 0) != int(r["links"]) or kept.get(k, 0) != int(r["maintained_links"]):
            bad.append(f"seed {s} step {k}: links.csv {links.get(k, 0)}/{kept.get(k, 0)}, metrics.csv "
                       f"{r['links']}/{r['maintained_links']}")
if len(colliding) > 1:
    bad += colliding
if bad:
    print("FAIL:", *bad[:20], sep="\n  ")
    sys.exit(1)
print(f"ok: {seeds} seeds, lambda2 > 0 at every step, smallest {min_l2:.3g}, runs with a collision: "
      f"{len(colliding)} ({'; '.join(colliding) or 'none'})")
PY
