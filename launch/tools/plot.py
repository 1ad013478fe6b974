#!/usr/bin/python3
"""swarm plot: figures in the style of the paper's Section 5, in DIR/plots/ (PNG, or PDF or
SVG with --format), or a video of a run's recorded maps.

    plot.py DIR [--times T1,T2,...] [--trail S] [--dpi 90] [--out PLOTDIR] [--format png|pdf|svg]
    plot.py RUN --video OUT.mp4 [--uav I] [--layer L] [--fps 10] [--every K] [--dpi 90]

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
Every figure takes --format (the names stay, the extension is the format's).

--video (run folders with a recording.mcap, docs/RECORDING.md): instead of the figures,
an H.264 mp4 (Debian ffmpeg) of UAV I's map L (probability, uncertainty, pheromone or
revisit) over time, one frame per K-th recorded step at --fps frames per second, with
every UAV (dot and heading; UAV I ringed in red), the links in range (dotted) and those
kept (green dashed) and the targets (squares, filled once confirmed) as recorded on /uavs.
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
                     "xtick.labelsize": 9, "ytick.labelsize": 9, "figure.titlesize": 11,
                     "svg.hashsalt": "swarmsearch"})  # SVG ids from a fixed salt: same figure, same bytes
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


FORMATS = ("png", "pdf", "svg")
# No creation date in the vector files: the same run gives the same bytes.
_NO_DATE = {"png": None, "pdf": {"CreationDate": None}, "svg": {"Date": None}}


def save_figure(fig, out_dir, name, dpi, fmt="png"):
    """Writes out_dir/name.fmt (fmt one of FORMATS; dpi sets the PNG resolution and that
    of any raster inside a PDF or SVG) and closes the figure; nothing clipped
    (bbox_inches='tight'). Returns the path."""
    if fmt not in FORMATS:
        raise ValueError(f"figure format '{fmt}' is not one of {', '.join(FORMATS)}")
    path = os.path.join(out_dir, f"{name}.{fmt}")
    fig.savefig(path, dpi=dpi, bbox_inches="tight", pad_inches=0.05, format=fmt, metadata=_NO_DATE[fmt])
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


def plot_run(run_dir, out_dir, times, dpi, trail_s=20.0, fmt="png"):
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
    files.append(save_figure(fig, out_dir, "snapshots", dpi, fmt))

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
    files.append(save_figure(fig, out_dir, "timeseries", dpi, fmt))
    radio_path = os.path.join(run_dir, "radio.csv")
    if os.path.exists(radio_path):
        files.append(plot_link_quality(radio_path, summary, float(cfg["time"]["dt_s"]),
                                       out_dir, dpi, fmt))
    return files


LOSS_CAUSES = ["range", "fragment", "burst", "random", "queue", "superseded", "partition", "cut", "jamming"]


def plot_link_quality(path, summary, dt, out_dir, dpi, fmt="png", bin_s=1.0):
    """links_quality.<fmt> from radio.csv (docs/CONFIG.md, "Link statistics"), over all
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
    return save_figure(fig, out_dir, "links_quality", dpi, fmt)


# --------------------------------------------------------------------------- experiment folder


def plot_experiment(exp_dir, out_dir, dpi, fmt="png"):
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
        files.append(save_figure(fig, out_dir, "bars", dpi, fmt))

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
            files.append(save_figure(fig, out_dir, f"series_{c}", dpi, fmt))
    return files


# --------------------------------------------------------------------------- video


LAYER_LABELS = {"probability": "target probability p (8)", "uncertainty": "uncertainty η (15)",
                "pheromone": "pheromone (17)-(19)", "revisit": "revisit switch"}


def even(n):
    """libx264 with yuv420p needs even frame sizes."""
    return int(n) // 2 * 2


