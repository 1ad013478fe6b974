"""Shared pieces of the experiment tools (standard library only): a small YAML reader
for experiment files, Student-t confidence intervals, and the per-run metrics computed
from a run folder (summary.json + metrics.csv).

The YAML reader covers what experiment files use: block mappings and sequences
(including "- key: value" items), flow lists [a, b] and flow mappings {a: b}, plain,
single- and double-quoted scalars, and '#' comments. It does not do anchors, tags or
multi-line scalars. PyYAML is deliberately not used: it is not a dependency.
"""
import csv
import json
import math
import os
import re

# --------------------------------------------------------------------------- YAML


class YamlError(ValueError):
    pass


def _scalar(text):
    t = text.strip()
    if t == "" or t in ("~", "null", "Null", "NULL"):
        return None
    if len(t) >= 2 and t[0] == t[-1] and t[0] in "'\"":
        body = t[1:-1]
        if t[0] == '"':
            return bytes(body, "utf-8").decode("unicode_escape")
        return body.replace("''", "'")
    if t in ("true", "True", "TRUE"):
        return True
    if t in ("false", "False", "FALSE"):
        return False
    if re.fullmatch(r"[-+]?\d+", t):
        return int(t)
    if re.fullmatch(r"[-+]?(\d+\.\d*|\.\d+|\d+)([eE][-+]?\d+)?", t):
        return float(t)
    return t


def _strip_comment(line):
    out, quote = [], None
    for i, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1] in " \t"):
            break
        out.append(ch)
    return "".join(out).rstrip()


def _scan(text):
    """Yields (i, ch, top) for each character; top: outside quotes and brackets."""
    depth, quote = 0, None
    for i, ch in enumerate(text):
        if quote:
            if ch == quote:
                quote = None
            yield i, ch, False
            continue
        if ch in "'\"":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        yield i, ch, depth == 0 and quote is None


def _split_flow(body):
    """Splits the inside of [..] or {..} at top-level commas."""
    parts, start = [], 0
    for i, ch, top in _scan(body):
        if ch == "," and top:
            parts.append(body[start:i])
            start = i + 1
    if body[start:].strip():
        parts.append(body[start:])
    return parts


def _split_key(text):
    """'key: value' -> (key, value) at the first ': ' outside quotes/brackets, else None."""
    for i, ch, top in _scan(text):
        if ch == ":" and top and (i + 1 == len(text) or text[i + 1] in " \t"):
            return _scalar(text[:i]), text[i + 1:].strip()
    return None


def _value(text):
    t = text.strip()
    if t.startswith("["):
        if not t.endswith("]"):
            raise YamlError(f"unterminated flow list: {t}")
        return [_value(p) for p in _split_flow(t[1:-1])]
    if t.startswith("{"):
        if not t.endswith("}"):
            raise YamlError(f"unterminated flow mapping: {t}")
        out = {}
        for p in _split_flow(t[1:-1]):
            kv = _split_key(p.strip())
            if kv is None:
                raise YamlError(f"expected 'key: value' in flow mapping, got '{p.strip()}'")
            out[kv[0]] = _value(kv[1])
        return out
    return _scalar(t)


def _depth(text):
    depth, quote = 0, None
    for ch in text:
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
    return depth


