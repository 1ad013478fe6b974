#!/usr/bin/env python3
"""Calibration study (ours): which values of the parameters the paper leaves open bring our
mean confirmation times closest to the paper's twelve (Sec. 5.1.1-5.2.2)?

Four groups are run per parameter point, as in the experiments s51_revisit and
s52_topology: Scenario 1 revisit on / off, Scenario 2 MST / full. The distance of a point
is the RMS, over the twelve (group, target) pairs, of (our mean confirmation time - the
paper's); a target left unconfirmed counts the run's end (a lower bound, as
last_confirmation_s does), so a point cannot look good by leaving targets unconfirmed.

Stages (each appends to OUT/runs.csv; a rerun skips the runs already there: resumable):
  lhs     Latin hypercube (scipy.stats.qmc, fixed seed) over SPACE, few seeds per point
  refine  around the best points of the earlier stages: each parameter perturbed by a
          fraction of its range (fixed seed), more seeds
  final   the best points again, with more seeds (their distance with less noise)
  story   Sec. 5.1.1 from trajectories: Scenario 1 revisit on/off at the best point, per
          run whether A_1 turns back over T_1 and confirms it at once (OUT/story.json)
  joint   both Sec. 5.1 claims at once, Welch CIs with many seeds, at the final point where
          both held with the largest mission-time gain (OUT/joint.json)
  report  OUT/points.csv (one row per point and stage: parameters, means, distance,
          the two Sec. 5.1 differences), OUT/calibration.json (best point, per-target
          comparison, joint-claims answer, Pareto front, cost), OUT/pareto.png

    calibrate.py --out OUT --stage lhs --points 96 --seeds 3 --jobs 2
    calibrate.py --out OUT --stage refine --top 4 --points 8 --seeds 8 --jobs 2
    calibrate.py --out OUT --stage final --top 3 --seeds 30 --jobs 2
    calibrate.py --out OUT --stage report
    calibrate.py --out OUT --stage story --seeds 30 --jobs 2
    calibrate.py --out OUT --stage scenarios    # launch/scenarios/scenario{1,2}_calibrated.yaml
    calibrate.py --out OUT --stage joint --seeds 100 --jobs 2   # both Sec. 5.1 claims, 100 runs

Runs the embedded engine (build/world/swarm-sim, or $SWARM_BIN_DIR/world/swarm-sim)
directly; each run's folder is read (summary.json, metrics.csv through the metric registry)
and deleted. Python: numpy, scipy, matplotlib (report) and the standard library.
"""
import argparse
import concurrent.futures as cf
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import metrics  # noqa: E402  (the metric registry)

ROOT = Path(__file__).resolve().parents[2]

# The parameters the paper leaves open (docs/CONFIG.md "ours"), with the ranges searched.
# kind: lin (uniform), log (uniform in log10), int (rounded), cat (categories).
SPACE = [
    ("maps.p_max", "lin", 0.6, 0.99),
    ("maps.fusion", "cat", ["consensus", "evidence"]),
    ("planner.lambda_b", "log", 0.02, 5.0),
    ("pheromone.g_s", "lin", 0.05, 0.6),
    ("pheromone.e_s", "lin", 0.0, 0.3),
    ("pheromone.d_s", "log", 0.2, 10.0),
    ("pheromone.t0_s", "lin", 5.0, 120.0),
    ("planner.horizon", "int", 2, 4),
]
NAMES = [s[0] for s in SPACE]

