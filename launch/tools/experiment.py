#!/usr/bin/python3
"""swarm experiment: Monte Carlo studies of the paper's Section 5.

    experiment.py EXPERIMENT.yaml [--runs R] [--jobs J] [--out DIR] [--distributed]
                  [--sim PATH] [--seed-start S] [--domain-base D] [--nice N] [--list]
                  [--allow-other-revision] [--quiet]

An experiment file (launch/experiments/*.yaml) names a base scenario, the groups to
compare (each a label and a list of --set overrides, and/or a sweep: the cartesian
product of one or more parameters), the number of seeds R, the metrics to report and
the time series to average. Each (group, seed) is one run of swarm-sim (or, with
--distributed, of launch/run_mission.sh: world + N agent processes over DDS, each run
on its own DDS domain) into OUT/runs/<group>/seed<k>/.

Outputs in OUT (default runs/experiments/<name>):
  runs.csv      one row per run: group, seed, status, steps and every metric
  summary.csv   per group and metric: n, mean, sd, 95% CI of the mean (Student t)
  summary.json  the same plus the experiment definition and the status counts
  series.csv    per group: mean and sd over the runs of the chosen metrics.csv columns
                on a common time grid (a finished run keeps its last value)
  timing.json   wall time of this invocation, per-run times, machine (not deterministic)
  launch.log    one line per launched run (appended)
  provenance.json  where the runs come from: git revision and dirty flag of the
                source tree, the swarm-sim --version line, host, first and later
                invocations
runs.csv, summary.* and series.csv hold no timestamps: the same seeds give identical files.

Before a single run is launched, every group's scenario and overrides are checked
(swarm-sim SCENARIO --set ... --check); a bad one is reported with exit code 2.

Resume: a run is finished when its summary.json has status 'complete' or 'step_limit'.
Finished runs are never redone; a rerun of the same command does only the rest
('running' = killed mid-run, 'aborted' = interrupted: both are redone).
Resuming in a folder whose provenance.json names another source revision (or a
dirty tree where it was clean, or the other way round) is refused, so runs of two
versions are not mixed silently, unless --allow-other-revision is given.

Ctrl-C: the first stops launching and waits for the running runs to finish; a second
one terminates them (they are redone next time). Exit codes: 0 done, 1 a run failed,
2 bad experiment file or options, 130 interrupted.

Binaries: --sim PATH, else $SWARM_BIN_DIR (default: build/ of this checkout)/world/swarm-sim.
"""
import argparse
import csv
import io
import itertools
import json
import math
import os
import platform
import re
import shutil
import signal
import subprocess
import sys
import time

import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import metrics as reg  # noqa: E402
import swarmstats as st  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


class ExperimentError(Exception):
    pass


# --------------------------------------------------------------------------- definition

KNOWN_KEYS = {"name", "title", "section", "scenario", "runs", "seed_start", "set", "groups", "sweep",
              "sweep_names", "metrics", "series", "series_dt_s", "series_until_s", "plots", "notes"}


def _fmt_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float) and v.is_integer():
        return str(int(v)) if abs(v) < 1e15 else repr(v)
    return str(v)


def group_id(label):
    gid = re.sub(r"[^A-Za-z0-9._=+-]+", "_", label).strip("_")
    if not gid:
        raise ExperimentError(f"group label '{label}' gives an empty folder name")
    return gid


def resolve_path(path, base_dir):
    if os.path.isabs(path):
        return path
    for d in (base_dir, ROOT, os.getcwd()):
        p = os.path.join(d, path)
        if os.path.exists(p):
            return os.path.abspath(p)
    raise ExperimentError(f"scenario '{path}' not found (relative to {base_dir}, {ROOT} or the working directory)")


def _as_set_list(v, where):
    if v is None:
        return []
    if isinstance(v, str):
        v = [v]
    if not isinstance(v, list):
        raise ExperimentError(f"{where}: 'set' must be a list of KEY=VALUE strings")
    out = []
    for s in v:
        if isinstance(s, dict) and len(s) == 1:  # "- key: value" written as a mapping
            (k, val), = s.items()
            s = f"{k}={_fmt_value(val)}"
        if not isinstance(s, str) or "=" not in s:
            raise ExperimentError(f"{where}: override '{s}' is not KEY=VALUE")
        out.append(s)
    return out


