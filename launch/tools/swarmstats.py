"""Shared pieces of the experiment tools, on Debian's libraries: YAML (PyYAML), the
Student-t confidence interval of a mean and Welch's comparison of two means (scipy.stats),
reading run folders (summary.json + metrics.csv). What a metric is and how it is computed
lives in metrics.py (the metric registry).

Every tool uses describe() for a mean with its CI and welch() for a difference of means:
there is no other implementation of either.
"""
import csv
import json
import math
import os

import numpy as np
import scipy.stats
import yaml

import metrics as registry

# --------------------------------------------------------------------------- YAML


class YamlError(ValueError):
    pass


def load_yaml_text(text):
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise YamlError(str(e)) from None


def load_yaml(path):
    with open(path, encoding="utf-8") as f:
        return load_yaml_text(f.read())


# --------------------------------------------------------------------------- statistics


def t_quantile(p, df):
    """Student-t quantile (scipy.stats.t.ppf)."""
    if not 0.0 < p < 1.0:
        raise ValueError("p must be in (0, 1)")
    return float(scipy.stats.t.ppf(p, df))


def ci_half_width(sd, n, level=0.95):
    """Half width of the two-sided Student-t CI of a mean of n values with sample sd."""
    if n < 2 or sd is None:
        return None
    return t_quantile(0.5 + level / 2.0, n - 1) * sd / math.sqrt(n)


def describe(values, level=0.95):
    """n, mean, sd (n-1), and the two-sided Student-t CI of the mean. NaN values are ignored."""
    v = np.array([float(x) for x in values if x is not None], dtype=float)
    v = v[~np.isnan(v)]
    n = len(v)
    if n == 0:
        return {"n": 0, "mean": None, "sd": None, "ci_low": None, "ci_high": None, "half_width": None}
    mean = math.fsum(v) / n
    if n == 1:
        return {"n": 1, "mean": mean, "sd": None, "ci_low": None, "ci_high": None, "half_width": None}
    sd = math.sqrt(math.fsum((v - mean) ** 2) / (n - 1))
    half = ci_half_width(sd, n, level)
    return {"n": n, "mean": mean, "sd": sd, "ci_low": mean - half, "ci_high": mean + half, "half_width": half}


def welch(a, b, level=0.95):
    """Difference of the means a - b with its Welch CI and two-sided p-value, or None.

    a and b are describe() results (n, mean, sd) or sequences of values. The test is
    scipy.stats.ttest_ind_from_stats(equal_var=False), i.e. ttest_ind(equal_var=False) on
    the samples; the CI uses the Welch-Satterthwaite degrees of freedom of that test."""
    if a is not None and not isinstance(a, dict):
        a = describe(a)
    if b is not None and not isinstance(b, dict):
        b = describe(b)
    if not a or not b or a.get("n", 0) < 2 or b.get("n", 0) < 2 or a["sd"] is None or b["sd"] is None:
        return None
    va, vb = a["sd"] ** 2 / a["n"], b["sd"] ** 2 / b["n"]
    diff = a["mean"] - b["mean"]
    se = math.sqrt(va + vb)
    if se == 0:
        return {"diff": diff, "lo": diff, "hi": diff, "df": None, "p": None}
    test = scipy.stats.ttest_ind_from_stats(a["mean"], a["sd"], a["n"], b["mean"], b["sd"], b["n"],
                                            equal_var=False)
    df = (va + vb) ** 2 / ((va ** 2 / (a["n"] - 1) if va else 0) + (vb ** 2 / (b["n"] - 1) if vb else 0))
    h = t_quantile(0.5 + level / 2.0, df) * se
    return {"diff": diff, "lo": diff - h, "hi": diff + h, "df": df, "p": float(test.pvalue)}


def rounded(x, digits=6):
    """Stable number for summary files: 6 significant digits, None stays None."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return None
    if isinstance(x, int):
        return x
    return float(f"{x:.{digits}g}")


# --------------------------------------------------------------------------- run folders

FINISHED = ("complete", "step_limit")  # 'running' = in progress or killed; 'aborted' = interrupted


def read_summary(run_dir):
    try:
        with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def run_finished(run_dir):
    s = read_summary(run_dir)
    return s is not None and s.get("status") in FINISHED


def read_metrics_csv(run_dir):
    """Columns of metrics.csv as lists of floats, keyed by header name."""
    with open(os.path.join(run_dir, "metrics.csv"), newline="", encoding="utf-8") as f:
        r = csv.reader(f)
        header = next(r)
        cols = [[] for _ in header]
        for row in r:
            for i, v in enumerate(row):
                cols[i].append(float(v) if v not in ("", "nan", "inf", "-inf") else float(v or "nan"))
    return dict(zip(header, cols))


def run_metrics(run_dir, names):
    """The requested metrics (metrics.py) of one finished run folder."""
    return registry.compute(read_summary(run_dir), read_metrics_csv(run_dir), names)
