"""The metric registry: every per-run metric of the experiment tools, in one place.

Each metric family has a name pattern (a parameter such as the time T or the threshold x
in the name), a unit, a help text (written into every summary.json), a label (axes of
`swarm plot`) and the function that computes it from one run (its summary.json as a dict
and its metrics.csv as columns). experiment.py, results.py, plot.py and seed_study.py ask
this module, and nothing else, what a metric is.

    lookup(name) -> (Metric, parameter or None), or KeyError
    is_metric(name), unit(name), help_text(name), label(name), family(name)
    compute(summary, columns, names) -> {name: float}   (NaN = not defined for this run)
"""
import math
import re
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np


@dataclass(frozen=True)
class Metric:
    key: str          # the family as written in the docs: 't_eta_<x>_s'
    pattern: str      # full-match regex of the names; group 1 = the parameter, if any
    unit: str         # 's', '%', 'm', 'B' (bytes) or ''
    help: str
    label: str        # axis label; '{}' is replaced by the parameter
    compute: Callable  # (Run, parameter string or None) -> float


class Run:
    """One run's data as the metric functions see it."""

    def __init__(self, summary, columns):
        self.s = summary
        self.ts = np.asarray(columns.get("t_s", []), dtype=float)
        self.eta = np.asarray(columns.get("avg_uncertainty", []), dtype=float)
        self.dev = np.asarray(columns.get("deviation", []), dtype=float)
        self.cov = np.asarray(columns.get("coverage", []), dtype=float)
        self.rev = np.asarray(columns.get("revisited_rate", []), dtype=float)
        self.dt = float(self.ts[1] - self.ts[0]) if len(self.ts) > 1 else 0.1
        mt = summary.get("mission_time_s")
        self.end = mt if mt is not None else (float(self.ts[-1]) if len(self.ts) else 0.0)
        self.targets = summary.get("targets", [])


def value_at(ts, xs, t):
    """Value of a step series at time t; before the start the first, after the end the last value."""
    if len(xs) == 0:
        return math.nan
    if t <= ts[0]:
        return float(xs[0])
    dt = ts[1] - ts[0] if len(ts) > 1 else 1.0
    i = int(round((t - ts[0]) / dt))
    return float(xs[min(i, len(xs) - 1)])


def _first_le(ts, xs, x, start=0):
    hits = np.flatnonzero(np.asarray(xs[start:]) <= x)
    return float(ts[start + hits[0]]) if len(hits) else math.nan


def _mean(xs):
    # math.fsum: the exactly rounded sum, as the committed summaries were computed
    return math.fsum(xs) / len(xs) if len(xs) else math.nan


def _target_time(r, p, key):
    t = next((t for t in r.targets if t.get("id") == int(p)), None)
    return t[key] if t is not None and t.get(key) is not None else math.nan


def _last_confirmation(r, _):
    conf = [t.get("confirmed_s") for t in r.targets]
    return max((c if c is not None else r.end) for c in conf) if conf else 0.0


def _t_dev(r, p):
    peak = int(np.argmax(r.dev)) if len(r.dev) else 0
    return _first_le(r.ts, r.dev, float(p), peak)


def _revisited_rate_until(r, p):
    k = max(1, int(round(float(p) / r.dt)))
    return 100.0 * _mean(r.rev[:k]) if len(r.rev) else math.nan


def _eta_auc(r, p):
    k = int(round(float(p) / r.dt))
    if not len(r.eta):
        return 0.0
    # a finished run keeps its final value up to T
    vals = np.concatenate([r.eta[:k], np.full(max(0, k - len(r.eta)), r.eta[-1])])
    return math.fsum(vals) * r.dt


def _t_reconverge(r, p):
    """Seconds from t = b until the deviation (35) is <= x again (parameter 'b_x'); NaN if never."""
    b, x = (float(v) for v in p.split("_"))
    start = int(np.searchsorted(r.ts, b - 1e-9))
    t = _first_le(r.ts, r.dev, x, start)
    return t - b if not math.isnan(t) else math.nan


def _radio(name):
    return lambda r, _: float((r.s.get("radio") or {}).get(name) or 0.0)


def _radio_delivered_pct(r, _):
    radio = r.s.get("radio") or {}
    return 100.0 * radio.get("delivered", 0) / radio["attempted"] if radio.get("attempted") else math.nan