def load_experiment(path):
    """The experiment as a dict with a fully expanded 'groups' list."""
    try:
        doc = st.load_yaml(path)
    except (OSError, st.YamlError) as e:
        raise ExperimentError(f"{path}: {e}")
    if not isinstance(doc, dict):
        raise ExperimentError(f"{path}: expected a mapping at the top level")
    unknown = sorted(set(doc) - KNOWN_KEYS)
    if unknown:
        raise ExperimentError(f"{path}: unknown key(s) {', '.join(unknown)} (known: {', '.join(sorted(KNOWN_KEYS))})")
    base_dir = os.path.dirname(os.path.abspath(path))
    exp = {
        "name": str(doc.get("name") or os.path.splitext(os.path.basename(path))[0]),
        "title": str(doc.get("title") or ""),
        "section": str(doc.get("section") or ""),
        "scenario": doc.get("scenario"),
        "runs": int(doc.get("runs", 100)),
        "seed_start": int(doc.get("seed_start", 1)),
        "set": _as_set_list(doc.get("set"), "set"),
        "metrics": list(doc.get("metrics") or ["mission_time_s", "completed"]),
        "series": list(doc.get("series") or ["avg_uncertainty"]),
        "series_dt_s": float(doc.get("series_dt_s", 1.0)),
        "series_until_s": float(doc["series_until_s"]) if doc.get("series_until_s") is not None else None,
        "plots": doc.get("plots") or {},
        "notes": str(doc.get("notes") or ""),
    }
    if not exp["scenario"]:
        raise ExperimentError(f"{path}: 'scenario' (the base scenario file) is required")
    for m in exp["metrics"]:
        if not reg.is_metric(m):
            raise ExperimentError(f"{path}: unknown metric '{m}'; known: " + ", ".join(reg.BY_KEY))
    if "completed" not in exp["metrics"]:
        exp["metrics"].append("completed")
    base_groups = doc.get("groups") or [{"label": "base"}]
    if not isinstance(base_groups, list):
        raise ExperimentError(f"{path}: 'groups' must be a list of {{label, set}} mappings")
    sweep = doc.get("sweep") or {}
    if not isinstance(sweep, dict):
        raise ExperimentError(f"{path}: 'sweep' must map a config key to a list of values")
    names = doc.get("sweep_names") or {}
    keys = list(sweep)
    for k in keys:
        if not isinstance(sweep[k], list) or not sweep[k]:
            raise ExperimentError(f"{path}: sweep.{k} must be a non-empty list of values")
    combos = list(itertools.product(*[sweep[k] for k in keys])) if keys else [()]
    groups = []
    for g in base_groups:
        if not isinstance(g, dict) or "label" not in g:
            raise ExperimentError(f"{path}: every group needs a 'label'")
        extra = sorted(set(g) - {"label", "set", "scenario"})
        if extra:
            raise ExperimentError(f"{path}: group '{g['label']}': unknown key(s) {', '.join(extra)}")
        for combo in combos:
            params = {names.get(k, k.split(".")[-1]): v for k, v in zip(keys, combo)}
            sweep_label = ", ".join(f"{p}={_fmt_value(v)}" for p, v in params.items())
            label = str(g["label"]) if not keys else (
                sweep_label if len(base_groups) == 1 and g["label"] == "base" else f"{g['label']}, {sweep_label}")
            scen = g.get("scenario") or exp["scenario"]
            groups.append({
                "id": group_id(label),
                "label": label,
                "scenario": scen,
                "scenario_path": resolve_path(scen, base_dir),
                "set": exp["set"] + _as_set_list(g.get("set"), f"group '{g['label']}'")
                       + [f"{k}={_fmt_value(v)}" for k, v in zip(keys, combo)],
                "params": {k: v for k, v in params.items()},
            })
    ids = [g["id"] for g in groups]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        raise ExperimentError(f"{path}: two groups share the folder name {dup[0]}; give them distinct labels")
    exp["groups"] = groups
    return exp


