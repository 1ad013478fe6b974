#!/usr/bin/python3
"""Writes docs/RESULTS.md from the committed experiment summaries in docs/results/.

    results.py [--collect REPRO_DIR] [--docs DOCS_DIR]

--collect REPRO_DIR  first copy summary.csv, summary.json, series.csv and timing.json of
                     every experiment REPRO_DIR/<experiment>/ (as written by
                     `swarm experiment --out REPRO_DIR/<experiment>`) to
                     docs/results/<experiment>/, render its figures (plot.py, dpi 80)
                     into docs/results/<experiment>/plots/, and the snapshots of seed 1
                     of Scenarios 1 and 2 (both groups) from the run folders.
                     REPRO_DIR/reproduction.json (written by reproduce.sh) is copied too.
--calibration DIR    copy the calibration study's outputs (launch/tools/calibrate.py --out
                     DIR) to docs/results/calibration/ (its section of RESULTS.md).
Without --collect only the committed files are read, so RESULTS.md can be regenerated
from the repository alone. Every claim of the paper's Section 5 is one row: the claim,
our measured effect with its 95% CI, and whether it holds. The claims (metric, groups,
direction, difference or trend), the paper's target times and the metrics of each
study's table are declared in launch/experiments/report/claims.yaml and evaluated by one
function (evaluate_claim); the closing discussion is launch/experiments/report/discussion.md.
"""
import argparse
import json
import os
import re
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import metrics as reg  # noqa: E402
import swarmstats as st  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
REPORT = os.path.join(ROOT, "launch", "experiments", "report")
CLAIMS = os.path.join(REPORT, "claims.yaml")          # the claims, target times and tables
DISCUSSION = os.path.join(REPORT, "discussion.md")     # the closing discussion, verbatim


def load_spec(path=CLAIMS):
    spec = st.load_yaml(path)
    spec.setdefault("claims", [])
    spec.setdefault("confirmation_times", [])
    spec.setdefault("tables", {})
    return spec


# --------------------------------------------------------------------------- numbers


def fmt(x, digits=3):
    if x is None:
        return "–"
    if x == 0:
        return "0"
    a = abs(x)
    if a >= 100:
        return f"{x:.0f}"
    if a >= 10:
        return f"{x:.1f}"
    if a >= 0.01:
        return f"{x:.{digits - 1}f}".rstrip("0").rstrip(".") if digits > 1 else f"{x:.2f}"
    return f"{x:.2g}"


def mci(d, unit=""):
    """'mean [lo, hi] unit'."""
    if d is None or d.get("n", 0) == 0:
        return "– (n = 0)"
    u = f" {unit}" if unit and unit != "%" else ("%" if unit == "%" else "")
    if d.get("ci_low") is None:
        return f"{fmt(d['mean'])}{u}"
    return f"{fmt(d['mean'])}{u} [{fmt(d['ci_low'])}, {fmt(d['ci_high'])}]"


welch = st.welch  # the one Welch comparison of every tool


def diff_text(w, unit=""):
    if w is None:
        return "–"
    u = f" {unit}" if unit and unit != "%" else (" pp" if unit == "%" else "")
    return f"{fmt(w['diff'])}{u} [{fmt(w['lo'])}, {fmt(w['hi'])}]"


def direction(w, want):
    """want = -1 (a < b claimed) or +1 (a > b claimed) -> 'yes' | 'opposite' | 'n.s.'."""
    if w is None:
        return "n.s."
    if w["lo"] == w["hi"] == w["diff"] == 0:
        return "n.s."
    if want < 0:
        return "yes" if w["hi"] < 0 else ("opposite" if w["lo"] > 0 else "n.s.")
    return "yes" if w["lo"] > 0 else ("opposite" if w["hi"] < 0 else "n.s.")


VERDICT = {"yes": "**holds**", "opposite": "**does not hold** (significant, opposite direction)",
           "n.s.": "not significant"}


# --------------------------------------------------------------------------- data


def load(docs, experiments):
    data = {}
    for e in experiments:
        p = os.path.join(docs, "results", e, "summary.json")
        if os.path.exists(p):
            with open(p, encoding="utf-8") as f:
                doc = json.load(f)
            data[e] = {"doc": doc, "groups": {g["id"]: g for g in doc["groups"]}}
    return data


