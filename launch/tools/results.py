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
Without --collect only the committed files are read, so RESULTS.md can be regenerated
from the repository alone. Every claim of the paper's Section 5 is one row: the claim,
our measured effect with its 95% CI, and whether it holds.
"""
import argparse
import json
import math
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import swarmstats as st  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
EXPERIMENTS = ["s51_revisit", "s51b_revisit_weight", "s52_topology", "s53_uavs", "s54_sensing", "s55_sensor", "s56_range",
               "s57_cooperation"]

# The paper's target confirmation times (Sec. 5.1.1, 5.1.2, 5.2.1, 5.2.2), in s.
PAPER_TIMES = {
    ("s51_revisit", "A_revisit_on"): {"T1": 1.4, "T2": 7.7, "T3": 18.2},
    ("s51_revisit", "B_revisit_off"): {"T2": 6.9, "T3": 30.2, "T1": 33.2},
    ("s52_topology", "A_MST"): {"T1": 1.4, "T2": 8.9, "T3": 19.4},
    ("s52_topology", "B_full"): {"T2": 9.2, "T1": 27.9, "T3": 56.0},
}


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


def welch(a, b):
    """Difference of means a - b with its 95% CI (Welch), or None."""
    if not a or not b or a.get("n", 0) < 2 or b.get("n", 0) < 2 or a["sd"] is None or b["sd"] is None:
        return None
    va, vb = a["sd"] ** 2 / a["n"], b["sd"] ** 2 / b["n"]
    diff = a["mean"] - b["mean"]
    se = math.sqrt(va + vb)
    if se == 0:
        return {"diff": diff, "lo": diff, "hi": diff}
    df = (va + vb) ** 2 / ((va ** 2 / (a["n"] - 1) if va else 0) + (vb ** 2 / (b["n"] - 1) if vb else 0))
    h = st.t_quantile(0.975, df) * se
    return {"diff": diff, "lo": diff - h, "hi": diff + h}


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


def load(docs):
    data = {}
    for e in EXPERIMENTS:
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


def collect(repro, docs):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import plot
    for e in EXPERIMENTS:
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
        if e in ("s51_revisit", "s52_topology"):
            with open(os.path.join(src, "summary.json"), encoding="utf-8") as f:
                groups = [g["id"] for g in json.load(f)["groups"]]
            for g in groups:
                run = os.path.join(src, "runs", g, "seed1")
                out = os.path.join(dst, "plots", f"run_{g}_seed1")
                plot.main([run, "--dpi", "80", "--out", out])
    if os.path.exists(os.path.join(repro, "reproduction.json")):
        shutil.copyfile(os.path.join(repro, "reproduction.json"), os.path.join(docs, "results", "reproduction.json"))


# --------------------------------------------------------------------------- claims


def claims(data):
    rows = []

    def add(sec, claim, measured, verdict):
        rows.append((sec, claim, measured, verdict))

    e = "s51_revisit"
    if e in data:
        a, b = "A_revisit_on", "B_revisit_off"
        w = welch(M(data, e, a, "last_confirmation_s"), M(data, e, b, "last_confirmation_s"))
        ua, ub = M(data, e, a, "unconfirmed_targets"), M(data, e, b, "unconfirmed_targets")
        na, nb = data[e]["groups"][a]["runs"], data[e]["groups"][b]["runs"]
        add("5.1", "The controllable revisit confirms the targets sooner (Figs. 11-17)",
            f"last confirmation on − off = {diff_text(w, 's')}; unconfirmed targets at mission end: "
            f"{round(ua['mean'] * na)} (on) vs {round(ub['mean'] * nb)} (off) in {na} runs each", VERDICT[direction(w, -1)])
        for m, what in (("mission_time_s", "mission time (η̄ ≤ 0.01)"), ("t_eta_0.1_s", "time to η̄ ≤ 0.1")):
            w = welch(M(data, e, a, m), M(data, e, b, m))
            add("5.1", f"The revisit makes the global average uncertainty fall to 0 faster (Fig. 20): {what}",
                f"on − off = {diff_text(w, 's')} (on {mci(M(data, e, a, m), 's')}, off {mci(M(data, e, b, m), 's')})",
                VERDICT[direction(w, -1)])
        e2 = "s51b_revisit_weight"
        if e2 in data:
            # Ours: is there a lambda_B that gives both? Every lambda_B > 0 against lambda_B = 0
            # (which flies exactly as revisit off).
            base = "lambda_B=0"
            others = [g for g in data[e2]["groups"] if g != base]
            parts, both = [], []
            for g in others:
                wc = welch(M(data, e2, g, "last_confirmation_s"), M(data, e2, base, "last_confirmation_s"))
                wm = welch(M(data, e2, g, "mission_time_s"), M(data, e2, base, "mission_time_s"))
                parts.append(f"{data[e2]['groups'][g]['label']}: confirmation {diff_text(wc, 's')}, "
                             f"mission {diff_text(wm, 's')}")
                both.append(direction(wc, -1) == "yes" and direction(wm, -1) == "yes")
            add("5.1", "(ours) Is there a weight λ_B of the pheromone reward for which the revisit gives both? "
                       "Each λ_B against λ_B = 0 (= revisit off)",
                "; ".join(parts),
                "**yes** for " + ", ".join(g for g, ok in zip(others, both) if ok) if any(both) else
                "**no**: every λ_B > 0 confirms sooner and ends the mission later")
        w = welch(M(data, e, a, "revisited_rate_mean"), M(data, e, b, "revisited_rate_mean"))
        add("5.1", "The revisited rate (32) is higher with the revisit (Fig. 19)",
            f"mean over the mission, on − off = {diff_text(w, '%')}", VERDICT[direction(w, +1)])
        parts, total, s1 = [], 0, 0
        for ex, gs in ((e, (a, b)), ("s52_topology", ("A_MST", "B_full"))):
            for g in gs:
                d = M(data, ex, g, "collisions")
                if d is None:
                    continue
                n = data[ex]["groups"][g]["runs"]
                k = round(d["mean"] * n)
                total += k
                s1 += k if ex == e else 0
                parts.append(f"{data[ex]['groups'][g]['label']} ({'S1' if ex == e else 'S2'}): {k} in {n} runs")
        dmin = min((M(data, e, g, "min_distance_m") or {"mean": 0})["mean"] for g in (a, b))
        add("5.1", "Collision avoidance: two UAVs are never in the same cell (Figs. 14, 18)",
            "collision events: " + "; ".join(parts) + f". Scenario 1 mean per-run minimum distance ≥ {fmt(dmin)} m",
            "**holds**" if total == 0 else (("**holds** in Scenario 1; " if s1 == 0 else "**does not hold** in Scenario 1; ")
                                             + "not in every Scenario 2 run (see the counts)"))
    e = "s52_topology"
    if e in data:
        a, b = "A_MST", "B_full"
        for t in (20, 40, 60):
            m = f"coverage_at_{t}s"
            w = welch(M(data, e, a, m), M(data, e, b, m))
            add("5.2", f"MST reaches a higher aggregated coverage (34) than the full topology at R_c = 1000 m "
                       f"(Fig. 29), t = {t} s",
                f"MST − full = {diff_text(w, '%')} (MST {mci(M(data, e, a, m), '%')}, full {mci(M(data, e, b, m), '%')})",
                VERDICT[direction(w, +1)])
        w = welch(M(data, e, a, "mission_time_s"), M(data, e, b, "mission_time_s"))
        add("5.2", "MST maps converge faster than with the full topology (Fig. 30): mission time",
            f"MST − full = {diff_text(w, 's')}", VERDICT[direction(w, -1)])
        sd = [M(data, e, g, "steps_disconnected") for g in (a, b)]
        ok = all(x and x["mean"] == 0 for x in sd)
        add("5.2", "λ₂ stays > 0: connectivity is maintained (Figs. 24, 28)",
            f"steps with λ₂ = 0 per run: MST {mci(sd[0])}, full {mci(sd[1])}", "**holds**" if ok else "**does not hold**")

    def trend(e, order, claim, want, sec, flat_last=False, short=None):
        """'decreases with X' holds when first -> last is significant in that direction and every
        adjacent step of the means goes that way; the adjacent steps' significance is listed."""
        if e not in data or any(g not in data[e]["groups"] for g in order):
            return
        ms = [M(data, e, g, "mission_time_s") for g in order]
        labels = short or [data[e]["groups"][g]["label"] for g in order]
        steps, verdicts = [], []
        for i in range(len(order) - 1):
            w = welch(ms[i + 1], ms[i])
            verdicts.append(direction(w, want))
            steps.append(f"{labels[i]}→{labels[i + 1]}: {diff_text(w, 's')}")
        overall = direction(welch(ms[-1], ms[0]), want)
        signs = [(ms[i + 1]["mean"] - ms[i]["mean"]) * want > 0 for i in range(len(ms) - 1)]
        body = signs[:-1] if flat_last else signs
        lim = [data[e]["groups"][g]["status"].get("step_limit", 0) for g in order]
        values = ", ".join(f"{lab}: {mci(m, 's')}" + (f" ({k} step-limited)" if k else "")
                           for lab, m, k in zip(labels, ms, lim))
        if overall == "yes" and all(body):
            verdict = "**holds**"
        elif overall == "opposite":
            verdict = "**does not hold** (opposite trend)"
        elif overall == "yes":
            verdict = "partly (overall yes, not monotone)"
        else:
            verdict = "**does not hold** (first vs last n.s.)"
        verdict += f"; adjacent steps significant: {sum(v == 'yes' for v in verdicts)} of {len(verdicts)}"
        if flat_last:
            verdict += "; flattens at the end: " + ("yes (last step n.s.)" if verdicts[-1] != "yes" else "no")
        add(sec, claim, f"AMCT {values}; steps {'; '.join(steps)}", verdict)

    trend("s53_uavs", ["N=5", "N=6", "N=7"], "AMCT decreases with the number of UAVs N (Fig. 31, η̄ ≤ 0.01)", -1, "5.3")
    trend("s54_sensing", ["R_s=20", "R_s=60", "R_s=100"], "AMCT decreases with the sensing radius R_s (Fig. 32, η̄ ≤ 0.1)",
          -1, "5.4")
    e = "s55_sensor"
    if e in data:
        for pf in ("0.2", "0.3", "0.4"):
            trend(e, [f"p_d=0.6_p_f={pf}", f"p_d=0.7_p_f={pf}", f"p_d=0.9_p_f={pf}"],
                  f"AMCT decreases with p_d at p_f = {pf} (Fig. 33, η̄ ≤ 0.01)", -1, "5.5",
                  short=["p_d=0.6", "p_d=0.7", "p_d=0.9"])
        for pd in ("0.6", "0.7", "0.9"):
            trend(e, [f"p_d={pd}_p_f=0.2", f"p_d={pd}_p_f=0.3", f"p_d={pd}_p_f=0.4"],
                  f"AMCT increases with p_f at p_d = {pd} (Fig. 33)", +1, "5.5",
                  short=["p_f=0.2", "p_f=0.3", "p_f=0.4"])
    trend("s56_range", ["R_c=800", "R_c=1000", "R_c=1200", "R_c=1500", "R_c=1800"],
          "AMCT decreases with R_c over the paper's ranges 800-1800 m (Fig. 34, η̄ ≤ 0.1)", -1, "5.6")
    e = "s56_range"
    beyond = ["R_c=1800", "R_c=2400", "R_c=3000", "R_c=4000"]
    if e in data and all(g in data[e]["groups"] for g in beyond):
        # Flat = the last steps, where R_c no longer binds (>= the diagonal, 2828 m), are
        # not significant, while the steps below are.
        ms = [M(data, e, g, "mission_time_s") for g in beyond]
        ws = [welch(ms[i + 1], ms[i]) for i in range(len(ms) - 1)]
        steps = [f"{a}→{b}: {diff_text(w, 's')}" for a, b, w in zip(beyond, beyond[1:], ws)]
        last = direction(ws[-1], -1)
        verdict = ("**holds** (3000→4000 m n.s.)" if last == "n.s." else
                   "**does not hold** (3000→4000 m still " + ("lower" if last == "yes" else "higher") + ")")
        add("5.6", "AMCT is essentially unchanged once R_c no longer binds (Fig. 34); ranges beyond the "
                   "region's diagonal (2828 m) are ours",
            "AMCT " + ", ".join(f"{g}: {mci(m, 's')}" for g, m in zip(beyond, ms)) + "; steps " + "; ".join(steps),
            verdict)
    e = "s56_range"
    if e in data:
        order = ["R_c=800", "R_c=1000", "R_c=1200", "R_c=1500", "R_c=1800"]
        ds = [M(data, e, g, "deviation_mean") for g in order]
        w = welch(ds[-1], ds[0])
        add("5.6", "The larger R_c, the faster the deviation (35) falls to 0 (Fig. 36): mean deviation over the mission",
            ", ".join(f"{g}: {mci(d)}" for g, d in zip(order, ds)) + f"; 1800 − 800 = {diff_text(w)}",
            VERDICT[direction(w, -1)])
    e = "s57_cooperation"
    if e in data:
        a, b = "A_uncooperative", "B_cooperative"
        w = welch(M(data, e, b, "mission_time_s"), M(data, e, a, "mission_time_s"))
        add("5.7", "Cooperative map merging converges faster than uncooperative maps (Fig. 37): mission time (η̄ ≤ 0.1)",
            f"cooperative − uncooperative = {diff_text(w, 's')} (coop {mci(M(data, e, b, 'mission_time_s'), 's')}, "
            f"uncoop {mci(M(data, e, a, 'mission_time_s'), 's')})", VERDICT[direction(w, -1)])
        w = welch(M(data, e, b, "deviation_mean"), M(data, e, a, "deviation_mean"))
        fd = M(data, e, b, "final_deviation")
        fa = M(data, e, a, "final_deviation")
        add("5.7", "With cooperation the deviation (35) goes to 0; without, it does not (Fig. 38)",
            f"mean deviation coop − uncoop = {diff_text(w)}; at mission end: coop {mci(fd)}, uncoop {mci(fa)}",
            VERDICT[direction(w, -1)] + ("; final deviation ≈ 0: yes" if fd and fd["mean"] is not None
                                           and fd["mean"] < 0.01 else "; final deviation ≈ 0: no"))
    return rows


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
                cells.append(mci(d, st.metric_unit(m)) + (f" (n={d['n']})" if d["n"] != g["runs"] else ""))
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