# --------------------------------------------------------------------------- binaries


def find_sim(args):
    if args.sim:
        return os.path.abspath(args.sim)
    bin_dir = os.environ.get("SWARM_BIN_DIR") or os.path.join(ROOT, "build")
    for p in (os.path.join(bin_dir, "world", "swarm-sim"), os.path.join(bin_dir, "swarm-sim")):
        if os.access(p, os.X_OK):
            return p
    raise ExperimentError(f"swarm-sim not found in {bin_dir} or {bin_dir}/world "
                          "(build the project, set SWARM_BIN_DIR or pass --sim)")


def machine():
    cpu = platform.processor() or ""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"nproc": os.cpu_count(), "cpu_model": cpu, "platform": platform.platform(),
            "python": platform.python_version()}


def check_overrides(exp, sim):
    """Every group's scenario and overrides, checked by swarm-sim SCENARIO --set ... --check
    (exit 0 valid, 2 invalid with the error on stderr) before a single run is launched."""
    seen = set()
    errors = []
    for g in exp["groups"]:
        key = (g["scenario_path"], tuple(g["set"]))
        if key in seen:
            continue
        seen.add(key)
        cmd = [sim, g["scenario_path"]] + [a for s in g["set"] for a in ("--set", s)] + ["--check"]
        try:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
        except (OSError, subprocess.TimeoutExpired) as e:
            raise ExperimentError(f"cannot check the overrides with {sim}: {e}")
        if "--check" in p.stderr and "not expected" in p.stderr:
            raise ExperimentError(f"{sim} has no --check option, which checks the overrides: rebuild it "
                                  "from a newer source tree")
        if p.returncode != 0:
            msg = (p.stderr.strip() or p.stdout.strip() or f"exit code {p.returncode}").splitlines()
            errors.append(f"group '{g['label']}' ({g['scenario']} " + " ".join(f"--set {s}" for s in g["set"])
                          + "):\n    " + "\n    ".join(msg))
    if errors:
        raise ExperimentError("invalid overrides, nothing was run:\n  " + "\n  ".join(errors))


# --------------------------------------------------------------------------- provenance


