#!/usr/bin/python3
"""Runs scenarios over many seeds with swarm-sim and prints a Markdown table of mean,
standard deviation and 95% confidence interval per scenario.

    seed_study.py --sim build/world/swarm-sim --seeds 30 --out DIR A.yaml B.yaml ...

A quick comparison of scenario files without an experiment file; `swarm experiment`
(experiment.py) is the tool for studies. The metrics and their computation are the metric
registry's (metrics.py), the intervals swarmstats.describe (Student t, scipy): the same as
every other tool. Counts (collisions, unconfirmed targets, steps disconnected) are summed,
min_lambda2 is the smallest over the runs.
"""
import argparse
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import metrics as reg  # noqa: E402
import swarmstats as st  # noqa: E402

METRICS = ["mission_time_s", "last_confirmation_s", "unconfirmed_targets", "t_eta_0.5_s", "t_eta_0.1_s",
           "eta_auc_60s", "collisions", "min_lambda2", "steps_disconnected", "final_coverage", "completed"]
SUMMED = {"collisions", "unconfirmed_targets", "steps_disconnected"}


def run_one(sim, scenario, seed, out):
    os.makedirs(out, exist_ok=True)
    if not st.run_finished(out):
        subprocess.run([sim, scenario, "--seed", str(seed), "--out", out, "-q"], check=False,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return st.run_metrics(out, METRICS)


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
    print(f"Seeds 1..{a.seeds} per scenario; mean ± sd [95% CI of the mean].\n")
    print("| metric | " + " | ".join(results) + " |")
    print("|---|" + "---|" * len(results))
    for m in METRICS:
        cells = []
        for runs in results.values():
            xs = [r[m] for r in runs]
            if m in SUMMED:
                cells.append(f"{sum(xs):g} total")
            elif m == "min_lambda2":
                cells.append(f"min {min(xs):.4g}")
            else:
                d = st.describe(xs)
                if d["n"] < 2:
                    cells.append("–" if d["n"] == 0 else f"{d['mean']:.2f}")
                else:
                    cells.append(f"{d['mean']:.2f} ± {d['sd']:.2f} [{d['ci_low']:.2f}, {d['ci_high']:.2f}]")
        print(f"| {reg.label(m)} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    sys.exit(main())