def _radio_bytes_per_step(r, _):
    radio = r.s.get("radio") or {}
    steps = r.s.get("steps") or 0
    return float(radio.get("bytes_sent", 0)) / steps if steps else math.nan


def _summary_value(name):
    def f(r, _):
        x = r.s.get(name)
        return float(x) if x is not None else math.nan
    return f


def _summary_count(name):
    return lambda r, _: float(r.s.get(name, 0))


_NUM = r"([0-9.eE-]+)"
_POS = r"([0-9.]+)"

REGISTRY = [
    Metric("mission_time_s", r"mission_time_s", "s",
           "mission time: first t with global average uncertainty (33) <= mission.stop_uncertainty "
           "(the paper's mission completion time; its mean is the AMCT). A run stopped by "
           "time.max_steps counts its last time (a lower bound); the step-limit count is reported",
           "mission completion time", lambda r, _: r.end),
    Metric("completed", r"completed", "", "1 if the mission completed, 0 if it hit time.max_steps",
           "completed missions", lambda r, _: 1.0 if r.s.get("status") == "complete" else 0.0),
    Metric("last_confirmation_s", r"last_confirmation_s", "s",
           "time the last target was confirmed (an unconfirmed target counts the run's end)",
           "last target confirmed", _last_confirmation),
    Metric("unconfirmed_targets", r"unconfirmed_targets", "", "targets never confirmed during the run",
           "unconfirmed targets", lambda r, _: float(sum(t.get("confirmed_s") is None for t in r.targets))),
    Metric("confirm_T<j>_s", r"confirm_T(\d+)_s", "s",
           "time target T_j was first confirmed (p >= p_max in some map); unconfirmed runs are left out (see n)",
           "confirmation of T{}", lambda r, p: _target_time(r, p, "confirmed_s")),
    Metric("detect_T<j>_s", r"detect_T(\d+)_s", "s", "time target T_j was first detected",
           "first detection of T{}", lambda r, p: _target_time(r, p, "first_detection_s")),
    Metric("t_eta_<x>_s", rf"t_eta_{_NUM}_s", "s",
           "first time the global average uncertainty (33) is <= x; runs that never get there are left out (see n)",
           "time to η̄ ≤ {}", lambda r, p: _first_le(r.ts, r.eta, float(p))),
    Metric("coverage_at_<T>s", rf"coverage_at_{_POS}s", "%",
           "aggregated coverage (34) at t = T s, in % (a finished run keeps its final value)",
           "coverage at t = {} s", lambda r, p: 100.0 * value_at(r.ts, r.cov, float(p))),
    Metric("uncertainty_at_<T>s", rf"uncertainty_at_{_POS}s", "", "global average uncertainty (33) at t = T s",
           "η̄ at t = {} s", lambda r, p: value_at(r.ts, r.eta, float(p))),
    Metric("deviation_at_<T>s", rf"deviation_at_{_POS}s", "",
           "uncertainty deviation (35, per-cell team mean) at t = T s",
           "Δη̄ at t = {} s", lambda r, p: value_at(r.ts, r.dev, float(p))),
    Metric("t_dev_<x>_s", rf"t_dev_{_NUM}_s", "s", "first time after its peak that the deviation (35) is <= x",
           "time to Δη̄ ≤ {} after its peak", _t_dev),
    Metric("final_coverage", r"final_coverage", "%", "aggregated coverage (34) at the end of the run, in %",
           "final coverage", lambda r, _: 100.0 * (r.s.get("final_coverage") or 0.0)),
    Metric("revisited_rate_mean", r"revisited_rate_mean", "%",
           "global average revisited rate (32) averaged over the run's steps, in %",
           "mean revisited rate (32)", lambda r, _: 100.0 * _mean(r.rev) if len(r.rev) else math.nan),
    Metric("revisited_rate_mean_<T>s", rf"revisited_rate_mean_{_POS}s", "%",
           "revisited rate (32) averaged over the first T s, in %",
           "mean revisited rate (32) over {} s", _revisited_rate_until),
    Metric("deviation_mean", r"deviation_mean", "", "uncertainty deviation (35) averaged over the run's steps",
           "mean uncertainty deviation (35)", lambda r, _: _mean(r.dev)),
    Metric("final_deviation", r"final_deviation", "", "uncertainty deviation (35) at the end of the run",
           "final uncertainty deviation (35)", lambda r, _: float(r.dev[-1]) if len(r.dev) else math.nan),
    Metric("deviation_max", r"deviation_max", "", "largest uncertainty deviation (35) of the run",
           "max uncertainty deviation (35)", lambda r, _: float(np.max(r.dev)) if len(r.dev) else math.nan),
    Metric("eta_auc_<T>s", rf"eta_auc_{_POS}s", "s",
           "integral of the global average uncertainty over the first T s, in s", "∫η̄ dt over {} s", _eta_auc),
    Metric("min_lambda2", r"min_lambda2", "",
           "smallest lambda_2 (4) of the communication graph (all links within R_c) over the run",
           "smallest λ₂ (in range)", _summary_value("min_lambda2")),
    Metric("steps_disconnected", r"steps_disconnected", "",
           "steps with lambda_2 = 0 of the communication graph (all links within R_c: the team cannot talk)",
           "steps disconnected (in range)", _summary_count("steps_disconnected")),
    Metric("min_lambda2_maintained", r"min_lambda2_maintained", "",
           "smallest lambda_2 (4) of the maintained links (kept by both ends; the topology of the paper's "
           "Figs. 24 and 28) over steps >= 1 (no link is chosen before step 1)",
           "smallest λ₂ (maintained)", _summary_value("min_lambda2_maintained")),
    Metric("steps_disconnected_maintained", r"steps_disconnected_maintained", "",
           "steps >= 1 with lambda_2 = 0 of the maintained links (the maintained topology is not connected)",
           "steps disconnected (maintained)", _summary_count("steps_disconnected_maintained")),
    Metric("collisions", r"collisions", "", "collision events (two UAVs in one cell)",
           "collisions", _summary_count("collisions")),
    Metric("false_confirmations", r"false_confirmations", "", "empty cells confirmed as targets",
           "false confirmations", _summary_count("false_confirmations")),
    Metric("t_reconverge_<b>_<x>_s", rf"t_reconverge_({_POS}_{_NUM})_s", "s",
           "re-convergence time: seconds from t = b (a partition heals) until the uncertainty deviation (35) "
           "is <= x again; runs that never get there are left out (see n)",
           "re-convergence after t = b (b_x = {})", _t_reconverge),
    Metric("radio_delivered_pct", r"radio_delivered_pct", "%",
           "shares delivered / shares offered over all directed links (summary.json radio), in %",
           "shares delivered", _radio_delivered_pct),
    Metric("radio_delay_mean_steps", r"radio_delay_mean_steps", "",
           "mean delay of the delivered shares, delivery step - share step (summary.json radio)",
           "mean share delay (steps)", _radio("delay_mean_steps")),
    Metric("radio_bytes_per_step", r"radio_bytes_per_step", "B",
           "bytes offered to the radio per step, all directed links together (wire_bytes of each attempted "
           "share; summary.json radio.bytes_sent / steps)", "bytes offered per step", _radio_bytes_per_step),
    Metric("min_distance_m", r"min_distance_m", "m", "smallest pairwise UAV distance over the run, in m",
           "minimum distance between UAVs", _summary_value("min_distance_m")),
]
BY_KEY = {m.key: m for m in REGISTRY}