# The paper's confirmation times (s), Sec. 5.1.1, 5.1.2, 5.2.1, 5.2.2 (docs/RESULTS.md).
GROUPS = {
    "S1_on": ("launch/scenarios/scenario1.yaml", ["time.max_steps=4000", "pheromone.revisit=true"]),
    "S1_off": ("launch/scenarios/scenario1.yaml", ["time.max_steps=4000", "pheromone.revisit=false"]),
    "S2_mst": ("launch/scenarios/scenario2.yaml", ["time.max_steps=6000", "connectivity.mode=mst"]),
    "S2_full": ("launch/scenarios/scenario2.yaml", ["time.max_steps=6000", "connectivity.mode=full"]),
}
PAPER = {
    ("S1_on", 1): 1.4, ("S1_on", 2): 7.7, ("S1_on", 3): 18.2,
    ("S1_off", 2): 6.9, ("S1_off", 3): 30.2, ("S1_off", 1): 33.2,
    ("S2_mst", 1): 1.4, ("S2_mst", 2): 8.9, ("S2_mst", 3): 19.4,
    ("S2_full", 2): 9.2, ("S2_full", 1): 27.9, ("S2_full", 3): 56.0,
}
RUN_FIELDS = ["stage", "point", *NAMES, "group", "seed", "status", "confirm_T1_s", "confirm_T2_s", "confirm_T3_s",
              "last_confirmation_s", "mission_time_s", "t_eta_0.1_s", "cpu_s"]
METRICS = ["confirm_T1_s", "confirm_T2_s", "confirm_T3_s", "last_confirmation_s", "mission_time_s", "t_eta_0.1_s"]


def decode(u):
    """A point of the unit cube -> {key: value} over SPACE."""
    p = {}
    for x, spec in zip(u, SPACE):
        key, kind = spec[0], spec[1]
        if kind == "lin":
            p[key] = round(spec[2] + x * (spec[3] - spec[2]), 4)
        elif kind == "log":
            lo, hi = math.log10(spec[2]), math.log10(spec[3])
            p[key] = float(f"{10 ** (lo + x * (hi - lo)):.4g}")
        elif kind == "int":
            p[key] = int(min(spec[3], spec[2] + math.floor(x * (spec[3] - spec[2] + 1))))
        else:
            p[key] = spec[2][min(len(spec[2]) - 1, int(x * len(spec[2])))]
    return p


def encode(p):
    """{key: value} -> the unit cube (inverse of decode, at the cell centre for int/cat)."""
    u = []
    for spec in SPACE:
        key, kind, v = spec[0], spec[1], p[spec[0]]
        if kind == "lin":
            u.append((float(v) - spec[2]) / (spec[3] - spec[2]))
        elif kind == "log":
            lo, hi = math.log10(spec[2]), math.log10(spec[3])
            u.append((math.log10(float(v)) - lo) / (hi - lo))
        elif kind == "int":
            u.append((int(v) - spec[2] + 0.5) / (spec[3] - spec[2] + 1))
        else:
            u.append((spec[2].index(v) + 0.5) / len(spec[2]))
    return np.clip(np.array(u), 0.0, 0.999999)


def sim_binary():
    base = Path(os.environ.get("SWARM_BIN_DIR", ROOT / "build"))
    b = base / "world" / "swarm-sim"
    if not b.exists():
        sys.exit(f"calibrate.py: {b} not found (launch/swarm setup builds it)")
    return b