def M(data, e, g, m):
    try:
        return data[e]["groups"][g]["metrics"][m]
    except KeyError:
        return None


RUN_SNAPSHOTS = ("s51_revisit", "s52_topology", "s51c_revisit_calibrated")  # seed-1 run figures of these


def collect_calibration(src, docs):
    """Copies the calibration study's outputs (calibrate.py --out SRC) to docs/results/calibration/."""
    dst = os.path.join(docs, "results", "calibration")
    os.makedirs(dst, exist_ok=True)
    for f in ("runs.csv", "points.csv", "calibration.json", "story.json", "stages.json", "pareto.png", "joint.json",
              "lhs_points.json", "refine_points.json", "final_points.json", "joint_points.json"):
        if os.path.exists(os.path.join(src, f)):
            shutil.copyfile(os.path.join(src, f), os.path.join(dst, f))


def collect(repro, docs, experiments):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import plot
    for e in experiments:
        src = os.path.join(repro, e)
        if not os.path.exists(os.path.join(src, "summary.json")):
            print(f"results: {e}: no summary in {src}, skipped", file=sys.stderr)
            continue
        dst = os.path.join(docs, "results", e)
        os.makedirs(dst, exist_ok=True)
        for f in ("summary.csv", "summary.json", "series.csv", "timing.json"):
            if os.path.exists(os.path.join(src, f)):
                shutil.copyfile(os.path.join(src, f), os.path.join(dst, f))
        if os.path.isdir(os.path.join(dst, "plots")):
            shutil.rmtree(os.path.join(dst, "plots"))
        plot.main([dst, "--dpi", "80"])
        if e in RUN_SNAPSHOTS:
            with open(os.path.join(src, "summary.json"), encoding="utf-8") as f:
                groups = [g["id"] for g in json.load(f)["groups"]]
            for g in groups:
                run = os.path.join(src, "runs", g, "seed1")
                out = os.path.join(dst, "plots", f"run_{g}_seed1")
                plot.main([run, "--dpi", "80", "--out", out])
    if os.path.exists(os.path.join(repro, "reproduction.json")):
        shutil.copyfile(os.path.join(repro, "reproduction.json"), os.path.join(docs, "results", "reproduction.json"))


# --------------------------------------------------------------------------- claims
#
# The claims are declared in launch/experiments/report/claims.yaml (see its header for the
# tests and placeholders); evaluate_claim is the one function that evaluates any of them.

WANT = {"lower": -1, "higher": +1}


class ClaimError(ValueError):
    pass


def _group(data, exp, ref):
    """'GROUP' (of the claim's experiment) or 'EXPERIMENT/GROUP' -> (experiment, group)."""
    e, g = ref.split("/", 1) if "/" in ref else (exp, ref)
    if e not in data or g not in data[e]["groups"]:
        raise KeyError(ref)
    return e, g


def _count(data, e, g, metric):
    d = M(data, e, g, metric)
    return None if d is None or d.get("mean") is None else round(d["mean"] * data[e]["groups"][g]["runs"])


def _placeholder(data, exp, ctx, key):
    kind, _, rest = key.partition(":")
    if not rest:
        if kind not in ctx:
            raise ClaimError(f"placeholder {{{key}}} is not defined for this test")
        return ctx[kind]
    args = rest.split(":")
    if kind == "mci":
        e, g = _group(data, exp, args[0])
        return mci(M(data, e, g, args[1]), reg.unit(args[1]))
    if kind == "count":
        return str(_count(data, *_group(data, exp, args[0]), args[1]))
    if kind == "runs":
        e, g = _group(data, exp, args[0])
        return str(data[e]["groups"][g]["runs"])
    if kind == "min":
        means = [(M(data, exp, g, args[0]) or {"mean": 0})["mean"] for g in data[exp]["groups"]]
        return fmt(min(means))
    raise ClaimError(f"unknown placeholder {{{key}}}")