def load_yaml_text(text):
    lines = []
    pending = None  # a flow collection continued on the next lines
    for raw in text.splitlines():
        s = _strip_comment(raw.replace("\t", "    "))
        if not s.strip() or s.strip() == "---":
            continue
        if pending is not None:
            pending = (pending[0], pending[1] + " " + s.strip())
        else:
            pending = (len(s) - len(s.lstrip(" ")), s.strip())
        if _depth(pending[1]) <= 0:
            lines.append(pending)
            pending = None
    if pending is not None:
        raise YamlError(f"unterminated flow collection: {pending[1]}")
    pos = 0

    def block(indent):
        nonlocal pos
        if pos >= len(lines):
            return None
        ind, txt = lines[pos]
        if not (txt.startswith("- ") or txt == "-") and (_split_key(txt) is None or txt.startswith(("[", "{"))):
            pos += 1  # a value on the line after its key
            return _value(txt)
        if txt.startswith("- ") or txt == "-":
            seq = []
            while pos < len(lines) and lines[pos][0] == ind and (lines[pos][1].startswith("- ") or lines[pos][1] == "-"):
                item = lines[pos][1][1:].strip()
                pos += 1
                if not item:
                    seq.append(block(ind + 1) if pos < len(lines) and lines[pos][0] > ind else None)
                elif _split_key(item) is not None and not item.startswith(("[", "{")):
                    # "- key: value" starts a mapping whose further keys are indented deeper
                    lines.insert(pos, (ind + 2, item))
                    seq.append(mapping(ind + 2))
                else:
                    seq.append(_value(item))
            return seq
        return mapping(ind)

    def mapping(ind):
        nonlocal pos
        out = {}
        while pos < len(lines) and lines[pos][0] == ind:
            txt = lines[pos][1]
            kv = _split_key(txt)
            if kv is None:
                raise YamlError(f"expected 'key: value', got '{txt}'")
            pos += 1
            key, rest = kv
            if rest:
                out[key] = _value(rest)
            elif pos < len(lines) and (lines[pos][0] > ind or
                                       (lines[pos][0] == ind and lines[pos][1].startswith("- "))):
                out[key] = block(lines[pos][0])
            else:
                out[key] = None
        if pos < len(lines) and lines[pos][0] > ind:
            raise YamlError(f"bad indentation at '{lines[pos][1]}'")
        return out

    result = block(lines[0][0]) if lines else None
    if pos != len(lines):
        raise YamlError(f"bad indentation at '{lines[pos][1]}'")
    return result


def load_yaml(path):
    with open(path, encoding="utf-8") as f:
        return load_yaml_text(f.read())


# --------------------------------------------------------------------------- statistics


def _betacf(a, b, x):
    """Continued fraction of the incomplete beta function (Numerical Recipes 6.4)."""
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 300):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-15:
            break
    return h


def betainc(a, b, x):
    """Regularised incomplete beta I_x(a, b)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    lbeta = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log(1.0 - x)
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(lbeta) * _betacf(a, b, x) / a
    return 1.0 - math.exp(lbeta) * _betacf(b, a, 1.0 - x) / b


def t_cdf(t, df):
    x = df / (df + t * t)
    tail = 0.5 * betainc(df / 2.0, 0.5, x)
    return 1.0 - tail if t >= 0 else tail


def t_quantile(p, df):
    """Student-t quantile by bisection on the CDF (exact to ~1e-12)."""
    if not 0.0 < p < 1.0:
        raise ValueError("p must be in (0, 1)")
    if p < 0.5:
        return -t_quantile(1.0 - p, df)
    lo, hi = 0.0, 1.0
    while t_cdf(hi, df) < p:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if t_cdf(mid, df) < p:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-13 * max(1.0, hi):
            break
    return 0.5 * (lo + hi)


def describe(values, level=0.95):
    """n, mean, sd (n-1), and the two-sided Student-t CI of the mean. NaN values are ignored."""
    v = [float(x) for x in values if x is not None and not math.isnan(float(x))]
    n = len(v)
    if n == 0:
        return {"n": 0, "mean": None, "sd": None, "ci_low": None, "ci_high": None, "half_width": None}
    mean = math.fsum(v) / n
    if n == 1:
        return {"n": 1, "mean": mean, "sd": None, "ci_low": None, "ci_high": None, "half_width": None}
    sd = math.sqrt(math.fsum((x - mean) ** 2 for x in v) / (n - 1))
    half = t_quantile(0.5 + level / 2.0, n - 1) * sd / math.sqrt(n)
    return {"n": n, "mean": mean, "sd": sd, "ci_low": mean - half, "ci_high": mean + half, "half_width": half}


def rounded(x, digits=6):
    """Stable number for summary files: 6 significant digits, None stays None."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return None
    if isinstance(x, int):
        return x
    return float(f"{x:.{digits}g}")


# --------------------------------------------------------------------------- run metrics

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