STUDY_METRICS = {
    "s51_revisit": ["confirm_T1_s", "confirm_T2_s", "confirm_T3_s", "unconfirmed_targets", "last_confirmation_s",
                    "mission_time_s", "t_eta_0.1_s", "revisited_rate_mean", "collisions"],
    "s51b_revisit_weight": ["last_confirmation_s", "unconfirmed_targets", "mission_time_s", "t_eta_0.1_s"],
    "s52_topology": ["coverage_at_20s", "coverage_at_40s", "coverage_at_60s", "last_confirmation_s",
                     "mission_time_s", "steps_disconnected", "min_lambda2", "collisions"],
    "s53_uavs": ["mission_time_s", "last_confirmation_s", "t_eta_0.1_s"],
    "s54_sensing": ["mission_time_s", "last_confirmation_s", "t_eta_0.5_s"],
    "s55_sensor": ["mission_time_s", "last_confirmation_s", "t_eta_0.1_s", "false_confirmations"],
    "s56_range": ["mission_time_s", "deviation_mean", "final_deviation", "t_dev_0.01_s", "steps_disconnected"],
    "s57_cooperation": ["mission_time_s", "uncertainty_at_60s", "deviation_mean", "final_deviation",
                        "t_dev_0.01_s"],
}


def write_report(docs):
    data = load(docs)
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
             "`launch/tools/swarmstats.py` (`METRIC_HELP`), also in each `summary.json`.\n")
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
             "# ... s51b_revisit_weight s52_topology s53_uavs s54_sensing s55_sensor s56_range s57_cooperation, then:\n"
             "launch/tools/results.py --collect runs/repro      # copy summaries + figures to docs/results, write this file\n"
             "launch/swarm plot runs/repro/s51_revisit/runs/A_revisit_on/seed1   # any run folder\n```\n")
    # claims
    L.append("## The claims of Section 5\n")
    L.append("| Sec. | paper's claim | our measurement (95% CI) | verdict |")
    L.append("|---|---|---|---|")
    for sec, claim, meas, verdict in claims(data):
        L.append(f"| {sec} | {claim} | {meas} | {verdict} |")
    L.append("")
    # target times
    L.append("## Target confirmation times, Scenarios 1 and 2\n")
    L.append("The paper reports one run per group (Sec. 5.1.1, 5.1.2, 5.2.1, 5.2.2); we report the mean over "
             "our seeds (the placement is Tables 1-2, so the seeds vary only the sensor draws) with its 95% CI, "
             "over the runs in which the target was confirmed before the mission ended (n).\n")
    L.append("| scenario, group | target | paper (s) | ours: mean [95% CI] (s) | n confirmed / runs |")
    L.append("|---|---|---|---|---|")
    for (e, g), times in PAPER_TIMES.items():
        if e not in data or g not in data[e]["groups"]:
            continue
        gr = data[e]["groups"][g]
        for tname, tp in times.items():
            d = gr["metrics"].get(f"confirm_{tname}_s")
            L.append(f"| {'Scenario 1' if e == 's51_revisit' else 'Scenario 2'}, {gr['label']} | {tname} | {tp} | "
                     f"{mci(d)} | {d['n'] if d else 0} / {gr['runs']} |")
    L.append("")
    # studies
    for e in EXPERIMENTS:
        if e not in data:
            L.append(f"## {e}\n\nNo committed summary yet (docs/results/{e}/).\n")
            continue
        doc = data[e]["doc"]["experiment"]
        L.append(f"## {doc.get('title') or e}\n")
        L.append(f"Experiment file `launch/experiments/{e}.yaml`, base scenario `{doc['scenario']}`, "
                 f"common overrides `{' '.join(doc.get('set') or []) or '–'}`, {doc['runs']} runs per group. "
                 f"Full table: [`results/{e}/summary.csv`](results/{e}/summary.csv).\n")
        L.append(group_table(data, e, [m for m in STUDY_METRICS[e] if m in doc["metrics"]]))
        L.append("")
        fig = figures(docs, e)
        if fig:
            L.append(fig + "\n")
    L.append(DISCUSSION)
    text = "\n".join(L) + "\n"
    with open(os.path.join(docs, "RESULTS.md"), "w", encoding="utf-8") as f:
        f.write(text)
    return text