def _series(data, exp, test):
    """Means, labels and adjacent Welch steps of the ordered groups of a trend or flat test."""
    metric, want = test["metric"], WANT[test.get("direction", "lower")]
    refs = [_group(data, exp, g) for g in test["groups"]]
    ms = [M(data, e, g, metric) for e, g in refs]
    labels = test.get("labels") or [data[e]["groups"][g]["label"] for e, g in refs]
    unit = reg.unit(metric)
    ws = [welch(ms[i + 1], ms[i]) for i in range(len(ms) - 1)]
    lim = [data[e]["groups"][g]["status"].get("step_limit", 0) for e, g in refs]
    values = ", ".join(f"{lab}: {mci(m, unit)}" + (f" ({k} step-limited)" if k else "")
                       for lab, m, k in zip(labels, ms, lim))
    steps = "; ".join(f"{labels[i]}→{labels[i + 1]}: {diff_text(w, unit)}" for i, w in enumerate(ws))
    return ms, ws, want, {"values": values, "steps": steps}


def evaluate_claim(data, c):
    """One claim of claims.yaml -> (section, claim, measured, verdict), or None when its
    experiments or groups are not in the committed summaries."""
    exp = c.get("experiment")
    verdicts = {**VERDICT, **(c.get("verdicts") or {})}
    ctx = {}
    try:
        if "difference" in c:
            t = c["difference"]
            (ea, a), (eb, b) = (_group(data, exp, g) for g in t["groups"])
            w = welch(M(data, ea, a, t["metric"]), M(data, eb, b, t["metric"]))
            ctx["diff"] = diff_text(w, reg.unit(t["metric"]))
            verdict = verdicts[direction(w, WANT[t["direction"]])]
            if "check" in c:
                k = c["check"]
                d = M(data, *_group(data, exp, k["group"]), k["metric"])
                ok = d is not None and d.get("mean") is not None and d["mean"] < k["below"]
                verdict += f"; {k['text']}: {'yes' if ok else 'no'}"
        elif "trend" in c:
            t = c["trend"]
            ms, ws, want, ctx = _series(data, exp, t)
            step_dirs = [direction(w, want) for w in ws]
            overall = direction(welch(ms[-1], ms[0]), want)
            signs = [(ms[i + 1]["mean"] - ms[i]["mean"]) * want > 0 for i in range(len(ms) - 1)]
            body = signs[:-1] if t.get("flat_last") else signs
            if overall == "yes" and all(body):
                verdict = "**holds**"
            elif overall == "opposite":
                verdict = "**does not hold** (opposite trend)"
            elif overall == "yes":
                verdict = "partly (overall yes, not monotone)"
            else:
                verdict = "**does not hold** (first vs last n.s.)"
            verdict += f"; adjacent steps significant: {sum(v == 'yes' for v in step_dirs)} of {len(step_dirs)}"
            if t.get("flat_last"):
                verdict += "; flattens at the end: " + ("yes (last step n.s.)" if step_dirs[-1] != "yes" else "no")
        elif "flat" in c:
            _, ws, want, ctx = _series(data, exp, c["flat"])
            verdict = verdicts[direction(ws[-1], want)]
        elif "zero" in c:
            t = c["zero"]
            counts, zero = [], []
            for part in t["in"]:
                ks = []
                for g in part["groups"]:
                    e, g = _group(data, part["experiment"], g)
                    k = _count(data, e, g, t["metric"])
                    if k is None:
                        continue
                    ks.append(k)
                    counts.append(f"{data[e]['groups'][g]['label']} ({part['tag']}): {k} in "
                                  f"{data[e]['groups'][g]['runs']} runs")
                zero.append(sum(ks) == 0)
            ctx["counts"] = "; ".join(counts)
            if all(zero):
                verdict = "**holds**"
            elif not any(zero):
                verdict = "**does not hold**"
            else:
                verdict = "; ".join(f"**holds** in {p['where']}" if z else f"not in every {p['where']} run (see the counts)"
                                    for p, z in zip(t["in"], zero))
        elif "each_against" in c:
            t = c["each_against"]
            _group(data, exp, t["base"])
            parts, ok = [], []
            for g in data[exp]["groups"]:
                if g == t["base"]:
                    continue
                ws = [(m, welch(M(data, exp, g, m["metric"]), M(data, exp, t["base"], m["metric"])))
                      for m in t["metrics"]]
                parts.append(f"{data[exp]['groups'][g]['label']}: " +
                             ", ".join(f"{m['name']} {diff_text(w, reg.unit(m['metric']))}" for m, w in ws))
                if all(direction(w, WANT[m["direction"]]) == "yes" for m, w in ws):
                    ok.append(g)
            ctx["each"] = "; ".join(parts)
            verdict = "**yes** for " + ", ".join(ok) if ok else verdicts.get("no", "**no**")
        else:
            raise ClaimError(f"claim '{c.get('claim')}': no test (difference, trend, flat, zero, each_against)")
        measured = re.sub(r"\{([^{}]+)\}", lambda mt: _placeholder(data, exp, ctx, mt.group(1)), c["measured"])
    except KeyError:
        return None  # an experiment, group or metric of this claim is not committed
    return c["section"], c["claim"], measured, verdict


