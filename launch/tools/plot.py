#!/usr/bin/python3
"""swarm plot: figures in the style of the paper's Section 5, as PNGs in DIR/plots/.

    plot.py DIR [--times T1,T2,...] [--trail S] [--dpi 90] [--out PLOTDIR]

DIR is either
  - a run folder (swarm sim / swarm run / one run of an experiment):
      snapshots.png   the grid with the targets, the last --trail seconds of each UAV's
                      path (default 20 s; 0 = the whole path), the start poses (triangles),
                      the UAVs and the communication links at chosen times (default: when
                      each target was confirmed, else the end), like Figures 11-13, 15-17,
                      21-23, 25-27. Links: the run's links.csv (step,a,b,maintained) when
                      it has one: the links the agents kept (green dashed) and the others
                      in range (dotted); otherwise recomputed from the positions: every
                      pair within comm.range_m of config.yaml (dotted) and the minimum
                      spanning tree of those (green dashed, the MST topology of Sec. 4.3.4).
      timeseries.png  global average uncertainty (33), uncertainty deviation (35),
                      revisited rate (32), aggregated coverage (34), lambda_2 and the
                      minimum pairwise distance (Figures 14, 18-20, 24, 28-30).
      links_quality.png  from radio.csv when the run has one: shares delivered / offered,
                      losses by cause, mean SNR (log_distance) and the delay and queue
                      length, over all directed links in 1 s bins (docs/CONFIG.md).
  - an experiment folder (swarm experiment; also docs/results/<experiment>/):
      bars.png        mean of each metric of plots.bars per group with its 95% CI
                      (the AMCT figures 31-34); step-limited runs are marked
      series_<col>.png  the mean time series per group with the 95% CI band
                      (Figures 35-38), one per column of plots.series
Only summary.json and series.csv of an experiment are read, so committed results plot too.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib
import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import minimum_spanning_tree

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

# Readable in a paper at the default size: no text below 9 pt.
plt.rcParams.update({"font.size": 10, "axes.titlesize": 10, "axes.labelsize": 10, "legend.fontsize": 9,
                     "xtick.labelsize": 9, "ytick.labelsize": 9, "figure.titlesize": 11})
SMALL = 9  # annotations

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import metrics as reg  # noqa: E402
import swarmstats as st  # noqa: E402

SERIES_LABELS = {
    "avg_uncertainty": ("global average uncertainty (33)", "η̄ (-)"),
    "deviation": ("uncertainty deviation (35)", "Δη̄ (-)"),
    "coverage": ("aggregated coverage (34)", "coverage (%)"),
    "revisited_rate": ("global average revisited rate (32)", "revisited rate (%)"),
    "lambda2": ("second smallest Laplacian eigenvalue", "λ₂ (-)"),
    "lambda2_maintained": ("λ₂ of the maintained links (Figs. 24, 28)", "λ₂ (-)"),
    "deviation_literal": ("uncertainty deviation (35) as printed", "Δη̄ (-)"),
    "min_distance_m": ("minimum distance between UAVs", "distance (m)"),
    "maintained_links": ("maintained links", "links (-)"),
    "links": ("links in range", "links (-)"),
}
PERCENT = {"coverage", "revisited_rate"}


def figure(*args, **kwargs):
    """plt.subplots with constrained layout: titles, labels and outside legends fit."""
    return plt.subplots(*args, layout="constrained", **kwargs)


def save_figure(fig, path, dpi):
    """Writes and closes a figure (nothing clipped: bbox_inches='tight'); returns the path."""
    fig.savefig(path, dpi=dpi, bbox_inches="tight", pad_inches=0.05)
    plt.close(fig)
    return path


def keep_zero_visible(ax, values, bottom_at_zero=True):
    """A series that is identically zero would lie on the x axis and be hidden by it:
    the y range then starts a little below zero (and has a height if all is zero)."""
    finite = [v for v in values if v is not None and not math.isnan(v)]
    lo, hi = ax.get_ylim()
    top = max([hi] + finite) if finite else hi
    if finite and max(abs(v) for v in finite) == 0:
        top = 1.0  # nothing but zeros: a unit range, the line just above the axis
    if bottom_at_zero:
        ax.set_ylim(-0.03 * top if top > 0 else -0.03, top)


def metric_label(name):
    """'t_eta_0.1_s' -> 'time to η̄ ≤ 0.1 (s)' and so on, with the unit (the metric registry)."""
    return reg.label(name)


# --------------------------------------------------------------------------- run folder


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def read_links(run_dir):
    """The run's links.csv (step,a,b,maintained: the links between agents a and b at each
    step, maintained = 1 for the ones the agents kept) as {step: [(a, b, kept)]}, or None
    when the run has no such file."""
    path = os.path.join(run_dir, "links.csv")
    if not os.path.exists(path):
        return None
    links = {}
    for r in read_csv(path):
        links.setdefault(int(r["step"]), []).append(
            (int(r["a"]), int(r["b"]), str(r["maintained"]).strip().lower() in ("1", "true", "yes")))
    return links


def links_at(recorded, step, now, r_c):
    """The links to draw at a step, as (kept, other) lists of agent-id pairs: from the run's
    links.csv when it has one, else recomputed (the MST of the pairs within range)."""
    if recorded is not None:
        rows = recorded.get(step, [])
        return ([(a, b) for a, b, k in rows if k], [(a, b) for a, b, k in rows if not k])
    ids = [a for a, *_ in now]
    tree, in_range = mst_edges([(x, y) for _, x, y, _ in now], r_c)
    kept = [(ids[i], ids[j]) for i, j in tree]
    return kept, [(ids[i], ids[j]) for i, j in in_range if (i, j) not in tree]


def mst_edges(points, r_c):
    """The minimum spanning forest (scipy.sparse.csgraph) of the links within range,
    lengths as weights: (tree edges, all edges in range), as index pairs i < j."""
    n = len(points)
    if n < 2:
        return [], []
    p = np.asarray(points, dtype=float)
    d = np.sqrt(((p[:, None, :] - p[None, :, :]) ** 2).sum(axis=2))
    i, j = np.triu_indices(n, 1)
    keep = d[i, j] <= r_c
    in_range = [(int(a), int(b)) for a, b in zip(i[keep], j[keep])]
    # csgraph reads a zero weight as "no edge": two UAVs in one cell still get their link
    w = csr_matrix((d[i[keep], j[keep]] + 1e-9, (i[keep], j[keep])), shape=(n, n))
    t = minimum_spanning_tree(w).tocoo()
    tree = sorted((int(min(a, b)), int(max(a, b))) for a, b in zip(t.row, t.col))
    return tree, in_range


def plot_run(run_dir, out_dir, times, dpi, trail_s=20.0):
    cfg = st.load_yaml(os.path.join(run_dir, "config.yaml"))
    summary = st.read_summary(run_dir)
    traj = read_csv(os.path.join(run_dir, "trajectories.csv"))
    metrics = st.read_metrics_csv(run_dir)
    lx, ly, cs = cfg["grid"]["cells_x"], cfg["grid"]["cells_y"], float(cfg["grid"]["cell_size_m"])
    r_c = float(cfg["comm"]["range_m"])
    w, h = lx * cs, ly * cs
    dt = float(cfg["time"]["dt_s"])
    by_step = {}
    for r in traj:
        by_step.setdefault(int(r["step"]), []).append((int(r["agent"]), float(r["x_m"]), float(r["y_m"]),
                                                       float(r["heading_deg"])))
    last_step = max(by_step) if by_step else 0
    if not times:
        times = sorted({t["confirmed_s"] for t in summary.get("targets", []) if t.get("confirmed_s") is not None})
        times = times[:4] or [last_step * dt]
    files = []
    k = len(times)
    recorded = read_links(run_dir)
    fig, axes = figure(1, k, figsize=(3.4 * k + 1.6, 3.9), squeeze=False)
    agents = sorted({a for rows in by_step.values() for a, *_ in rows})
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, t in zip(axes[0], times):
        step = min(last_step, int(round(t / dt)))
        paths = {a: ([], []) for a in agents}
        first = step - int(round(trail_s / dt)) if trail_s > 0 else 0
        for s in range(max(0, first), step + 1):
            for a, x, y, _ in by_step.get(s, []):
                paths[a][0].append(x)
                paths[a][1].append(y)
        ax.set_xlim(-w / 2, w / 2)
        ax.set_ylim(-h / 2, h / 2)
        ax.set_aspect("equal")
        # labels on a few round values, the grid on every 5th cell line
        ax.xaxis.set_major_locator(MaxNLocator(5))
        ax.yaxis.set_major_locator(MaxNLocator(5))
        if lx <= 60 and ly <= 60:
            ax.set_xticks([-w / 2 + i * cs for i in range(0, lx + 1, 5)], minor=True)
            ax.set_yticks([-h / 2 + i * cs for i in range(0, ly + 1, 5)], minor=True)
            ax.grid(True, which="minor", lw=0.3, alpha=0.4)
        else:
            ax.grid(True, lw=0.3, alpha=0.4)
        for a in agents:
            c = colors[(a - 1) % len(colors)]
            ax.plot(paths[a][0], paths[a][1], "-", lw=1.0, color=c, label=f"A{a}")
            for _a, x0, y0, _h in (r for r in by_step.get(0, []) if r[0] == a):
                ax.plot(x0, y0, "^", ms=6, mfc="none", mec=c, mew=1.2)
        now = sorted(by_step.get(step, []))
        pos = {a: (x, y) for a, x, y, _ in now}
        kept, other = links_at(recorded, step, now, r_c)
        for a, b in other:
            if a in pos and b in pos:
                ax.plot([pos[a][0], pos[b][0]], [pos[a][1], pos[b][1]], ":", color="0.5", lw=0.8)
        for a, b in kept:
            if a in pos and b in pos:
                ax.plot([pos[a][0], pos[b][0]], [pos[a][1], pos[b][1]], "--", color="green", lw=1.1)
        for a, x, y, hd in now:
            c = colors[(a - 1) % len(colors)]
            ax.plot(x, y, "o", color=c, ms=5)
            ax.annotate("", xy=(x + 1.2 * cs * math.cos(math.radians(hd)), y + 1.2 * cs * math.sin(math.radians(hd))),
                        xytext=(x, y), arrowprops=dict(arrowstyle="->", color=c, lw=1))
        for tg in summary.get("targets", []):
            tx = -w / 2 + (tg["m"] - 0.5) * cs
            ty = -h / 2 + (tg["n"] - 0.5) * cs
            conf = tg.get("confirmed_s") is not None and tg["confirmed_s"] <= t + 1e-9
            ax.plot(tx, ty, "s", ms=7, mfc="red" if conf else "none", mec="red")
            ax.annotate(f"T{tg['id']}", (tx, ty), textcoords="offset points", xytext=(4, 4), fontsize=SMALL,
                        color="red")
        ax.set_title(f"t = {step * dt:.1f} s")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    # one legend for every panel, outside the axes (right of the last panel)
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color=colors[(a - 1) % len(colors)], lw=1.0, label=f"A{a}") for a in agents]
    handles += [Line2D([], [], ls="none", marker="^", mfc="none", mec="0.3", label="start"),
                Line2D([], [], ls="none", marker="s", mfc="none", mec="red", label="target"),
                Line2D([], [], ls="none", marker="s", mfc="red", mec="red", label="confirmed"),
                Line2D([], [], ls="--", color="green", label="link kept" if recorded is not None else "MST link"),
                Line2D([], [], ls=":", color="0.5", label="in range")]
    axes[0][-1].legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    trail = f"last {trail_s:g} s of each path" if trail_s > 0 else "paths"
    source = "links kept (links.csv)" if recorded is not None else f"links within R_c = {r_c:g} m"
    fig.suptitle(f"{summary.get('name')} seed {summary.get('seed')}: {trail}, targets, {source}")
    files.append(save_figure(fig, os.path.join(out_dir, "snapshots.png"), dpi))

    cols = ["avg_uncertainty", "deviation", "revisited_rate", "coverage", "lambda2", "min_distance_m"]
    fig, axes = figure(3, 2, figsize=(9, 8))
    ts = metrics["t_s"]
    for ax, c in zip(axes.flat, cols):
        ys = metrics.get(c, [])
        if c in PERCENT:
            ys = [100 * y for y in ys]
        ax.plot(ts, ys, lw=1.2, zorder=3, clip_on=False)
        title, ylab = SERIES_LABELS[c]
        ax.set_title(title)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(ylab)
        ax.grid(True, lw=0.3)
        if c == "lambda2" and metrics.get("lambda2_maintained"):
            # the paper's Figs. 24 and 28 plot the maintained topology; both are recorded
            ax.lines[-1].set_label("all links within R_c")
            ax.plot(ts, metrics["lambda2_maintained"], lw=1.0, zorder=3, clip_on=False, label="maintained links")
            ax.legend()
        if c == "min_distance_m":
            ax.axhline(cs, color="red", ls="--", lw=0.8, label=f"collision distance {cs:g} m")
            ax.legend()
        if c == "avg_uncertainty":
            thr = float(cfg["mission"]["stop_uncertainty"])
            ax.axhline(thr, color="gray", ls=":", lw=0.8, label=f"stop at η̄ ≤ {thr:g}")
            ax.legend()
        if c in ("deviation", "revisited_rate", "coverage"):
            keep_zero_visible(ax, ys)
    fig.suptitle(f"{summary.get('name')} seed {summary.get('seed')}: {summary.get('status')} at "
                 f"{summary.get('mission_time_s')} s")
    files.append(save_figure(fig, os.path.join(out_dir, "timeseries.png"), dpi))
    radio_path = os.path.join(run_dir, "radio.csv")
    if os.path.exists(radio_path):
        files.append(plot_link_quality(radio_path, summary, float(cfg["time"]["dt_s"]),
                                       os.path.join(out_dir, "links_quality.png"), dpi))
    return files


LOSS_CAUSES = ["range", "fragment", "burst", "random", "queue", "superseded", "partition", "cut", "jamming"]


def plot_link_quality(path, summary, dt, out_path, dpi, bin_s=1.0):
    """links_quality.png from radio.csv (docs/CONFIG.md, "Link statistics"), over all
    directed links in bins of bin_s: shares delivered / offered, losses by cause, the mean
    SNR (log_distance only), and the mean delay of the delivered shares with the mean
    queue length."""
    bins = {}
    for r in csv.DictReader(open(path, newline="")):
        b = bins.setdefault(int(int(r["step"]) * dt // bin_s), {
            "attempted": 0, "delivered": 0, "delay": 0, "queue": 0.0, "rows": 0, "snr": [],
            **{c: 0 for c in LOSS_CAUSES}})
        b["attempted"] += int(r["attempted"])
        b["delivered"] += int(r["delivered"])
        b["delay"] += int(r["delay_sum_steps"])
        b["queue"] += int(r["queue_shares"])
        b["rows"] += 1
        for c in LOSS_CAUSES:
            b[c] += int(r["lost_" + c])
        if r["snr_db"]:
            b["snr"].append(float(r["snr_db"]))
    keys = sorted(bins)
    ts = [k * bin_s for k in keys]
    fig, axes = figure(2, 2, figsize=(10, 7))
    ax = axes[0][0]
    ax.plot(ts, [100 * bins[k]["delivered"] / bins[k]["attempted"] if bins[k]["attempted"] else math.nan
                 for k in keys], lw=1.2)
    ax.set_title("shares delivered / offered (all directed links)")
    ax.set_ylabel("%")
    ax.set_ylim(0, 105)
    ax = axes[0][1]
    bottom = [0] * len(keys)
    for c in LOSS_CAUSES:
        ys = [bins[k][c] for k in keys]
        if any(ys):
            ax.bar(ts, ys, width=bin_s, bottom=bottom, align="edge", label=c)
            bottom = [a + b for a, b in zip(bottom, ys)]
    ax.set_title(f"shares lost per {bin_s:g} s, by cause")
    ax.set_ylabel("shares")
    if any(bottom):
        ax.legend(fontsize=7)
    ax = axes[1][0]
    if any(bins[k]["snr"] for k in keys):
        ax.plot(ts, [sum(bins[k]["snr"]) / len(bins[k]["snr"]) if bins[k]["snr"] else math.nan for k in keys], lw=1.2)
        ax.set_title("mean SNR over the links (dB)")
    else:
        ax.set_title("SNR: none (disk model)")
    ax.set_ylabel("dB")
    ax = axes[1][1]
    ax.plot(ts, [bins[k]["delay"] / bins[k]["delivered"] if bins[k]["delivered"] else math.nan for k in keys],
            lw=1.2, label="mean delay of delivered shares (steps)")
    ax.plot(ts, [bins[k]["queue"] / bins[k]["rows"] for k in keys], lw=1.0, label="mean queue length (shares)")
    ax.set_title("delay and queue")
    ax.legend(fontsize=7)
    for ax in axes.flat:
        ax.set_xlabel("t (s)")
        ax.grid(True, lw=0.3)
    fig.suptitle(f"{summary.get('name')} seed {summary.get('seed')}: link quality (radio.csv)")
    return save_figure(fig, out_path, dpi)


# --------------------------------------------------------------------------- experiment folder


def plot_experiment(exp_dir, out_dir, dpi):
    with open(os.path.join(exp_dir, "summary.json"), encoding="utf-8") as f:
        doc = json.load(f)
    exp, groups = doc["experiment"], doc["groups"]
    plots = exp.get("plots") or {}
    bars = plots.get("bars") or ["mission_time_s"]
    series_cols = plots.get("series") or exp.get("series") or []
    files = []
    name = exp["name"]
    title = exp.get("title") or name
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    params = [list(g.get("params") or {}) for g in groups]
    two_way = bool(groups) and all(len(p) == 2 for p in params) and params.count(params[0]) == len(params)

    bars = [b for b in bars if b in groups[0]["metrics"]]
    if bars:
        fig, axes = figure(1, len(bars), figsize=(max(4.0, 0.75 * len(groups) + 2) * len(bars) ** 0.8 + 1, 3.8),
                                 squeeze=False)
        for ax, m in zip(axes[0], bars):
            if two_way:  # grouped bars: first parameter on the axis, second as colours (Figure 33)
                k1, k2 = params[0]
                v1 = list(dict.fromkeys(g["params"][k1] for g in groups))
                v2 = list(dict.fromkeys(g["params"][k2] for g in groups))
                width = 0.8 / len(v2)
                for j, b in enumerate(v2):
                    xs, ys, es = [], [], []
                    for i, a in enumerate(v1):
                        g = next(g for g in groups if g["params"][k1] == a and g["params"][k2] == b)
                        d = g["metrics"][m]
                        xs.append(i - 0.4 + width * (j + 0.5))
                        ys.append(d["mean"] if d["mean"] is not None else 0)
                        es.append(d["half_width"] or 0)
                        if g["status"].get("step_limit"):
                            ax.annotate(f"{g['status']['step_limit']}×lim", (xs[-1], ys[-1] + es[-1]),
                                        ha="center", va="bottom", fontsize=SMALL, color="red")
                    ax.bar(xs, ys, width, yerr=es, capsize=3, color=colors[j % len(colors)], label=f"{k2} = {b}")
                ax.set_xticks(range(len(v1)))
                ax.set_xticklabels([f"{k1} = {a}" for a in v1])
                ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
            else:
                ys = [g["metrics"][m]["mean"] if g["metrics"][m]["mean"] is not None else 0 for g in groups]
                es = [g["metrics"][m]["half_width"] or 0 for g in groups]
                ax.bar(range(len(groups)), ys, 0.6, yerr=es, capsize=4,
                       color=[colors[i % len(colors)] for i in range(len(groups))])
                ax.set_xticks(range(len(groups)))
                ax.set_xticklabels([g["label"] for g in groups], rotation=30 if len(groups) > 4 else 0,
                                   ha="right" if len(groups) > 4 else "center")
                for i, g in enumerate(groups):
                    lim = g["status"].get("step_limit")
                    if lim:
                        ax.annotate(f"{lim} step-limited", (i, ys[i] + es[i]), ha="center", va="bottom",
                                    fontsize=SMALL, color="red")
            ax.set_ylabel(metric_label(m))
            ax.set_title(metric_label(m).split(" (")[0])
            ax.grid(True, axis="y", lw=0.3)
        fig.suptitle(f"{title}: mean and 95% CI over {groups[0]['runs']} runs per group")
        files.append(save_figure(fig, os.path.join(out_dir, "bars.png"), dpi))

    series_path = os.path.join(exp_dir, "series.csv")
    if series_cols and os.path.exists(series_path):
        rows = read_csv(series_path)
        for c in series_cols:
            if f"{c}_mean" not in rows[0]:
                continue
            fig, ax = figure(figsize=(7.4, 4.2))
            all_mu = []
            for i, g in enumerate(groups):
                gr = [r for r in rows if r["group"] == g["id"] and r[f"{c}_mean"] != ""]
                t = [float(r["t_s"]) for r in gr]
                scale = 100.0 if c in PERCENT else 1.0
                mu = [scale * float(r[f"{c}_mean"]) for r in gr]
                sd = [scale * float(r[f"{c}_sd"] or 0) for r in gr]
                n = max(1, g["runs"])
                q = st.ci_half_width(1.0, n) or 0.0  # CI half width per unit sd
                col = colors[i % len(colors)]
                ax.plot(t, mu, lw=1.3, color=col, label=g["label"], zorder=3, clip_on=False)
                all_mu += mu
                logy = c == "avg_uncertainty"
                lo = [max(m - q * s, m / 10 if logy else 0.0) for m, s in zip(mu, sd)]
                ax.fill_between(t, lo, [m + q * s for m, s in zip(mu, sd)], color=col, alpha=0.2, lw=0)
            ttl, ylab = SERIES_LABELS.get(c, (c, c))
            ax.set_xlabel("t (s)")
            ax.set_ylabel(ylab)
            ax.set_title(f"{title}\n{ttl}: mean over {groups[0]['runs']} runs, 95% CI band")
            if c == "avg_uncertainty":
                ax.set_yscale("log")
            else:
                keep_zero_visible(ax, all_mu)  # a zero series stays off the axis line
            ax.grid(True, lw=0.3)
            ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
            files.append(save_figure(fig, os.path.join(out_dir, f"series_{c}.png"), dpi))
    return files


def main(argv=None):
    ap = argparse.ArgumentParser(prog="swarm plot", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help="a run folder or an experiment folder")
    ap.add_argument("--times", metavar="T1,T2,...", help="snapshot times in s, comma separated (run folders; default: confirmations)")
    ap.add_argument("--trail", type=float, default=20.0, metavar="S",
                    help="snapshots (run folders): draw the last S seconds of each path (default 20; 0 = all)")
    ap.add_argument("--dpi", type=int, default=90, help="resolution of the PNGs in dots per inch (default 90)")
    ap.add_argument("--out", metavar="PLOTDIR", help="where the PNGs go (default DIR/plots)")
    a = ap.parse_args(argv)
    d = a.dir
    out = a.out or os.path.join(d, "plots")
    summary_path = os.path.join(d, "summary.json")
    if not os.path.exists(summary_path):
        sys.stderr.write(f"swarm plot: error: {d}: no summary.json (not a run or experiment folder)\n")
        return 2
    os.makedirs(out, exist_ok=True)
    with open(summary_path, encoding="utf-8") as f:
        doc = json.load(f)
    try:
        if "experiment" in doc:
            files = plot_experiment(d, out, a.dpi)
        else:
            times = [float(x) for x in a.times.split(",")] if a.times else None
            files = plot_run(d, out, times, a.dpi, a.trail)
    except (OSError, KeyError, ValueError) as e:
        sys.stderr.write(f"swarm plot: error: {d}: {e}\n")
        return 1
    for p in files:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