METRIC_HELP = {
    "mission_time_s": "mission time: first t with global average uncertainty (33) <= mission.stop_uncertainty "
                      "(the paper's mission completion time; its mean is the AMCT). A run stopped by "
                      "time.max_steps counts its last time (a lower bound); the step-limit count is reported",
    "completed": "1 if the mission completed, 0 if it hit time.max_steps",
    "last_confirmation_s": "time the last target was confirmed (an unconfirmed target counts the run's end)",
    "unconfirmed_targets": "targets never confirmed during the run",
    "confirm_T<j>_s": "time target T_j was first confirmed (p >= p_max in some map); unconfirmed runs are left out (see n)",
    "detect_T<j>_s": "time target T_j was first detected",
    "t_eta_<x>_s": "first time the global average uncertainty (33) is <= x; runs that never get there are left out (see n)",
    "coverage_at_<T>s": "aggregated coverage (34) at t = T s, in % (a finished run keeps its final value)",
    "uncertainty_at_<T>s": "global average uncertainty (33) at t = T s",
    "deviation_at_<T>s": "uncertainty deviation (35, per-cell team mean) at t = T s",
    "t_dev_<x>_s": "first time after its peak that the deviation (35) is <= x",
    "final_coverage": "aggregated coverage (34) at the end of the run, in %",
    "revisited_rate_mean": "global average revisited rate (32) averaged over the run's steps, in %",
    "revisited_rate_mean_<T>s": "revisited rate (32) averaged over the first T s, in %",
    "deviation_mean": "uncertainty deviation (35) averaged over the run's steps",
    "final_deviation": "uncertainty deviation (35) at the end of the run",
    "deviation_max": "largest uncertainty deviation (35) of the run",
    "eta_auc_<T>s": "integral of the global average uncertainty over the first T s, in s",
    "min_lambda2": "smallest lambda_2 of the communication graph over the run",
    "steps_disconnected": "steps with lambda_2 = 0 (graph disconnected)",
    "collisions": "collision events (two UAVs in one cell)",
    "false_confirmations": "empty cells confirmed as targets",
    "min_distance_m": "smallest pairwise UAV distance over the run, in m",
}


def value_at(ts, xs, t):
    """Value of a step series at time t; before the start the first, after the end the last value."""
    if not xs:
        return math.nan
    if t <= ts[0]:
        return xs[0]
    dt = ts[1] - ts[0] if len(ts) > 1 else 1.0
    i = int(round((t - ts[0]) / dt))
    return xs[min(i, len(xs) - 1)]


def _first_le(ts, xs, x, start=0):
    for i in range(start, len(xs)):
        if xs[i] <= x:
            return ts[i]
    return math.nan


def run_metrics(run_dir, names):
    """The requested metrics of one finished run folder."""
    return run_metrics_from(read_summary(run_dir), read_metrics_csv(run_dir), names)