# --------------------------------------------------------------------------- report


def group_table(data, e, metrics):
    doc = data[e]["doc"]
    head = ["group", "runs", "step-limited"] + [m for m in metrics]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for g in doc["groups"]:
        cells = [g["label"], str(g["runs"]), str(g["status"].get("step_limit", 0))]
        for m in metrics:
            d = g["metrics"].get(m)
            if not d or d["n"] == 0:
                cells.append("never reached (n = 0)")
            else:
                cells.append(mci(d, reg.unit(m)) + (f" (n={d['n']})" if d["n"] != g["runs"] else ""))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def figures(docs, e):
    d = os.path.join(docs, "results", e, "plots")
    if not os.path.isdir(d):
        return ""
    out = []
    for root, _, files in sorted(os.walk(d)):
        for f in sorted(files):
            if f.endswith(".png"):
                rel = os.path.relpath(os.path.join(root, f), docs)
                out.append(f"![{e} {f}]({rel})")
    return "\n".join(out)


def write_report(docs, spec=None, discussion=DISCUSSION):
    spec = spec or load_spec()
    experiments = list(spec["tables"])
    data = load(docs, experiments)
    repro = {}
    rp = os.path.join(docs, "results", "reproduction.json")
    if os.path.exists(rp):
        with open(rp, encoding="utf-8") as f:
            repro = json.load(f)
    L = []
    L.append("# Results: the paper's Section 5, reproduced\n")
    L.append("Generated by `launch/tools/results.py` from the committed summaries in `docs/results/<experiment>/` "
             "(`summary.csv`, `summary.json`, `series.csv`; the run folders are not committed). Do not edit by "
             "hand: rerun the reproduction (below) or `launch/tools/results.py`.\n")
    L.append("Every number is a mean over the runs of a group with its 95% confidence interval of the mean "
             "(two-sided Student t, n − 1 degrees of freedom), written `mean [low, high]`. A difference between "
             "two groups is given with its Welch 95% CI; a claim **holds** when that interval excludes 0 in the "
             "paper's direction. Seeds 1…R per group; groups of one study use the same seeds, so with random "
             "placement (Sec. 5.3-5.7) they see the same start states and targets. Metric definitions: "
             "`launch/tools/metrics.py` (the metric registry), also in each `summary.json`. The claims and "
             "their tests: `launch/experiments/report/claims.yaml`.\n")
    # reproduction
    L.append("## How this was produced\n")
    if repro:
        m = repro.get("machine", {})
        L.append(f"- commit of the engine: `{repro.get('revision', '?')}`; binary built from that commit "
                 f"(Release)")
        L.append(f"- machine: {m.get('nproc', '?')} CPUs (`nproc`), CPU model `{m.get('cpu_model', '?')}`, "
                 f"{m.get('platform', '')} (load average at the start {repro.get('loadavg_start', '?')}, at the end {repro.get('loadavg_end', '?')})")
        runs = repro.get("runs", {})
        runs_txt = ", ".join(f"{k} {v}" for k, v in runs.items()) if isinstance(runs, dict) else str(runs)
        L.append(f"- runs per group: {runs_txt}; `--jobs {repro.get('jobs', '?')}`")
        tot = repro.get("total_wall_time_s")
        L.append(f"- **total wall time of the reproduction: {fmt_duration(tot)}** "
                 f"(per experiment: " + ", ".join(f"{k} {fmt_duration(v)}" for k, v in
                                                   repro.get("wall_time_s", {}).items()) + ")")
        if repro.get("note"):
            L.append(f"- how it ran: {repro['note']}")
        walls = repro.get("wall_time_s", {})
        if isinstance(runs, dict) and any(v != 100 for v in runs.values()):
            est = sum(w * 100.0 / runs.get(k, 100) for k, w in walls.items())
            fewer = ", ".join(f"{k} ({v} runs)" for k, v in runs.items() if v != 100)
            L.append(f"- not every study has 100 runs per group: {fewer}, because the whole 100-run "
                     f"reproduction does not fit the session on this shared machine. Linear extrapolation "
                     f"of the measured times to 100 runs everywhere: **about {fmt_duration(est)}** with "
                     f"`--jobs 2`. Rerunning `reproduce.sh` with 100 runs resumes: the finished runs are kept.")
        L.append("- the runs' own wall times (`sum_run_wall_time_s` in each `timing.json`) add up to about "
                 "`--jobs` × the experiment's wall time: the tool itself costs next to nothing; the time is "
                 "the engine's. A load average well above 2 means other jobs shared the two cores and "
                 "slowed the reproduction down.")
        L.append("")
    L.append("Commands (from the checkout, after `launch/swarm setup`):\n")
    L.append("```sh\nlaunch/tools/reproduce.sh runs/repro 100 2     # all experiments: OUT, runs per group, jobs\n"
             "# which is, per experiment:\n"
             "launch/swarm experiment launch/experiments/s51_revisit.yaml --runs 100 --jobs 2 --out runs/repro/s51_revisit\n"
             "# ... s51b_revisit_weight s51c_revisit_calibrated s52_topology s52c_topology_calibrated s53_uavs s54_sensing\n"
             "#     s55_sensor s56_range s57_cooperation, then:\n"
             "launch/tools/results.py --collect runs/repro      # copy summaries + figures to docs/results, write this file\n"
             "launch/swarm plot runs/repro/s51_revisit/runs/A_revisit_on/seed1   # any run folder\n```\n")
    # claims
    L.append("## The claims of Section 5\n")
    L.append("| Sec. | paper's claim | our measurement (95% CI) | verdict |")
    L.append("|---|---|---|---|")
    for c in spec["claims"]:
        row = evaluate_claim(data, c)
        if row is None:
            print(f"results: claim '{c.get('claim')}': its experiment, groups or metrics are not "
                  "in the committed summaries; left out", file=sys.stderr)
            continue
        sec, claim, meas, verdict = row
        L.append(f"| {sec} | {claim} | {meas} | {verdict} |")
    L.append("")
    # target times
    L.append("## Target confirmation times, Scenarios 1 and 2\n")
    L.append("The paper reports one run per group (Sec. 5.1.1, 5.1.2, 5.2.1, 5.2.2); we report the mean over "
             "our seeds (the placement is Tables 1-2, so the seeds vary only the sensor draws) with its 95% CI, "
             "over the runs in which the target was confirmed before the mission ended (n).\n")
    L.append("| scenario, group | target | paper (s) | ours: mean [95% CI] (s) | n confirmed / runs |")
    L.append("|---|---|---|---|---|")
    for row in spec["confirmation_times"]:
        e, g = row["experiment"], row["group"]
        if e not in data or g not in data[e]["groups"]:
            continue
        gr = data[e]["groups"][g]
        for tname, tp in row["paper"].items():
            d = gr["metrics"].get(f"confirm_{tname}_s")
            L.append(f"| {row['scenario']}, {gr['label']} | {tname} | {tp} | "
                     f"{mci(d)} | {d['n'] if d else 0} / {gr['runs']} |")
    L.append("")
    L.extend(calibration_section(docs, data, spec))
    # studies
    for e in experiments:
        if e not in data:
            L.append(f"## {e}\n\nNo committed summary yet (docs/results/{e}/).\n")
            continue
        doc = data[e]["doc"]["experiment"]
        L.append(f"## {doc.get('title') or e}\n")
        L.append(f"Experiment file `launch/experiments/{e}.yaml`, base scenario `{doc['scenario']}`, "
                 f"common overrides `{' '.join(doc.get('set') or []) or '–'}`, {doc['runs']} runs per group. "
                 f"Full table: [`results/{e}/summary.csv`](results/{e}/summary.csv).\n")
        L.append(group_table(data, e, [m for m in spec["tables"][e] if m in doc["metrics"]]))
        L.append("")
        fig = figures(docs, e)
        if fig:
            L.append(fig + "\n")
    with open(discussion, encoding="utf-8") as f:
        L.append(f.read())
    text = "\n".join(L) + "\n"
    with open(os.path.join(docs, "RESULTS.md"), "w", encoding="utf-8") as f:
        f.write(text)
    return text