def plot_video(run_dir, out_path, uav, layer, fps, every, dpi):
    """An mp4 (matplotlib's FFMpegWriter, Debian ffmpeg, H.264) of UAV uav's map of the
    layer over time from the run's recording.mcap: one frame per every-th recorded step,
    the heat map with all UAVs (dot and heading, the chosen one ringed), links in range
    (dotted) and maintained (green dashed) and the targets (filled once confirmed), as
    recorded on /uavs. Returns (path, number of frames)."""
    from matplotlib.animation import FFMpegWriter
    from matplotlib.collections import LineCollection
    import swarmrun
    run = swarmrun.load_run(run_dir)
    if run.recording is None:
        raise ValueError(f"no {swarmrun.RECORDING} (recording.enabled=false?): a video needs the recorded maps")
    if layer not in run.maps.layers:
        raise ValueError(f"layer '{layer}' not recorded (recorded: {', '.join(run.maps.layers) or 'none'})")
    if uav not in run.map_uavs:
        raise ValueError(f"UAV {uav} not recorded (recorded: {', '.join(map(str, run.map_uavs))})")
    maps = run.maps[layer][:, run.map_uavs.index(uav)]
    steps = run.map_steps
    frames = list(range(0, len(steps), every))
    meta = run.recording_metadata
    cx, cy = maps.shape[2], maps.shape[1]
    cs = float(meta.get("cell_size_m", (run.config or {}).get("grid", {}).get("cell_size_m", 1)))
    dt = float(meta.get("dt_s", (run.config or {}).get("time", {}).get("dt_s", 1)))
    w, h = cx * cs, cy * cs
    uavs, targets, links = run.uavs, run.targets, run.recorded_links
    by_step = {k: g for k, g in uavs.groupby("step")}
    tg_step = {k: g for k, g in targets.groupby("step")}
    ln_step = {k: g for k, g in links.groupby("step")}
    finite = maps[np.isfinite(maps)]
    vmax = 1.0 if layer != "pheromone" else max(1e-9, float(finite.max()) if finite.size else 1.0)
    fig, ax = plt.subplots(figsize=(6.4, 5.6), dpi=dpi)
    fig.set_size_inches(even(6.4 * dpi) / dpi, even(5.6 * dpi) / dpi)
    fig.subplots_adjust(left=0.1, right=0.9, bottom=0.09, top=0.91)
    img = ax.imshow(maps[0], origin="lower", extent=(-w / 2, w / 2, -h / 2, h / 2), vmin=0, vmax=vmax,
                    cmap="viridis", interpolation="nearest")
    fig.colorbar(img, ax=ax, fraction=0.046, pad=0.03, label=LAYER_LABELS[layer])
    in_range = LineCollection([], colors="0.85", linestyles=":", linewidths=1.0)
    kept = LineCollection([], colors="lime", linestyles="--", linewidths=1.2)
    heads = LineCollection([], colors="white", linewidths=1.2)
    ax.add_collection(in_range)
    ax.add_collection(kept)
    ax.add_collection(heads)
    dots = ax.scatter([], [], s=28, c="white", edgecolors="black", linewidths=0.6, zorder=4)
    ring = ax.scatter([], [], s=110, facecolors="none", edgecolors="red", linewidths=1.4, zorder=5)
    tgts = ax.scatter([], [], s=40, marker="s", facecolors="none", edgecolors="red", linewidths=1.2, zorder=3)
    ax.set_xlim(-w / 2, w / 2)
    ax.set_ylim(-h / 2, h / 2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    title = ax.set_title("")
    name = (run.summary or {}).get("name", os.path.basename(os.path.normpath(run_dir)))
    writer = FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"],
                          metadata={"title": f"{name} UAV {uav} {layer}"})
    with writer.saving(fig, out_path, dpi):
        for f in frames:
            k = int(steps[f])
            img.set_data(maps[f])
            now = by_step.get(k)
            pos = {}
            if now is not None:
                # /uavs heading: 0..7, east and counter-clockwise in 45 degree steps (RECORDING.md)
                pos = {int(r.id): (float(r.x), float(r.y), 45.0 * float(r.heading)) for r in now.itertuples()}
            xy = np.array([p[:2] for p in pos.values()]).reshape(-1, 2)
            dots.set_offsets(xy)
            ring.set_offsets(np.array([pos[uav][:2]]) if uav in pos else np.zeros((0, 2)))
            heads.set_segments([[(x, y), (x + 1.5 * cs * math.cos(math.radians(hd)),
                                          y + 1.5 * cs * math.sin(math.radians(hd)))] for x, y, hd in pos.values()])
            segs = {True: [], False: []}
            for r in (ln_step[k].itertuples() if k in ln_step else ()):
                if r.a in pos and r.b in pos:
                    segs[bool(r.maintained)].append([pos[r.a][:2], pos[r.b][:2]])
            kept.set_segments(segs[True])
            in_range.set_segments(segs[False])
            tg = tg_step.get(k)
            if tg is not None and len(tg):
                tgts.set_offsets(np.column_stack([-w / 2 + (tg.m.to_numpy() - 0.5) * cs,
                                                  -h / 2 + (tg.n.to_numpy() - 0.5) * cs]))
                tgts.set_facecolors(["red" if c else "none" for c in tg.confirmed])
            else:
                tgts.set_offsets(np.zeros((0, 2)))
            title.set_text(f"{name}: UAV {uav}, {layer}, step {k}, t = {k * dt:.1f} s")
            writer.grab_frame()
    plt.close(fig)
    return out_path, len(frames)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="swarm plot", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help="a run folder or an experiment folder")
    ap.add_argument("--times", metavar="T1,T2,...", help="snapshot times in s, comma separated (run folders; default: confirmations)")
    ap.add_argument("--trail", type=float, default=20.0, metavar="S",
                    help="snapshots (run folders): draw the last S seconds of each path (default 20; 0 = all)")
    ap.add_argument("--dpi", type=int, default=90, help="resolution of the PNGs, of rasters in PDF/SVG and of the video in dots per inch (default 90)")
    ap.add_argument("--out", metavar="PLOTDIR", help="where the figures go (default DIR/plots)")
    ap.add_argument("--format", choices=FORMATS, default="png", dest="fmt",
                    help="file format of every figure: png (default), pdf or svg (vector)")
    v = ap.add_argument_group("video (run folders with a recording.mcap): instead of the figures")
    v.add_argument("--video", metavar="OUT.mp4", help="write an H.264 animation of one UAV's map over time")
    v.add_argument("--uav", type=int, default=1, help="whose map (default 1)")
    v.add_argument("--layer", choices=("probability", "uncertainty", "pheromone", "revisit"), default="probability",
                   help="which map (default probability)")
    v.add_argument("--fps", type=float, default=10.0, help="frames per second (default 10)")
    v.add_argument("--every", type=int, default=1, metavar="K", help="one frame per K recorded steps (default 1)")
    a = ap.parse_args(argv)
    if a.every < 1 or a.fps <= 0:
        ap.error("--every must be >= 1 and --fps > 0")
    d = a.dir
    out = a.out or os.path.join(d, "plots")
    summary_path = os.path.join(d, "summary.json")
    if not os.path.exists(summary_path):
        sys.stderr.write(f"swarm plot: error: {d}: no summary.json (not a run or experiment folder)\n")
        return 2
    with open(summary_path, encoding="utf-8") as f:
        doc = json.load(f)
    if a.video and "experiment" in doc:
        sys.stderr.write(f"swarm plot: error: {d}: --video needs a run folder, this is an experiment folder\n")
        return 2
    import mcapread
    try:
        if a.video:
            path, n = plot_video(d, a.video, a.uav, a.layer, a.fps, a.every, a.dpi)
            print(path)
            return 0
        os.makedirs(out, exist_ok=True)
        if "experiment" in doc:
            files = plot_experiment(d, out, a.dpi, a.fmt)
        else:
            times = [float(x) for x in a.times.split(",")] if a.times else None
            files = plot_run(d, out, times, a.dpi, a.trail, a.fmt)
    except (OSError, KeyError, ValueError, mcapread.McapError) as e:
        sys.stderr.write(f"swarm plot: error: {d}: {e}\n")
        return 1
    for p in files:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