def run_metrics_from(s, m, names):
    """The requested metrics of one run (summary dict, metrics.csv columns), as floats
    (NaN = not defined for this run, e.g. a target that was never confirmed)."""
    ts = m.get("t_s", [])
    eta = m.get("avg_uncertainty", [])
    dev = m.get("deviation", [])
    cov = m.get("coverage", [])
    rev = m.get("revisited_rate", [])
    dt = (ts[1] - ts[0]) if len(ts) > 1 else 0.1
    mt = s.get("mission_time_s")
    end = mt if mt is not None else (ts[-1] if ts else 0.0)
    targets = s.get("targets", [])
    out = {}
    for name in names:
        v = math.nan
        if name == "mission_time_s":
            v = end
        elif name == "completed":
            v = 1.0 if s.get("status") == "complete" else 0.0
        elif name == "last_confirmation_s":
            conf = [t.get("confirmed_s") for t in targets]
            v = max((c if c is not None else end) for c in conf) if conf else 0.0
        elif name == "unconfirmed_targets":
            v = float(sum(t.get("confirmed_s") is None for t in targets))
        elif re.fullmatch(r"(confirm|detect)_T\d+_s", name):
            kind, j = re.fullmatch(r"(confirm|detect)_T(\d+)_s", name).groups()
            key = "confirmed_s" if kind == "confirm" else "first_detection_s"
            t = next((t for t in targets if t.get("id") == int(j)), None)
            v = t[key] if t is not None and t.get(key) is not None else math.nan
        elif name.startswith("t_eta_"):
            v = _first_le(ts, eta, float(name[len("t_eta_"):-2]))
        elif name.startswith("t_dev_"):
            peak = max(range(len(dev)), key=lambda i: dev[i]) if dev else 0
            v = _first_le(ts, dev, float(name[len("t_dev_"):-2]), peak)
        elif name.startswith("coverage_at_"):
            v = 100.0 * value_at(ts, cov, float(name[len("coverage_at_"):-1]))
        elif name.startswith("uncertainty_at_"):
            v = value_at(ts, eta, float(name[len("uncertainty_at_"):-1]))
        elif name.startswith("deviation_at_"):
            v = value_at(ts, dev, float(name[len("deviation_at_"):-1]))
        elif name == "final_coverage":
            v = 100.0 * (s.get("final_coverage") or 0.0)
        elif name == "revisited_rate_mean":
            v = 100.0 * math.fsum(rev) / len(rev) if rev else math.nan
        elif name.startswith("revisited_rate_mean_"):
            k = max(1, int(round(float(name[len("revisited_rate_mean_"):-1]) / dt)))
            v = 100.0 * math.fsum(rev[:k]) / len(rev[:k]) if rev else math.nan
        elif name == "deviation_mean":
            v = math.fsum(dev) / len(dev) if dev else math.nan
        elif name == "final_deviation":
            v = dev[-1] if dev else math.nan
        elif name == "deviation_max":
            v = max(dev) if dev else math.nan
        elif name.startswith("eta_auc_"):
            k = int(round(float(name[len("eta_auc_"):-1]) / dt))
            # a finished run keeps its final value up to T
            vals = eta[:k] + [eta[-1]] * max(0, k - len(eta)) if eta else []
            v = math.fsum(vals) * dt
        elif name in ("min_lambda2", "min_distance_m"):
            x = s.get(name)
            v = float(x) if x is not None else math.nan
        elif name in ("steps_disconnected", "collisions", "false_confirmations"):
            v = float(s.get(name, 0))
        else:
            raise KeyError(f"unknown metric '{name}' (see METRIC_HELP in launch/tools/swarmstats.py)")
        out[name] = float(v)
    return out


def check_metric_name(name):
    patterns = [r"mission_time_s", r"completed", r"last_confirmation_s", r"unconfirmed_targets",
                r"(confirm|detect)_T\d+_s", r"t_eta_[0-9.eE-]+_s", r"t_dev_[0-9.eE-]+_s",
                r"(coverage|uncertainty|deviation)_at_[0-9.]+s", r"final_coverage", r"revisited_rate_mean",
                r"revisited_rate_mean_[0-9.]+s", r"deviation_mean", r"final_deviation", r"deviation_max", r"eta_auc_[0-9.]+s",
                r"min_lambda2", r"steps_disconnected", r"collisions", r"false_confirmations", r"min_distance_m"]
    return any(re.fullmatch(p, name) for p in patterns)


def metric_unit(name):
    if name.endswith("_s") or name.startswith("eta_auc_"):
        return "s"
    if name.startswith(("coverage_at_", "revisited_rate_mean")) or name == "final_coverage":
        return "%"
    if name == "min_distance_m":
        return "m"
    return ""


_FAMILIES = [(r"(confirm)_T\d+_s", "confirm_T<j>_s"), (r"detect_T\d+_s", "detect_T<j>_s"),
             (r"t_eta_.*_s", "t_eta_<x>_s"), (r"t_dev_.*_s", "t_dev_<x>_s"),
             (r"coverage_at_.*s", "coverage_at_<T>s"), (r"uncertainty_at_.*s", "uncertainty_at_<T>s"),
             (r"deviation_at_.*s", "deviation_at_<T>s"), (r"revisited_rate_mean_.+s", "revisited_rate_mean_<T>s"),
             (r"eta_auc_.*s", "eta_auc_<T>s")]


def metric_family(name):
    """The METRIC_HELP key of a (possibly parameterised) metric name."""
    if name in METRIC_HELP:
        return name
    for pat, fam in _FAMILIES:
        if re.fullmatch(pat, name):
            return fam
    return name