def _rms(pairs):
    """RMS of (ours - paper) over the (ours, paper) pairs with a value; None if none."""
    xs = [(o - p) ** 2 for o, p in pairs if o is not None]
    return (sum(xs) / len(xs)) ** 0.5 if xs else None


def calibration_section(docs, data, spec):
    """The calibration study (launch/tools/calibrate.py; docs/results/calibration/) and its
    100-run check (the confirmation_times rows with parameters: calibrated)."""
    d = os.path.join(docs, "results", "calibration")
    p = os.path.join(d, "calibration.json")
    if not os.path.exists(p):
        return []
    with open(p, encoding="utf-8") as f:
        cal = json.load(f)
    story = None
    if os.path.exists(os.path.join(d, "story.json")):
        with open(os.path.join(d, "story.json"), encoding="utf-8") as f:
            story = json.load(f)
    best = cal["best"]
    keys = [x["key"] for x in cal["space"]]
    L = ["## Calibration (ours): what the paper's unpublished parameters must have been\n"]
    L.append("The paper gives no value for the parameters below (docs/CONFIG.md marks them \"ours\"). We searched "
             "them for the values that bring our mean confirmation times closest to the paper's twelve "
             "(Sec. 5.1.1-5.2.2), with the four groups of `s51_revisit` and `s52_topology` run at every point. "
             "This is our study, not the paper's: the paper reports one run per group, so its times are single "
             "draws, and a calibration to them fits noise as well as parameters.\n")
    stages = cal.get("stages", [])
    walls = {}
    for s_ in stages:
        walls[s_["stage"]] = walls.get(s_["stage"], 0) + s_["wall_s"]
    L.append(f"- **Method** (`launch/tools/calibrate.py`): {cal['method']}. Points evaluated: "
             + ", ".join(f"{k} {v}" for k, v in cal["points"].items()) + ".")
    L.append("- **Space**: " + "; ".join(
        f"`{x['key']}` " + (" | ".join(map(str, x["range"])) if x["kind"] == "cat" else
                            f"{x['range'][0]}…{x['range'][1]} ({x['kind']})") for x in cal["space"])
             + ". Fixed at their defaults: everything else (λ_A = λ_C = λ_D = 1, K_η, p_min, Q_max, the "
               "planner's collision rules).")
    L.append(f"- **Budget**: {cal['runs']} missions, **{cal['cpu_s'] / 60:.1f} CPU-minutes** (the engine's own "
             "CPU time, summed over the runs: `cpu_s` in `runs.csv`), "
             + (f"wall time {fmt_duration(sum(walls.values()))} with 2 jobs on the shared 2-core machine ("
                + ", ".join(f"{k} {fmt_duration(v)}" for k, v in walls.items()) + "; niced, other sessions "
                "running)" if walls else "wall time not recorded")
             + ". Separate from the reproduction's time.")
    L.append("- **Files**: `docs/results/calibration/` holds `runs.csv` (every mission), `points.csv` (one row "
             "per point and stage), `calibration.json`, `story.json`, `pareto.png`; rerun with the commands in "
             "the tool's header.\n")
    # best point
    L.append("**Best point** (smallest distance in the final stage, "
             f"{best['runs_per_group']} seeds per group) against our defaults; the calibrated scenario files are "
             "`launch/scenarios/scenario1_calibrated.yaml` and `scenario2_calibrated.yaml`, run with 100 seeds "
             "per group by `s51c_revisit_calibrated` and `s52c_topology_calibrated`:\n")
    defaults = {"maps.p_max": 0.9, "maps.fusion": "consensus", "planner.lambda_b": 0.2, "pheromone.g_s": 0.2,
                "pheromone.e_s": 0.05, "pheromone.d_s": 1, "pheromone.t0_s": 60, "planner.horizon": 3}
    L.append("| parameter | default | calibrated |")
    L.append("|---|---|---|")
    for k in keys:
        L.append(f"| `{k}` | {defaults.get(k, '?')} | {best[k]} |")
    L.append("")
    # twelve times, 100 runs each
    rows = []
    for row in spec["confirmation_times"]:
        e, g = row["experiment"], row["group"]
        if e in data and g in data[e]["groups"]:
            rows.append(row)
    default_rows = [r for r in rows if r.get("parameters", "default") == "default"]
    cal_rows = {(r["scenario"].replace(" (calibrated)", ""), r["group"]): r for r in rows
                if r.get("parameters") == "calibrated"}
    pairs_def, pairs_cal = [], []
    L.append("The twelve confirmation times, 100 runs per group, mean [95% CI] over the runs that confirmed "
             "the target (n):\n")
    L.append("| scenario, group | target | paper (s) | default (s) | calibrated (s) |")
    L.append("|---|---|---|---|---|")
    for r in default_rows:
        gd = data[r["experiment"]]["groups"][r["group"]]
        rc = cal_rows.get((r["scenario"], r["group"]))
        gc = data[rc["experiment"]]["groups"][rc["group"]] if rc else None
        for tname, tp in r["paper"].items():
            dd = gd["metrics"].get(f"confirm_{tname}_s")
            dc = gc["metrics"].get(f"confirm_{tname}_s") if gc else None
            pairs_def.append((dd["mean"] if dd and dd["n"] else None, tp))
            pairs_cal.append((dc["mean"] if dc and dc["n"] else None, tp))
            L.append(f"| {r['scenario']}, {gd['label']} | {tname} | {tp} | {mci(dd)} (n={dd['n'] if dd else 0}) | "
                     + (f"{mci(dc)} (n={dc['n'] if dc else 0})" if gc else "–") + " |")
    L.append("")
    rd, rc_ = _rms(pairs_def), _rms(pairs_cal)
    L.append(f"**Distance** (RMS over the twelve of our mean − the paper's): default **{fmt(rd)} s**, calibrated "
             f"**{fmt(rc_)} s** (100 runs per group, confirmed runs only); in the calibration itself, where an "
             f"unconfirmed target counts the run's end, {fmt(best['distance_rms_s'])} s at the best point"
             + (f" and {fmt(cal['default']['distance_rms_s'])} s at the defaults ({cal['default']['runs_per_group']} "
                f"seeds)" if cal.get("default") else "") + ".\n")
    # joint claims
    jc = cal["joint_claims"]
    para = []  # one paragraph
    para.append(f"**Both Sec. 5.1 claims at once?** Of the {jc['points']} point evaluations, "
             f"{jc['both_mission_time']} have a revisit-on mean that confirms the last target sooner *and* ends "
             f"the mission (η̄ ≤ 0.01) sooner than revisit off, and {jc['both_t_eta_0.1']} confirm sooner *and* "
             "reach η̄ ≤ 0.1 sooner (at their own few-seed means, so a handful are noise).")
    if jc.get("examples"):
        para.append("Those with the most seeds: " + "; ".join(
            f"p_max {x['maps.p_max']}, {x['maps.fusion']}, λ_B {x['planner.lambda_b']}, T {x['planner.horizon']}: "
            f"Δ last confirmation {fmt(x['d_last_confirmation_s'])} s, Δ mission {fmt(x['d_mission_time_s'])} s "
            f"({x['runs_per_group']} seeds, {x['stage']})" for x in jc["examples"][:3]) + ".")
    jp = os.path.join(d, "joint.json")
    if os.path.exists(jp):
        with open(jp, encoding="utf-8") as f:
            joint = json.load(f)
        if joint.get("point"):
            x, w = joint["point"], joint["on_minus_off"]

            def wt(m):
                return f"{fmt(w[m]['diff'])} s [{fmt(w[m]['lo'])}, {fmt(w[m]['hi'])}]"
            holds = [m for m in ("last_confirmation_s", "mission_time_s", "t_eta_0.1_s") if w[m]["hi"] < 0]
            para.append(f"**Checked with {joint['runs_per_group']} runs per group** (`calibrate.py --stage joint`) at "
                     f"the final-stage point where both held with the largest mission-time gain (p_max "
                     f"{x['maps.p_max']}, fusion {x['maps.fusion']}, λ_B {x['planner.lambda_b']}, G_s "
                     f"{x['pheromone.g_s']}, E_s {x['pheromone.e_s']}, d_s {x['pheromone.d_s']}, T_0 "
                     f"{x['pheromone.t0_s']}, T {x['planner.horizon']}): revisit on − off, last confirmation "
                     f"{wt('last_confirmation_s')}, mission time {wt('mission_time_s')}, time to η̄ ≤ 0.1 "
                     f"{wt('t_eta_0.1_s')} (Welch 95% CIs): "
                     + ("**both claims hold at once** there" if {"last_confirmation_s", "mission_time_s"} <= set(holds)
                        else "**not both significant** there")
                     + (f"; and its Scenario 1 times are far from the paper's (means: "
                        + ", ".join(f"{k.replace('S1_', '').replace('_', ' ')} {fmt(v['ours'])} s (paper {v['paper']})"
                                    for k, v in joint.get("times", {}).items()) + ")" if joint.get("times") else "")
                     + ".")
    para.append("The 100-run verdicts at the calibrated point are in the claims table above (rows marked "
                "\"calibrated\").")
    L.append(" ".join(para) + "\n")
    # Pareto
    if os.path.exists(os.path.join(d, "pareto.png")):
        L.append("**Pareto front** of the last confirmation against the mission time (Scenario 1, revisit on; each "
                 "point a parameter set at its stage's seeds; lower-left is better on both):\n")
        L.append("![calibration pareto.png](results/calibration/pareto.png)\n")
    if cal.get("pareto"):
        L.append("| p_max | fusion | λ_B | G_s | E_s | d_s | T_0 | T | mission time (s) | last confirmation (s) | "
                 "distance (s) |")
        L.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for x in cal["pareto"]:
            L.append(f"| {x['maps.p_max']} | {x['maps.fusion']} | {x['planner.lambda_b']} | {x['pheromone.g_s']} | "
                     f"{x['pheromone.e_s']} | {x['pheromone.d_s']} | {x['pheromone.t0_s']} | {x['planner.horizon']} | "
                     f"{fmt(x['mission_time_s'])} | {fmt(x['last_confirmation_s'])} | {fmt(x['distance_rms_s'])} |")
        L.append("")
    if story:
        on, off = story["groups"]["S1_on"], story["groups"]["S1_off"]
        L.append(f"**The story of Sec. 5.1.1** (A_1 turns back over T_1 and confirms it at once; in Group B it "
                 f"does not), checked on the trajectories of {story['seeds']} runs per group at the calibrated "
                 "point (`calibrate.py --stage story`; a *visit* is a maximal run of steps with T_1 in A_1's FoV; "
                 "\"turned back and confirmed\": T_1 confirmed, credited to A_1, within 5 s of A_1's first "
                 "sight, after at least two visits):\n")
        L.append("| group | runs | A_1 turned back and confirmed | A_1 confirmed within 5 s | T_1 credited to A_1 | "
                 "median T_1 confirmation (s) | median first sight by A_1 (s) |")
        L.append("|---|---|---|---|---|---|---|")
        for lab, g in (("revisit on", on), ("revisit off", off)):
            L.append(f"| {lab} | {g['runs']} | {g['A1_turned_back_and_confirmed']} | {g['A1_confirmed_within_5s']} | "
                     f"{g['T1_credited_to_A1']} | {fmt(g['T1_median_confirmed_s'])} | "
                     f"{fmt(g['A1_median_first_sight_s'])} |")
        L.append("")
    return L


def fmt_duration(s):
    if s is None:
        return "?"
    s = int(round(s))
    h, r = divmod(s, 3600)
    m, sec = divmod(r, 60)
    return f"{h} h {m:02d} min {sec:02d} s" if h else f"{m} min {sec:02d} s"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--collect", help="reproduction folder with one experiment folder per study")
    ap.add_argument("--calibration", help="calibrate.py output folder to copy to docs/results/calibration")
    ap.add_argument("--docs", default=os.path.join(ROOT, "docs"), help="docs folder (default: this checkout's)")
    ap.add_argument("--claims", default=CLAIMS, help="claims, target times and tables (default: %(default)s)")
    ap.add_argument("--discussion", default=DISCUSSION, help="closing section, copied verbatim (default: %(default)s)")
    a = ap.parse_args(argv)
    spec = load_spec(a.claims)
    if a.collect:
        collect(a.collect, a.docs, list(spec["tables"]))
    if a.calibration:
        collect_calibration(a.calibration, a.docs)
    write_report(a.docs, spec, a.discussion)
    print(os.path.join(a.docs, "RESULTS.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