def _git(*args):
    try:
        p = subprocess.run(["git", "-C", ROOT, *args], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                           text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return p.stdout.strip() if p.returncode == 0 else None


def sim_version(sim):
    """The first line of `swarm-sim --version` (None if it has no --version)."""
    try:
        p = subprocess.run([sim, "--version"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                           timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    line = p.stdout.strip().splitlines()[0] if p.stdout.strip() else ""
    return line if p.returncode == 0 and line else None


def provenance(sim):
    """Where this invocation's runs come from."""
    rev = _git("rev-parse", "HEAD")
    status = _git("status", "--porcelain", "--untracked-files=no")
    return {
        "git_revision": rev,
        "git_describe": _git("describe", "--always", "--dirty"),
        "git_dirty": bool(status) if status is not None else None,
        "sim": sim,
        "sim_version": sim_version(sim) if sim else None,
        "host": platform.node(),
        "python": platform.python_version(),
        "started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }


def record_provenance(out, prov, allow_other):
    """Writes OUT/provenance.json on the first invocation; on a resume, refuses another
    source revision (or dirty flag) unless allow_other, and appends to 'resumed'."""
    path = os.path.join(out, "provenance.json")
    doc = None
    if os.path.exists(path):
        try:
            with open(path, encoding="utf-8") as f:
                doc = json.load(f)
        except (OSError, ValueError) as e:
            raise ExperimentError(f"{path}: {e}")
    if doc is None:
        doc = {"created": prov, "resumed": []}
    else:
        first = doc.get("created") or {}
        was = (first.get("git_revision"), first.get("git_dirty"))
        now = (prov["git_revision"], prov["git_dirty"])
        if was != now:
            def fmt(r, d):
                return f"{r or 'unknown'}{' (dirty tree)' if d else ''}"
            if not allow_other:
                raise ExperimentError(
                    f"{out} holds runs of revision {fmt(*was)}; this is {fmt(*now)}. Mixing runs of two "
                    "versions in one summary is refused: use another --out, or resume anyway with "
                    "--allow-other-revision (recorded in provenance.json)")
            prov = prov | {"other_revision_allowed": True}
        doc.setdefault("resumed", []).append(prov)
    with open(path, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=1, sort_keys=True)
        f.write("\n")
    return doc


# --------------------------------------------------------------------------- running


def fmt_duration(s):
    if s is None or math.isinf(s) or math.isnan(s):
        return "?"
    s = int(round(s))
    h, r = divmod(s, 3600)
    m, sec = divmod(r, 60)
    return f"{h}h{m:02d}m{sec:02d}s" if h else f"{m}m{sec:02d}s"


class Runner:
    def __init__(self, exp, out, args, sim):
        self.exp, self.out, self.args, self.sim = exp, out, args, sim
        self.stop = False      # first Ctrl-C: launch nothing more
        self.kill = False      # second Ctrl-C: terminate the running runs
        self.failed = []
        self.domain_counter = 0
        self.tty = sys.stderr.isatty()
        self.last_print = 0.0

    def on_signal(self, signum, _frame):
        if not self.stop and signum == signal.SIGINT:
            self.stop = True
            sys.stderr.write("\nswarm experiment: interrupted - launching no more runs; waiting for the running ones "
                             "(Ctrl-C again terminates them)\n")
        else:
            self.stop = self.kill = True

    def command(self, group, seed, run_dir):
        if self.args.distributed:
            domain = self.args.domain_base + (self.domain_counter % (233 - self.args.domain_base))
            self.domain_counter += 1
            cmd = ["bash", os.path.join(ROOT, "launch", "run_mission.sh"), group["scenario_path"],
                   "--seed", str(seed), "--out", run_dir, "--force", "--domain", str(domain), "--quiet"]
        else:
            # --force: run_dir was emptied above and holds only run.log, which collects this output.
            cmd = [self.sim, group["scenario_path"], "--seed", str(seed), "--out", run_dir, "--force", "-q"]
        # No recording.mcap per run (15 MB each for Scenario 1, docs/RECORDING.md) unless a
        # group asks for it with --set recording.enabled=true (its sets come after this).
        cmd += ["--set", "recording.enabled=false"]
        for s in group["set"]:
            cmd += ["--set", s]
        return (["nice", "-n", str(self.args.nice)] if self.args.nice else []) + cmd

    def progress(self, done_now, to_run, skipped, running, t0, force=False):
        if self.args.quiet:
            return
        now = time.monotonic()
        if not force and now - self.last_print < (0.5 if self.tty else 15.0):
            return
        self.last_print = now
        elapsed = now - t0
        rate = elapsed / done_now if done_now else None  # wall seconds per finished run (all jobs)
        eta = rate * (to_run - done_now) if rate is not None else None
        line = (f"[{self.exp['name']}] {done_now}/{to_run} runs done"
                f"{f' ({skipped} already finished)' if skipped else ''}, {running} running, "
                f"elapsed {fmt_duration(elapsed)}, ETA {fmt_duration(eta) if rate else '?'}")
        sys.stderr.write(("\r" + line + "\x1b[K") if self.tty else line + "\n")
        sys.stderr.flush()

    def run_all(self):
        tasks, skipped = [], 0
        for g in self.exp["groups"]:
            for seed in self.exp["seeds"]:
                d = os.path.join(self.out, "runs", g["id"], f"seed{seed}")
                if st.run_finished(d):
                    skipped += 1
                else:
                    tasks.append((g, seed, d))
        total = len(tasks)
        jobs = self.args.jobs
        old_int = signal.signal(signal.SIGINT, self.on_signal)
        old_term = signal.signal(signal.SIGTERM, self.on_signal)
        running = []  # (Popen, group, seed, dir, log file, start)
        t0 = time.monotonic()
        done_now = 0
        walls = []
        log = open(os.path.join(self.out, "launch.log"), "a", encoding="utf-8")
        try:
            while (tasks and not self.stop) or running:
                while tasks and not self.stop and len(running) < jobs:
                    g, seed, d = tasks.pop(0)
                    if os.path.isdir(d):
                        shutil.rmtree(d)  # an unfinished run of ours: start it afresh
                    os.makedirs(d)
                    lf = open(os.path.join(d, "run.log"), "w", encoding="utf-8")
                    cmd = self.command(g, seed, d)
                    env = dict(os.environ)
                    if self.args.distributed:
                        env.setdefault("SWARM_BIN_DIR", os.environ.get("SWARM_BIN_DIR") or os.path.join(ROOT, "build"))
                    p = subprocess.Popen(cmd, stdout=lf, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                         env=env, start_new_session=True)
                    log.write(f"{g['id']} seed{seed} pid {p.pid}\n")
                    log.flush()
                    running.append((p, g, seed, d, lf, time.monotonic()))
                if self.kill:
                    for p, *_ in running:
                        if p.poll() is None:
                            try:
                                os.killpg(p.pid, signal.SIGTERM)
                            except ProcessLookupError:
                                pass
                still = []
                for item in running:
                    p, g, seed, d, lf, ts = item
                    rc = p.poll()
                    if rc is None:
                        still.append(item)
                        continue
                    lf.close()
                    walls.append(time.monotonic() - ts)
                    if rc in (0, 3) and st.run_finished(d):
                        done_now += 1
                    elif self.kill or (rc == 130 and self.stop):
                        pass  # interrupted by us: redone next time
                    else:
                        try:
                            with open(os.path.join(d, "run.log"), encoding="utf-8", errors="replace") as f:
                                tail = f.read()[-2000:]
                        except OSError:
                            tail = ""
                        self.failed.append((g["id"], seed, rc))
                        sys.stderr.write(f"\nswarm experiment: error: run {g['id']} seed {seed} failed with exit code {rc} "
                                         f"({d}/run.log):\n{tail}\n")
                        self.stop = True
                running = still
                self.progress(done_now, total, skipped, len(running), t0)
                if running:
                    time.sleep(0.05)
        finally:
            log.close()
            signal.signal(signal.SIGINT, old_int)
            signal.signal(signal.SIGTERM, old_term)
        self.progress(done_now, total, skipped, 0, t0, force=True)
        if self.tty and not self.args.quiet:
            sys.stderr.write("\n")
        return {"launched_finished": done_now, "already_finished": skipped, "to_run": total,
                "wall_s": time.monotonic() - t0, "run_wall_s": walls}


# --------------------------------------------------------------------------- collecting


def _num(v):
    """Stable text for CSV cells."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def collect(exp, out):
    metrics, cols = exp["metrics"], exp["series"]
    rows, series = [], {}
    for g in exp["groups"]:
        runs_series = []
        for seed in exp["seeds"]:
            d = os.path.join(out, "runs", g["id"], f"seed{seed}")
            s = st.read_summary(d)
            if s is None or s.get("status") not in st.FINISHED:
                raise ExperimentError(f"run {d} is not finished")
            m = st.read_metrics_csv(d)
            v = reg.compute(s, m, metrics)
            rows.append([g["id"], seed, s["status"], s.get("steps")] + [v[k] for k in metrics])
            runs_series.append((m.get("t_s", []), {c: m.get(c, []) for c in cols}))
        # mean time series on a common grid up to the longest run (or series_until_s)
        t_end = max((ts[-1] for ts, _ in runs_series if ts), default=0.0)
        if exp["series_until_s"] is not None:
            t_end = min(t_end, exp["series_until_s"])
        dt = exp["series_dt_s"]
        grid = [round(i * dt, 9) for i in range(int(math.floor(t_end / dt + 1e-9)) + 1)]
        sr = []
        for t in grid:
            row = [t]
            for c in cols:
                xs = [reg.value_at(ts, cs[c], t) for ts, cs in runs_series if cs[c]]
                d = st.describe(xs)
                row += [d["mean"], d["sd"]]
            sr.append(row)
        series[g["id"]] = sr
    # per group: the status counts and every metric's mean with its CI
    runs = pd.DataFrame(rows, columns=["group", "seed", "status", "steps"] + metrics)
    per_group = {}
    for gid, tab in runs.groupby("group", sort=False):
        status = {"complete": 0, "step_limit": 0} | {k: int(v) for k, v in tab["status"].value_counts().items()}
        per_group[gid] = (status, {k: st.describe(tab[k]) for k in metrics})
    return rows, per_group, series


def write_outputs(exp, out, rows, per_group, series):
    metrics = exp["metrics"]
    with open(os.path.join(out, "runs.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["group", "seed", "status", "steps"] + metrics)
        for r in rows:
            w.writerow([_num(x) for x in r])
    with open(os.path.join(out, "summary.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["group", "label", "runs", "step_limit", "metric", "unit", "n", "mean", "sd",
                    "ci95_low", "ci95_high", "ci95_half_width"])
        for g in exp["groups"]:
            status, stats = per_group[g["id"]]
            for m in metrics:
                d = stats[m]
                w.writerow([g["id"], g["label"], sum(status.values()), status["step_limit"], m, reg.unit(m),
                            d["n"]] + [_num(st.rounded(d[k])) for k in ("mean", "sd", "ci_low", "ci_high",
                                                                          "half_width")])
    doc = {
        "experiment": {k: exp[k] for k in ("name", "title", "section", "scenario", "runs", "seed_start", "set",
                                           "metrics", "series", "series_dt_s", "plots", "notes")},
        "seeds": [exp["seeds"][0], exp["seeds"][-1]] if exp["seeds"] else [],
        "confidence": "95% CI of the mean, two-sided Student t with n-1 degrees of freedom",
        "metric_help": {m: reg.help_text(m) for m in metrics},
        "groups": [],
    }
    for g in exp["groups"]:
        status, stats = per_group[g["id"]]
        doc["groups"].append({
            "id": g["id"], "label": g["label"], "scenario": g["scenario"], "set": g["set"], "params": g["params"],
            "runs": sum(status.values()), "status": status,
            "metrics": {m: {k: st.rounded(v) for k, v in stats[m].items()} | {"unit": reg.unit(m)}
                        for m in metrics},
        })
    with open(os.path.join(out, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=1, sort_keys=True)
        f.write("\n")
    with open(os.path.join(out, "series.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["group", "t_s"] + [f"{c}_{s}" for c in exp["series"] for s in ("mean", "sd")])
        for g in exp["groups"]:
            for r in series[g["id"]]:
                w.writerow([g["id"]] + [_num(x) for x in r])


def main(argv=None):
    ap = argparse.ArgumentParser(prog="swarm experiment", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("experiment", help="experiment file (launch/experiments/*.yaml)")
    ap.add_argument("--runs", type=int, metavar="R", help="seeds per group (default: the file's 'runs', else 100)")
    ap.add_argument("--seed-start", type=int, metavar="S", help="first seed (default: the file's 'seed_start', else 1)")
    ap.add_argument("--jobs", "-j", type=int, metavar="J", help="parallel runs (default 2; 1 with --distributed)")
    ap.add_argument("--out", "-o", metavar="DIR", help="output folder (default runs/experiments/<name>)")
    ap.add_argument("--distributed", action="store_true",
                    help="run launch/run_mission.sh (world + N agent processes over DDS) instead of swarm-sim")
    ap.add_argument("--domain-base", type=int, default=120, metavar="D",
                    help="with --distributed: the k-th launched run uses DDS domain base + k mod (233 - base), "
                         "so consecutive and concurrent runs never share a domain (default 120)")
    ap.add_argument("--sim", metavar="PATH", help="swarm-sim executable (default $SWARM_BIN_DIR/world/swarm-sim)")
    ap.add_argument("--nice", type=int, default=10, metavar="N", help="niceness of the runs (default 10; 0 = do not renice)")
    ap.add_argument("--list", action="store_true", help="print the expanded groups and exit")
    ap.add_argument("--allow-other-revision", action="store_true",
                    help="resume in an output folder whose runs come from another source revision "
                         "(provenance.json); refused without it")
    ap.add_argument("--quiet", "-q", action="store_true",
                    help="no progress line and no closing message on stderr (errors only)")
    args = ap.parse_args(argv)
    try:
        exp = load_experiment(args.experiment)
        if args.runs is not None:
            exp["runs"] = args.runs
        if args.seed_start is not None:
            exp["seed_start"] = args.seed_start
        if exp["runs"] < 1:
            raise ExperimentError("--runs must be >= 1")
        if args.jobs is None:
            args.jobs = 1 if args.distributed else 2
        if args.jobs < 1:
            raise ExperimentError("--jobs must be >= 1")
        if args.distributed and not (0 <= args.domain_base <= 232 and 233 - args.domain_base >= args.jobs):
            raise ExperimentError("--domain-base must be in 0..232 and leave at least --jobs domains up to 232")
        exp["seeds"] = list(range(exp["seed_start"], exp["seed_start"] + exp["runs"]))
        if args.list:
            for g in exp["groups"]:
                print(f"{g['id']:<32} {g['scenario']}  " + " ".join(f"--set {s}" for s in g["set"]))
            return 0
        out = os.path.abspath(args.out or os.path.join(ROOT, "runs", "experiments", exp["name"]))
        sim = find_sim(args)
        check_overrides(exp, sim)
        os.makedirs(out, exist_ok=True)
        record_provenance(out, provenance(sim), args.allow_other_revision)
        runner = Runner(exp, out, args, sim)
        t_start = time.time()
        res = runner.run_all()
        if runner.failed:
            return 1
        if runner.stop:
            sys.stderr.write(f"swarm experiment: interrupted; {res['launched_finished']} run(s) finished this time. "
                             "Run the same command again to do the rest.\n")
            return 130
        rows, per_group, series = collect(exp, out)
        write_outputs(exp, out, rows, per_group, series)
        sim_wall = []
        for g in exp["groups"]:
            for seed in exp["seeds"]:
                s = st.read_summary(os.path.join(out, "runs", g["id"], f"seed{seed}")) or {}
                w = (s.get("process") or {}).get("wall_time_s")
                if w is not None:
                    sim_wall.append(w)
        timing = {
            "experiment": exp["name"], "runs_total": len(rows), "runs_launched_this_time": res["to_run"],
            "runs_already_finished": res["already_finished"], "jobs": args.jobs,
            "distributed": args.distributed, "wall_time_s": round(time.time() - t_start, 3),
            "started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(t_start)),
            "sum_run_wall_time_s": round(math.fsum(sim_wall), 3), "machine": machine(),
        }
        with open(os.path.join(out, "timing.json"), "w", encoding="utf-8") as f:
            json.dump(timing, f, indent=1, sort_keys=True)
            f.write("\n")
        if not args.quiet:
            sys.stderr.write(f"swarm experiment: {exp['name']}: {len(rows)} runs, summary in {out}/summary.csv "
                             f"({fmt_duration(timing['wall_time_s'])})\n")
        print_table(exp, per_group)
        return 0
    except ExperimentError as e:
        sys.stderr.write(f"swarm experiment: error: {e}\n")
        return 2


def print_table(exp, per_group):
    head = ["group", "runs", "step_limit"] + exp["metrics"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for g in exp["groups"]:
        status, stats = per_group[g["id"]]
        cells = [g["label"], str(sum(status.values())), str(status["step_limit"])]
        for m in exp["metrics"]:
            d = stats[m]
            if d["n"] == 0:
                cells.append("-")
            elif d["half_width"] is None:
                cells.append(f"{d['mean']:.3g}")
            else:
                cells.append(f"{d['mean']:.3g} ± {d['half_width']:.2g}" + ("" if d["n"] == sum(status.values())
                                                                           else f" (n={d['n']})"))
        lines.append("| " + " | ".join(cells) + " |")
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