def lookup(name) -> "tuple[Metric, Optional[str]]":
    for m in REGISTRY:
        mt = re.fullmatch(m.pattern, name)
        if mt:
            return m, (mt.group(1) if mt.groups() else None)
    raise KeyError(f"unknown metric '{name}'; known: " + ", ".join(BY_KEY))


def is_metric(name):
    try:
        lookup(name)
        return True
    except KeyError:
        return False


def unit(name):
    return lookup(name)[0].unit if is_metric(name) else ""


def family(name):
    """The family key ('t_eta_<x>_s') of a (possibly parameterised) metric name."""
    return lookup(name)[0].key if is_metric(name) else name


def help_text(name):
    return lookup(name)[0].help if is_metric(name) else ""


def label(name):
    """'t_eta_0.1_s' -> 'time to η̄ ≤ 0.1 (s)', with the unit."""
    if not is_metric(name):
        return name
    m, p = lookup(name)
    text = m.label.format(p) if p is not None else m.label
    return f"{text} ({m.unit})" if m.unit else text


def compute(summary, columns, names):
    """The requested metrics of one run (summary dict, metrics.csv columns), as floats
    (NaN = not defined for this run, e.g. a target that was never confirmed)."""
    run = Run(summary, columns)
    out = {}
    for name in names:
        m, p = lookup(name)
        out[name] = float(m.compute(run, p))
    return out
