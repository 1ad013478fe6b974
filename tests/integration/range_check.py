#!/usr/bin/env python3
"""Checks a run folder of a range-limited mission (comm.range_m = R, connectivity.mode
none, comm.loss_prob 0) against the radio model, from the files alone:

  * at every step, messages_sent == N (N - 1) for the N active agents (every active agent
    shares, the world offers each share to every other active agent), and
    messages_dropped == the number of ordered pairs (i, j), i != j, whose cell centres
    (trajectories.csv x_m, y_m) are farther apart than R;
  * the deviation (35) tends to grow after the link count decreased and to shrink after
    it increased. Statistic: for each step k where metrics.csv links[k] != links[k-1],
    delta_k = deviation[k + W - 1] - deviation[k - 1] (change over the W steps from the
    change on, W = 5); the mean of delta_k over the decreases must be > 0 and over the
    increases < 0.

  range_check.py RUN_DIR R [W]
"""
import csv
import math
import sys
from collections import defaultdict

run, R = sys.argv[1], float(sys.argv[2])
W = int(sys.argv[3]) if len(sys.argv) > 3 else 5
pos = defaultdict(list)
with open(f"{run}/trajectories.csv") as f:
    for row in csv.DictReader(f):
        pos[int(row["step"])].append((float(row["x_m"]), float(row["y_m"])))
metrics = list(csv.DictReader(open(f"{run}/metrics.csv")))
errors = 0
for m in metrics:
    k = int(m["step"])
    p = pos[k]
    n = len(p)
    far = sum(1 for i in range(n) for j in range(n) if i != j and math.dist(p[i], p[j]) > R)
    if int(m["active_agents"]) != n or int(m["messages_sent"]) != n * (n - 1) or int(m["messages_dropped"]) != far:
        errors += 1
        if errors <= 5:
            print(f"step {k}: active {m['active_agents']} (trajectory rows {n}), sent {m['messages_sent']} "
                  f"(expected {n * (n - 1)}), dropped {m['messages_dropped']} (expected {far})")
print(f"{len(metrics)} steps checked, {errors} mismatches; "
      f"{sum(int(m['messages_dropped']) for m in metrics)} messages dropped in total")

links = [int(m["links"]) for m in metrics]
dev = [float(m["deviation"]) for m in metrics]
up, down = [], []
for k in range(1, len(metrics) - W + 1):
    if links[k] == links[k - 1]:
        continue
    delta = dev[k + W - 1] - dev[k - 1]
    (down if links[k] < links[k - 1] else up).append(delta)
mean = lambda v: sum(v) / len(v) if v else float("nan")
print(f"link-count decreases: {len(down)}, mean deviation change over {W} steps {mean(down):+.3e}")
print(f"link-count increases: {len(up)}, mean deviation change over {W} steps {mean(up):+.3e}")
ok = errors == 0
if not down or not up:
    print("FAIL: no link change in the run (choose a smaller range or more steps)")
    ok = False
elif not (mean(down) > 0 and mean(up) < 0):
    print("FAIL: deviation does not grow after link losses / shrink after link gains")
    ok = False
sys.exit(0 if ok else 1)
