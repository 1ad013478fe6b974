#!/usr/bin/env python3
"""Runs scenarios over many seeds with swarm-sim and prints a Markdown table of mean,
standard deviation and 95% confidence interval per scenario.

    seed_study.py --sim build/world/swarm-sim --seeds 30 --out DIR A.yaml B.yaml ...

Metrics per run: mission time (33) <= threshold, time the last target was confirmed
(runs where a target stays unconfirmed count the mission end, a lower bound, and are
counted), time for the global average uncertainty to reach 0.5 / 0.1, its area under
the curve over the first 60 s, collisions, minimum lambda_2, steps disconnected.
"""
import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor


def run_one(sim, scenario, seed, out):
    os.makedirs(out, exist_ok=True)
    if not os.path.exists(os.path.join(out, "summary.json")) or \
            json.load(open(os.path.join(out, "summary.json")))["status"] == "running":
        subprocess.run([sim, scenario, "--seed", str(seed), "--out", out, "-q"], check=False,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    s = json.load(open(os.path.join(out, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(out, "metrics.csv"))))
    eta = [float(r["avg_uncertainty"]) for r in rows]
    dt = float(rows[1]["t_s"]) - float(rows[0]["t_s"]) if len(rows) > 1 else 0.1

    def first_below(x):
        for i, e in enumerate(eta):
            if e <= x:
                return i * dt
        return math.nan

    conf = [t["confirmed_s"] for t in s["targets"]]
    unconfirmed = sum(c is None for c in conf)
    last = max((c if c is not None else s["mission_time_s"]) for c in conf) if conf else 0.0
    steps60 = int(round(60 / dt))
    return {
        "mission_time_s": s["mission_time_s"],
        "last_confirmation_s": last,
        "unconfirmed_targets": unconfirmed,
        "t_eta_0.5_s": first_below(0.5),
        "t_eta_0.1_s": first_below(0.1),
        "eta_auc_60s": sum(eta[:steps60]) * dt,
        "collisions": s["collisions"],
        "min_lambda2": s["min_lambda2"] if s["min_lambda2"] is not None else 0.0,
        "steps_disconnected": s["steps_disconnected"],
        "final_coverage": s["final_coverage"],
        "status_complete": 1.0 if s["status"] == "complete" else 0.0,
    }


T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228,
       15: 2.131, 20: 2.086, 25: 2.060, 29: 2.045, 30: 2.042, 40: 2.021, 60: 2.000, 99: 1.984, 120: 1.980}


def t95(df):
    keys = sorted(T95)
    for k in keys:
        if df <= k:
            return T95[k]
    return 1.96


def stats(values):
    v = [x for x in values if not math.isnan(x)]
    if not v:
        return math.nan, math.nan, math.nan
    m = statistics.fmean(v)
    sd = statistics.stdev(v) if len(v) > 1 else 0.0
    half = t95(len(v) - 1) * sd / math.sqrt(len(v)) if len(v) > 1 else 0.0
    return m, sd, half


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", required=True)
    ap.add_argument("scenarios", nargs="+")
    a = ap.parse_args()
    results = {}
    with ThreadPoolExecutor(a.jobs) as pool:
        for sc in a.scenarios:
            name = os.path.splitext(os.path.basename(sc))[0]
            futs = [pool.submit(run_one, a.sim, sc, seed, os.path.join(a.out, name, f"seed{seed}"))
                    for seed in range(1, a.seeds + 1)]
            results[name] = [f.result() for f in futs]
    metrics = list(next(iter(results.values()))[0].keys())
    print(f"Seeds 1..{a.seeds} per scenario; mean ± sd [95% CI of the mean].\n")
    print("| metric | " + " | ".join(results) + " |")
    print("|---|" + "---|" * len(results))
    for m in metrics:
        cells = []
        for name, runs in results.items():
            if m in ("collisions", "unconfirmed_targets", "steps_disconnected"):
                cells.append(f"{sum(r[m] for r in runs)} total")
            elif m == "min_lambda2":
                cells.append(f"min {min(r[m] for r in runs):.4g}")
            else:
                mean, sd, half = stats([r[m] for r in runs])
                cells.append(f"{mean:.2f} ± {sd:.2f} [{mean - half:.2f}, {mean + half:.2f}]")
        print(f"| {m} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    sys.exit(main())