def one_run(binary, params, group, seed):
    scenario, sets = GROUPS[group]
    args = [str(binary), str(ROOT / scenario), "-q", "--seed", str(seed)]
    for kv in sets + [f"{k}={v}" for k, v in params.items()]:
        args += ["--set", kv]
    tmp = Path(tempfile.mkdtemp(prefix="calib-"))
    try:
        with open(tmp / "stderr", "w") as err:
            proc = subprocess.Popen(args + ["--force", "-o", str(tmp / "run")], stdout=subprocess.DEVNULL, stderr=err)
            _, status, usage = os.wait4(proc.pid, 0)  # the child's own CPU time, not the shared machine's
            proc.returncode = os.waitstatus_to_exitcode(status)
        if proc.returncode not in (0, 3):  # 3: step limit, still a result
            raise RuntimeError(f"swarm-sim failed ({proc.returncode}): {' '.join(args)}\n"
                               f"{(tmp / 'stderr').read_text()}")
        summary = json.loads((tmp / "run" / "summary.json").read_text())
        with open(tmp / "run" / "metrics.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        cols = {k: [float(row[k]) for row in rows] for k in ("t_s", "avg_uncertainty")}
        vals = metrics.compute(summary, cols, METRICS)
        vals["status"] = summary["status"]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    vals["cpu_s"] = round(usage.ru_utime + usage.ru_stime, 3)
    return vals


def load_runs(out):
    f = out / "runs.csv"
    if not f.exists():
        return []
    with open(f, newline="") as fh:
        return list(csv.DictReader(fh))


def point_key(row):
    return tuple(str(row[k]) for k in NAMES)


def stage_points(out, stage, make):
    """The stage's point list: made once and kept in OUT/<stage>_points.json, so that a
    resumed stage runs the same points (refine/final depend on the runs so far)."""
    f = out / f"{stage}_points.json"
    if f.exists():
        return json.loads(f.read_text())
    points = make()
    f.write_text(json.dumps(points, indent=1) + "\n")
    return points


def run_points(out, stage, points, seeds, jobs, groups=tuple(GROUPS)):
    """Runs every (point, group, seed) not yet in runs.csv; appends as they finish."""
    done = {(r["stage"], r["point"], r["group"], r["seed"]) for r in load_runs(out)}
    pending = [(i, p, g, s) for i, p in enumerate(points) for g in groups for s in seeds
            if (stage, str(i), g, str(s)) not in done]
    binary = sim_binary()
    path = out / "runs.csv"
    started = time.monotonic()
    new = not path.exists()
    t0 = time.monotonic()
    with open(path, "a", newline="") as fh, cf.ThreadPoolExecutor(max_workers=jobs) as pool:
        w = csv.DictWriter(fh, fieldnames=RUN_FIELDS)
        if new:
            w.writeheader()
        futs = {pool.submit(one_run, binary, p, g, s): (i, p, g, s) for i, p, g, s in pending}
        for n, fut in enumerate(cf.as_completed(futs), 1):
            i, p, g, s = futs[fut]
            v = fut.result()
            w.writerow({"stage": stage, "point": i, **p, "group": g, "seed": s,
                        **{k: ("" if isinstance(x, float) and math.isnan(x) else x) for k, x in v.items()}})
            fh.flush()
            if n % 50 == 0 or n == len(pending):
                print(f"{stage}: {n}/{len(pending)} runs, {time.monotonic() - t0:.0f} s", file=sys.stderr)
    # wall time of each invocation (the machine is shared: the CPU time is in runs.csv)
    f = out / "stages.json"
    log = json.loads(f.read_text()) if f.exists() else []
    log.append({"stage": stage, "runs": len(pending), "jobs": jobs, "wall_s": round(time.monotonic() - started, 1),
                "loadavg_end": open("/proc/loadavg").read().split()[:3]})
    f.write_text(json.dumps(log, indent=1) + "\n")


def fnum(x):
    return float(x) if x not in ("", None) else math.nan


def aggregate(rows):
    """Per (stage, point): parameters, per-group means, distance, Sec. 5.1 differences."""
    by = {}
    for r in rows:
        by.setdefault((r["stage"], int(r["point"])), []).append(r)
    out = []
    for (stage, point), rs in sorted(by.items()):
        params = {k: rs[0][k] for k in NAMES}
        rec = {"stage": stage, "point": point, **params}
        ok = True
        for g in GROUPS:
            gr = [r for r in rs if r["group"] == g]
            if not gr:
                ok = False
                break
            rec[f"{g}_runs"] = len(gr)
            for j in (1, 2, 3):
                # unconfirmed: the run's end (a lower bound), so leaving targets out never helps
                xs = [fnum(r[f"confirm_T{j}_s"]) if r[f"confirm_T{j}_s"] != "" else fnum(r["mission_time_s"])
                      for r in gr]
                rec[f"{g}_T{j}"] = float(np.mean(xs))
                rec[f"{g}_T{j}_unconfirmed"] = sum(r[f"confirm_T{j}_s"] == "" for r in gr)
            for m in ("last_confirmation_s", "mission_time_s", "t_eta_0.1_s"):
                rec[f"{g}_{m}"] = float(np.nanmean([fnum(r[m]) for r in gr]))
        if not ok:
            continue
        err = [rec[f"{g}_T{j}"] - t for (g, j), t in PAPER.items()]
        rec["distance_rms_s"] = float(math.sqrt(np.mean(np.square(err))))
        rec["distance_log_rms"] = float(math.sqrt(np.mean(
            [math.log(rec[f"{g}_T{j}"] / t) ** 2 for (g, j), t in PAPER.items()])))
        # Sec. 5.1: revisit on - off; the paper's direction is < 0 for both.
        rec["d_last_confirmation_s"] = rec["S1_on_last_confirmation_s"] - rec["S1_off_last_confirmation_s"]
        rec["d_mission_time_s"] = rec["S1_on_mission_time_s"] - rec["S1_off_mission_time_s"]
        rec["d_t_eta_0.1_s"] = rec["S1_on_t_eta_0.1_s"] - rec["S1_off_t_eta_0.1_s"]
        rec["cpu_s"] = float(sum(fnum(r["cpu_s"]) for r in rs))
        out.append(rec)
    return out


def best_points(out, top):
    """The `top` distinct parameter sets with the smallest distance over all stages so far
    (a point evaluated in several stages counts its largest-sample stage)."""
    agg = aggregate(load_runs(out))
    best = {}
    for a in agg:
        k = tuple(str(a[n]) for n in NAMES)
        runs = a["S1_on_runs"]
        if k not in best or runs > best[k]["S1_on_runs"]:
            best[k] = a
    ranked = sorted(best.values(), key=lambda a: a["distance_rms_s"])
    return [{n: typed(n, a[n]) for n in NAMES} for a in ranked[:top]]


def joint_points(out, top):
    """The `top` distinct parameter sets at which both Sec. 5.1 claims hold at their means
    (revisit on - off < 0 for the last confirmation and for the mission time), largest
    mission-time gain first: the final stage checks them with more seeds."""
    best = {}
    for a in aggregate(load_runs(out)):
        if a["d_last_confirmation_s"] < 0 and a["d_mission_time_s"] < 0:
            k = tuple(str(a[n]) for n in NAMES)
            if k not in best or a["S1_on_runs"] > best[k]["S1_on_runs"]:
                best[k] = a
    ranked = sorted(best.values(), key=lambda a: a["d_mission_time_s"])
    return [{n: typed(n, a[n]) for n in NAMES} for a in ranked[:top]]


def joint_check(out, seeds, jobs):
    """Sec. 5.1's two claims at once, with many seeds: Scenario 1 revisit on/off at the
    final-stage point where both held at their means with the largest mission-time gain.
    Writes OUT/joint.json: the point and the Welch 95% CIs of on - off."""
    import swarmstats as st
    cands = [a for a in aggregate(load_runs(out)) if a["stage"] == "final"
             and a["d_last_confirmation_s"] < 0 and a["d_mission_time_s"] < 0]
    if not cands:
        (out / "joint.json").write_text(json.dumps({"point": None}) + "\n")
        return
    a = min(cands, key=lambda a: a["d_mission_time_s"])
    point = {n: typed(n, a[n]) for n in NAMES}
    run_points(out, "joint", stage_points(out, "joint", lambda: [point]), seeds, jobs, groups=("S1_on", "S1_off"))
    rows = [r for r in load_runs(out) if r["stage"] == "joint"]
    res = {"point": point, "runs_per_group": len(rows) // 2, "on_minus_off": {}}
    for m in ("last_confirmation_s", "mission_time_s", "t_eta_0.1_s"):
        on = [fnum(r[m]) for r in rows if r["group"] == "S1_on"]
        off = [fnum(r[m]) for r in rows if r["group"] == "S1_off"]
        w = st.welch(on, off)
        res["on_minus_off"][m] = {"diff": w["diff"], "lo": w["lo"], "hi": w["hi"], "p": w["p"],
                                  "on": float(np.nanmean(on)), "off": float(np.nanmean(off))}
    for (g, j), t in PAPER.items():
        if g in ("S1_on", "S1_off"):
            xs = [fnum(r[f"confirm_T{j}_s"]) if r[f"confirm_T{j}_s"] != "" else fnum(r["mission_time_s"])
                  for r in rows if r["group"] == g]
            res.setdefault("times", {})[f"{g}_T{j}"] = {"paper": t, "ours": float(np.mean(xs))}
    (out / "joint.json").write_text(json.dumps(res, indent=2) + "\n")
    print(json.dumps(res, indent=1))


def typed(name, v):
    spec = next(s for s in SPACE if s[0] == name)
    if spec[1] == "cat":
        return str(v)
    if spec[1] == "int":
        return int(float(v))
    return float(v)


def pareto(points, x, y):
    """Indices of the points not dominated in (x, y), both minimised."""
    idx = sorted(range(len(points)), key=lambda i: (points[i][x], points[i][y]))
    front, best_y = [], math.inf
    for i in idx:
        if points[i][y] < best_y:
            front.append(i)
            best_y = points[i][y]
    return front


def report(out):
    rows = load_runs(out)
    agg = aggregate(rows)
    if not agg:
        sys.exit("calibrate.py: no runs yet")
    with open(out / "points.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(agg[0].keys()))
        w.writeheader()
        for a in agg:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in a.items()})
    final = [a for a in agg if a["stage"] == "final"] or agg
    best = min(final, key=lambda a: a["distance_rms_s"])
    # Joint claims (Sec. 5.1): revisit confirms sooner AND the uncertainty falls faster,
    # at the points' own (small-sample) means; the final stage's points have the most seeds.
    both = [a for a in agg if a["d_last_confirmation_s"] < 0 and a["d_mission_time_s"] < 0]
    both_eta = [a for a in agg if a["d_last_confirmation_s"] < 0 and a["d_t_eta_0.1_s"] < 0]
    front = pareto(agg, "S1_on_mission_time_s", "S1_on_last_confirmation_s")
    cpu = sum(fnum(r["cpu_s"]) for r in rows)
    res = {
        "method": "Latin hypercube (scipy.stats.qmc.LatinHypercube, seed 15) over the space, then local "
                  "refinement around the best points, then the best points with more seeds; distance = RMS over "
                  "the paper's twelve confirmation times of (our mean - paper), unconfirmed = run end",
        "space": [{"key": s[0], "kind": s[1], "range": list(s[2:]) if s[1] != "cat" else s[2]} for s in SPACE],
        "paper": {f"{g}_T{j}": t for (g, j), t in PAPER.items()},
        "runs": len(rows),
        "points": {st: len({int(r["point"]) for r in rows if r["stage"] == st}) for st in ("lhs", "refine", "final")},
        "cpu_s": round(cpu, 1),
        "stages": json.loads((out / "stages.json").read_text()) if (out / "stages.json").exists() else [],
        "default": next(({"distance_rms_s": a["distance_rms_s"], "runs_per_group": a["S1_on_runs"],
                          "d_last_confirmation_s": a["d_last_confirmation_s"],
                          "d_mission_time_s": a["d_mission_time_s"]}
                         for a in agg if a["stage"] == "lhs" and a["point"] == 0), None),
        "best": {**{n: typed(n, best[n]) for n in NAMES}, "stage": best["stage"], "runs_per_group": best["S1_on_runs"],
                 "distance_rms_s": best["distance_rms_s"], "distance_log_rms": best["distance_log_rms"],
                 "times": {f"{g}_T{j}": {"paper": t, "ours": best[f"{g}_T{j}"],
                                          "unconfirmed": best[f"{g}_T{j}_unconfirmed"]}
                           for (g, j), t in PAPER.items()},
                 "d_last_confirmation_s": best["d_last_confirmation_s"], "d_mission_time_s": best["d_mission_time_s"],
                 "d_t_eta_0.1_s": best["d_t_eta_0.1_s"]},
        "joint_claims": {"points": len(agg), "both_mission_time": len(both), "both_t_eta_0.1": len(both_eta),
                         "examples": [{**{n: typed(n, a[n]) for n in NAMES}, "stage": a["stage"],
                                       "runs_per_group": a["S1_on_runs"],
                                       "d_last_confirmation_s": a["d_last_confirmation_s"],
                                       "d_mission_time_s": a["d_mission_time_s"],
                                       "d_t_eta_0.1_s": a["d_t_eta_0.1_s"], "distance_rms_s": a["distance_rms_s"]}
                                      for a in sorted(both, key=lambda a: (-a["S1_on_runs"], a["d_mission_time_s"]))[:5]]},
        "pareto": [{**{n: typed(n, agg[i][n]) for n in NAMES}, "stage": agg[i]["stage"],
                    "mission_time_s": agg[i]["S1_on_mission_time_s"],
                    "last_confirmation_s": agg[i]["S1_on_last_confirmation_s"],
                    "distance_rms_s": agg[i]["distance_rms_s"]} for i in front],
    }
    (out / "calibration.json").write_text(json.dumps(res, indent=2) + "\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        for fusion, mk in (("consensus", "o"), ("evidence", "^")):
            sel = [a for a in agg if a["maps.fusion"] == fusion]
            ax.scatter([a["S1_on_mission_time_s"] for a in sel], [a["S1_on_last_confirmation_s"] for a in sel],
                       s=12, marker=mk, alpha=0.5, label=f"points, fusion {fusion}")
        fx = [agg[i]["S1_on_mission_time_s"] for i in front]
        fy = [agg[i]["S1_on_last_confirmation_s"] for i in front]
        ax.plot(fx, fy, "k-", lw=1.2, label="Pareto front")
        ax.scatter([best["S1_on_mission_time_s"]], [best["S1_on_last_confirmation_s"]], s=80, marker="*",
                   color="red", label="best point (distance)", zorder=5)
        xmax, ymax = 200.0, 120.0  # a few very slow points would squeeze the rest
        out_of_view = sum(a["S1_on_mission_time_s"] > xmax or a["S1_on_last_confirmation_s"] > ymax for a in agg)
        ax.set_xlim(left=min(a["S1_on_mission_time_s"] for a in agg) - 5, right=xmax)
        ax.set_ylim(0, ymax)
        if out_of_view:
            ax.text(0.98, 0.02, f"{out_of_view} points beyond the axes", transform=ax.transAxes, ha="right",
                    va="bottom", fontsize=7)
        ax.set_xlabel("mission time, η̄ ≤ 0.01 (s), Scenario 1 revisit on")
        ax.set_ylabel("last confirmation (s), Scenario 1 revisit on")
        ax.set_title("Calibration: last confirmation vs mission time")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(out / "pareto.png", dpi=110)
    except ImportError:
        print("calibrate.py: matplotlib missing, no pareto.png", file=sys.stderr)
    print(json.dumps({k: res[k] for k in ("runs", "points", "cpu_s")}), file=sys.stderr)
    print(json.dumps(res["best"], indent=1))


def story_of_run(run):
    """Sec. 5.1.1's story in one Scenario 1 run folder: A_1 and T_1 = cell (10, 10). A_1's
    visits = maximal runs of consecutive steps with T_1 in its FoV (3 x 3 at R_s = 60 m, 40 m
    cells); the confirmation of T_1 (step, credit) from events.csv."""
    steps = []
    with open(run / "trajectories.csv", newline="") as f:
        for r in csv.DictReader(f):
            if r["agent"] == "1" and abs(int(r["m"]) - 10) <= 1 and abs(int(r["n"]) - 10) <= 1:
                steps.append(int(r["step"]))
    visits = []
    for k in steps:
        if visits and k == visits[-1][1] + 1:
            visits[-1][1] = k
        else:
            visits.append([k, k])
    conf, credit = None, []
    with open(run / "events.csv", newline="") as f:
        for r in csv.DictReader(f):
            if r["event"] == "confirmation" and r["other"] == "1":
                conf = int(r["step"])
                credit = [int(x) for x in r["detail"].removeprefix("credited=").split(";") if x]
    dt = 0.1
    first = visits[0][0] if visits else None
    before = [v for v in visits if conf is not None and v[0] <= conf]
    return {
        "T1_confirmed_s": conf * dt if conf is not None else None,
        "T1_credit": credit,
        "A1_first_sight_s": first * dt if first is not None else None,
        "A1_visits_before_confirmation": len(before),
        # "A1 turned back to confirm T1 at once": confirmed, credited to A1, within 5 s of
        # A1's first sight of T1, after A1 left the FoV and came back (>= 2 visits)
        "A1_turned_back_and_confirmed": bool(conf is not None and 1 in credit and first is not None
                                             and (conf - first) * dt <= 5.0 and len(before) >= 2),
        # weaker: A1 confirmed T1 within 5 s of first seeing it (one pass or a turn-back)
        "A1_confirmed_within_5s": bool(conf is not None and 1 in credit and first is not None
                                       and (conf - first) * dt <= 5.0),
    }


def story(out, params, seeds, jobs):
    """Runs Scenario 1, revisit on and off, at `params` for `seeds` and writes OUT/story.json."""
    binary = sim_binary()
    res = {"params": params, "seeds": len(seeds), "groups": {}}
    work = Path(tempfile.mkdtemp(prefix="calib-story-"))
    try:
        def go(g, sd):
            scenario, sets = GROUPS[g]
            args = [str(binary), str(ROOT / scenario), "-q", "--seed", str(sd), "--force", "-o", str(work / g / str(sd))]
            for kv in sets + [f"{k}={v}" for k, v in params.items()]:
                args += ["--set", kv]
            r = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if r.returncode not in (0, 3):
                raise RuntimeError(r.stderr)
            return g, sd, story_of_run(work / g / str(sd))
        with cf.ThreadPoolExecutor(max_workers=jobs) as pool:
            rows = list(pool.map(lambda x: go(*x), [(g, sd) for g in ("S1_on", "S1_off") for sd in seeds]))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for g in ("S1_on", "S1_off"):
        rs = [r for gg, _, r in rows if gg == g]
        conf = [r["T1_confirmed_s"] for r in rs if r["T1_confirmed_s"] is not None]
        res["groups"][g] = {
            "runs": len(rs),
            "A1_turned_back_and_confirmed": sum(r["A1_turned_back_and_confirmed"] for r in rs),
            "A1_confirmed_within_5s": sum(r["A1_confirmed_within_5s"] for r in rs),
            "T1_credited_to_A1": sum(1 in r["T1_credit"] for r in rs),
            "T1_median_confirmed_s": float(np.median(conf)) if conf else None,
            "A1_median_first_sight_s": float(np.median([r["A1_first_sight_s"] for r in rs
                                                        if r["A1_first_sight_s"] is not None])),
            "seed1": rs[0] if seeds and seeds[0] == 1 else None,
        }
    (out / "story.json").write_text(json.dumps(res, indent=2) + "\n")
    print(json.dumps(res["groups"], indent=1))


def write_scenarios(out):
    """launch/scenarios/scenario{1,2}_calibrated.yaml: scenario1/2.yaml with the best point's
    values (a comment names the study), so the experiments can run them with 100 seeds."""
    cal = json.loads((out / "calibration.json").read_text())
    best = cal["best"]
    for src, dst in (("scenario1.yaml", "scenario1_calibrated.yaml"), ("scenario2.yaml", "scenario2_calibrated.yaml")):
        sections = {}
        for n in NAMES:
            sec, key = n.split(".")
            sections.setdefault(sec, {})[key] = best[n]
        text = (ROOT / "launch" / "scenarios" / src).read_text()
        lines = [ln for ln in text.splitlines() if not ln.startswith("#")]
        body = []
        for ln in lines:
            if ln.startswith("name: "):
                ln = ln + "_calibrated"
            sec = ln.split(":")[0]
            if sec in sections and ln.startswith(sec + ": {"):
                # merge into the existing flow mapping, e.g. pheromone: {revisit: true}
                inner = ln[len(sec) + 3:].rstrip("}").strip()
                extra = ", ".join(f"{k}: {v}" for k, v in sections.pop(sec).items())
                ln = f"{sec}: {{{inner + ', ' if inner else ''}{extra}}}"
            body.append(ln)
        for sec, kv in sections.items():  # sections the base file does not have
            body.insert(next(i for i, ln in enumerate(body) if ln.startswith("team:")),
                        f"{sec}: {{" + ", ".join(f"{k}: {v}" for k, v in kv.items()) + "}")
        head = (f"# {src} at the parameters of the calibration study (ours: launch/tools/calibrate.py,\n"
                f"# docs/RESULTS.md \"Calibration\"): the point closest to the paper's twelve confirmation\n"
                f"# times, {best['runs_per_group']} seeds per group, RMS distance {best['distance_rms_s']:.1f} s. "
                f"Written by calibrate.py --stage scenarios.\n")
        (ROOT / "launch" / "scenarios" / dst).write_text(head + "\n".join(body) + "\n")
        print(ROOT / "launch" / "scenarios" / dst)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--stage", required=True, choices=["lhs", "refine", "final", "report", "story", "scenarios", "joint"])
    ap.add_argument("--points", type=int, default=96, help="lhs: points; refine: points per best point")
    ap.add_argument("--seeds", type=int, default=3, help="seeds 1..S per point and group")
    ap.add_argument("--top", type=int, default=4, help="refine/final: how many best points")
    ap.add_argument("--joint", type=int, default=2,
                    help="final: also the best points where both Sec. 5.1 claims hold at their means")
    ap.add_argument("--step", type=float, default=0.12, help="refine: perturbation, fraction of each range")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    seeds = list(range(1, a.seeds + 1))
    if a.stage == "lhs":
        def make():
            from scipy.stats import qmc
            u = qmc.LatinHypercube(d=len(SPACE), seed=15).random(a.points)
            # the defaults as point 0 of the design, for reference
            return [{"maps.p_max": 0.9, "maps.fusion": "consensus", "planner.lambda_b": 0.2, "pheromone.g_s": 0.2,
                     "pheromone.e_s": 0.05, "pheromone.d_s": 1.0, "pheromone.t0_s": 60.0, "planner.horizon": 3},
                    *[decode(x) for x in u]]
        run_points(a.out, "lhs", stage_points(a.out, "lhs", make), seeds, a.jobs)
    elif a.stage == "refine":
        def make():
            rng = np.random.default_rng(16)
            points = []
            for c in best_points(a.out, a.top):
                points.append(c)
                u0 = encode(c)
                for _ in range(a.points):
                    points.append(decode(np.clip(u0 + rng.normal(0, a.step, len(u0)), 0, 0.999999)))
            return points
        run_points(a.out, "refine", stage_points(a.out, "refine", make), seeds, a.jobs)
    elif a.stage == "final":
        def make():
            points = best_points(a.out, a.top)
            return points + [p for p in joint_points(a.out, a.joint) if p not in points]
        run_points(a.out, "final", stage_points(a.out, "final", make), seeds, a.jobs)
    elif a.stage == "joint":
        joint_check(a.out, seeds, a.jobs)
    elif a.stage == "scenarios":
        write_scenarios(a.out)
    elif a.stage == "story":
        best = json.loads((a.out / "calibration.json").read_text())["best"]
        story(a.out, {n: best[n] for n in NAMES}, seeds, a.jobs)
    else:
        report(a.out)


if __name__ == "__main__":
    main()