def fmt_duration(s):
    if s is None:
        return "?"
    s = int(round(s))
    h, r = divmod(s, 3600)
    m, sec = divmod(r, 60)
    return f"{h} h {m:02d} min {sec:02d} s" if h else f"{m} min {sec:02d} s"


DISCUSSION = """## Where we disagree with the paper, and why

**The fusion (13) divides each observation by N.** On a fully connected team (Scenarios
1, 3, 4, 5; R_c = 4000 m) fusion (13) with w_ij = 1/N makes every map the team average
of the H_j, so one observation moves every map by v/N (Theorem 3: Q/m → a/N). With
p_max = 0.9 (our choice, the paper gives none) a target needs about 11 fused
observations instead of 2.8 (docs/CONFIG.md, "Choosing p_max, p_min, K_η"). The paper's
Scenario 1 confirmation of T1 after 1.4 s (14 steps, one pass of A_1 over the cell) is
consistent with the single-UAV bound of Theorem 2, not with the fused one; we cannot
reproduce confirmation times that short with the literal fusion, and our confirmations
come tens of seconds later. All absolute times (confirmations, AMCT) are therefore
longer than the paper's; the comparisons between groups are what we test. The
evidence-preserving option `maps.fusion: evidence` (docs/CONFIG.md; ours, not the
paper's) removes the factor N. This reproduction uses
the paper's literal (13); measuring the option is one more group in an experiment file
(`set: [maps.fusion=evidence]`).

**Revisit vs global uncertainty (Sec. 5.1).** The revisit mechanism pulls the UAVs back
to cells with 0.5 < p < p_max (Case 1) and to stale uncertain cells (Case 2). That is
what confirms the targets sooner. The same flight time is not spent on never-seen cells,
and after a false alarm (p_f = 0.3) many empty cells qualify for Case 1 for a while, so
the global average uncertainty (33) falls *slower* with the revisit than without: the
claim of Fig. 20 does not hold with our defaults (both the time to η̄ ≤ 0.1 and the
mission time are significantly longer with the revisit), while the claim of Figs. 11-17
(targets confirmed sooner, and far fewer left unconfirmed at the end) holds clearly. The
revisited-rate claim (Fig. 19) holds trivially: with the revisit off no cell is ever
switched on, so the rate is 0 by construction. We report this as measured and did
not tune λ_B, G_s, E_s, d_s or T_0 to make it hold (the paper gives none of them; our
values are in docs/CONFIG.md). The sweep of λ_B (`s51b_revisit_weight`, ours, 100 runs
per value) shows it is a trade-off, not a matter of the weight: λ_B = 0 flies exactly as
revisit off; every λ_B > 0 confirms the targets sooner and ends the mission later, both
growing with λ_B (at λ_B = 0.05: 16 s sooner, 0.8 s later). Each observation spent on a
Case 1 cell is one not spent on a fresh cell, which lowers (33) about 30 times more
(docs/STUDIES.md); with a fixed FoV per step the revisit can move the team's
observations but not add to them, and Theorem 3 ties the speed to their rate.

**Collisions in Scenario 2, full topology.** The planner's first-move rule and the
pairwise safety game (docs/CONFIG.md) avoid every collision in Scenario 1 and with MST,
but the fully connected topology at R_c = 1000 m keeps all four UAVs inside the
intersection of six link disks; there, a few runs end up with two UAVs in one cell (see
the collision row). The game is pairwise, and a move that stays in all disks and avoids
every neighbour does not always exist; the planner then takes the least-violating move
and reports `infeasible` (seed 29 of Group B: A_2 and A_4 meet in the corner cell
(50, 47) at t = 66.4 s, both with `infeasible` plans in the steps before). The paper
shows its collision claim for Scenario 1 only (Figs. 14, 18).

**Communication range (Sec. 5.6).** Over the paper's ranges (800-1800 m) the AMCT falls
at every step, by less and less, and the last of them (1500 → 1800 m) is still
significant with 100 runs: the region's diagonal is 2.83 km, so at 1800 m the range still
binds in some runs (the start graph and λ₂ show it). The paper's "essentially unchanged
once R_c is large enough" is therefore tested on ranges of ours beyond the diagonal
(2400, 3000, 4000 m): there the curve is flat, and at 3000 and 4000 m the missions are
the same run for run, because no disk (26) and no potential (28) ever binds.

**Uncooperative maps (Sec. 5.7).** Without fusion each map moves by the full v per
observation instead of v/N, so a map confirms cells after fewer looks of its own UAV, and
false alarms confirm empty cells in individual maps far more often (the false
confirmation count of Group A). The mission still ends later, because each of the N maps
has to see the whole region itself.

**Revisited rate (32).** Our rate is small on average (around 1%) with spikes, where
the paper's Fig. 19 shows values near 100% at moments: ε_{i,k} counts every switched-on
cell of the map, which after false alarms includes many cells far from the UAV; the paper
does not say how ε is counted.

**Scenario 2 (MST vs full).** Our MST is the distributed local MST (LMST, docs/CONFIG.md),
the paper's is not specified; the potential field (28) is made infeasible beyond R_c/2
(the printed one lets paths jump the barrier). Both change how much freedom each
topology leaves, hence the size of the coverage difference.

**Random scenarios (Sec. 5.3-5.7).** The paper does not say how the random starts are
drawn; ours are uniform cells and headings, rejected unless viable, two cells apart and
connected within R_c. Scenario 7 has no range in the paper; we use R_c = 1000 m and
N = 4, so that maps can disagree. The threshold 0.1 of Sec. 5.4/5.6 and 0.01 of Sec.
5.3/5.5 are the paper's; p_d = 0.6 with p_f = 0.4 gains so little per observation that
those missions take about 1000 s.

**Step limits.** time.max_steps is set per experiment so that runs complete; every table
shows the step-limited count of each group, and a step-limited run counts its last time
(a lower bound) in the mission time.
"""


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--collect", help="reproduction folder with one experiment folder per study")
    ap.add_argument("--docs", default=os.path.join(ROOT, "docs"))
    a = ap.parse_args(argv)
    if a.collect:
        collect(a.collect, a.docs)
    write_report(a.docs)
    print(os.path.join(a.docs, "RESULTS.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
