#!/usr/bin/python3
"""Tests of launch/tools (experiment.py, plot.py, swarmstats.py), run by ctest.

Environment: SWARM_SIM = the swarm-sim executable ($<TARGET_FILE:swarm-sim>),
SWARM_TEST_DIR = a scratch folder. Each test class can be run alone:
    test_experiment_tools.py StatsTest
"""
import csv
import glob
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
TOOLS = os.path.join(ROOT, "launch", "tools")
sys.path.insert(0, TOOLS)
import swarmstats as st  # noqa: E402
import experiment  # noqa: E402

PY = "/usr/bin/python3"
SIM = os.environ.get("SWARM_SIM", os.path.join(ROOT, "build", "world", "swarm-sim"))
SCRATCH = os.environ.get("SWARM_TEST_DIR", "/tmp/swarm-tools-test")

TINY = """# a tiny sweep: 12 x 12 cells, 2 UAVs, 50 steps: each run takes well under a second
name: tiny
title: "tiny test sweep"
scenario: {scenario}
runs: {runs}
set: [grid.cells_x=12, grid.cells_y=12, team.size=2, time.max_steps={steps}]
groups:
  - label: A revisit on
  - label: B revisit off
    set: [pheromone.revisit=false]
metrics: [mission_time_s, t_eta_0.5_s, coverage_at_2s, confirm_T1_s, last_confirmation_s]
series: [avg_uncertainty, coverage, deviation]
plots:
  bars: [mission_time_s, coverage_at_2s, t_eta_0.5_s]
  series: [avg_uncertainty, coverage]
"""


def tiny_experiment(folder, runs=3, steps=50):
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "tiny.yaml")
    with open(path, "w") as f:
        f.write(TINY.format(scenario=os.path.join(ROOT, "launch", "scenarios", "scenario3.yaml"),
                            runs=runs, steps=steps))
    return path


def run_tool(*args, check=True):
    p = subprocess.run([PY, os.path.join(TOOLS, "experiment.py"), *args, "--sim", SIM],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=240)
    if check and p.returncode != 0:
        raise AssertionError(f"experiment.py {' '.join(args)} exited {p.returncode}:\n{p.stderr}")
    return p


def launches(out):
    path = os.path.join(out, "launch.log")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [" ".join(line.split()[:2]) for line in f if line.strip()]


def fresh(name):
    d = os.path.join(SCRATCH, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


class StatsTest(unittest.TestCase):
    def test_ci_of_known_data(self):
        d = st.describe([1, 2, 3, 4, 5])
        self.assertEqual(d["n"], 5)
        self.assertAlmostEqual(d["mean"], 3.0, places=12)
        self.assertAlmostEqual(d["sd"], 1.5811388, places=6)
        self.assertAlmostEqual(st.t_quantile(0.975, 4), 2.776445, places=5)
        self.assertAlmostEqual(d["half_width"], 1.963243, places=5)
        self.assertAlmostEqual(d["ci_low"], 3 - 1.963243, places=5)
        self.assertAlmostEqual(d["ci_high"], 3 + 1.963243, places=5)

    def test_t_quantiles(self):
        for df, q in ((1, 12.7062), (2, 4.3027), (10, 2.2281), (29, 2.0452), (99, 1.9842), (1000, 1.9623)):
            self.assertAlmostEqual(st.t_quantile(0.975, df), q, places=3)
        self.assertAlmostEqual(st.t_quantile(0.5, 7), 0.0, places=9)
        self.assertAlmostEqual(st.t_quantile(0.025, 4), -st.t_quantile(0.975, 4), places=9)

    def test_nan_and_degenerate(self):
        d = st.describe([2.0, math.nan, 4.0])
        self.assertEqual(d["n"], 2)
        self.assertAlmostEqual(d["mean"], 3.0)
        self.assertEqual(st.describe([])["n"], 0)
        one = st.describe([7.0])
        self.assertEqual((one["n"], one["mean"], one["half_width"]), (1, 7.0, None))
        const = st.describe([5.0] * 4)
        self.assertEqual((const["sd"], const["half_width"]), (0.0, 0.0))

    def test_yaml_reader(self):
        doc = st.load_yaml_text("""
a: 1            # comment
b: [x, 'y z', 2.5, {k: v}]
c:
  - label: one
    set: [p.q=1]
  - label: "two # not a comment"
d: {e: true, f: null}
g: [1,
    2]
""")
        self.assertEqual(doc, {"a": 1, "b": ["x", "y z", 2.5, {"k": "v"}],
                               "c": [{"label": "one", "set": ["p.q=1"]}, {"label": "two # not a comment"}],
                               "d": {"e": True, "f": None}, "g": [1, 2]})

    def test_every_experiment_file_loads(self):
        files = sorted(glob.glob(os.path.join(ROOT, "launch", "experiments", "*.yaml")))
        self.assertGreaterEqual(len(files), 7)
        for f in files:
            exp = experiment.load_experiment(f)
            self.assertTrue(exp["groups"], f)
            for g in exp["groups"]:
                self.assertTrue(os.path.exists(g["scenario_path"]), f)
        s55 = experiment.load_experiment(os.path.join(ROOT, "launch", "experiments", "s55_sensor.yaml"))
        self.assertEqual(len(s55["groups"]), 9)  # cartesian product 3 x 3

    def test_bad_metric_is_refused(self):
        d = fresh("badmetric")
        path = tiny_experiment(d)
        with open(path, "a") as f:
            f.write("\n")
        text = open(path).read().replace("confirm_T1_s", "no_such_metric")
        open(path, "w").write(text)
        p = run_tool(path, "--out", os.path.join(d, "out"), check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("no_such_metric", p.stderr)


class ResumeTest(unittest.TestCase):
    def test_rerun_and_extend_do_nothing_twice(self):
        d = fresh("resume")
        exp, out = tiny_experiment(d), os.path.join(d, "out")
        run_tool(exp, "--runs", "3", "--out", out)
        self.assertEqual(len(launches(out)), 6)
        run_tool(exp, "--runs", "3", "--out", out)
        self.assertEqual(len(launches(out)), 6, "a finished sweep was run again")
        run_tool(exp, "--runs", "5", "--out", out)
        names = launches(out)
        self.assertEqual(len(names), 10)
        self.assertEqual(len(set(names)), 10, "some run was launched twice")
        # a run killed mid-way keeps status 'running' in its summary.json: it is redone, alone
        s = os.path.join(out, "runs", "A_revisit_on", "seed2", "summary.json")
        doc = json.load(open(s))
        doc["status"] = "running"
        json.dump(doc, open(s, "w"))
        run_tool(exp, "--runs", "5", "--out", out)
        self.assertEqual(launches(out)[10:], ["A_revisit_on seed2"])
        rows = list(csv.DictReader(open(os.path.join(out, "runs.csv"))))
        self.assertEqual(len(rows), 10)

    def test_ctrl_c_then_resume(self):
        d = fresh("interrupt")
        exp, out = tiny_experiment(d, runs=40), os.path.join(d, "out")
        p = subprocess.Popen([PY, os.path.join(TOOLS, "experiment.py"), exp, "--out", out, "--jobs", "1",
                              "--sim", SIM], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 60
        while len(launches(out)) < 3 and time.time() < deadline and p.poll() is None:
            time.sleep(0.01)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=120)
        self.assertEqual(p.returncode, 130, err)
        first = launches(out)
        self.assertLess(len(first), 80, "the interrupt did not stop the sweep")
        finished = [n for n in first if st.run_finished(os.path.join(out, "runs", *n.replace(" ", "/").split("/")))]
        self.assertEqual(len(finished), len(first), "a run launched before Ctrl-C was left unfinished")
        self.assertFalse(os.path.exists(os.path.join(out, "summary.csv")))
        run_tool(exp, "--out", out)
        names = launches(out)
        self.assertEqual(len(names), 80)
        self.assertEqual(len(set(names)), 80, "a run was done twice after the resume")


class DeterminismTest(unittest.TestCase):
    def test_same_seeds_identical_summaries(self):
        d = fresh("determinism")
        exp = tiny_experiment(d, runs=4)
        run_tool(exp, "--out", os.path.join(d, "one"), "--jobs", "2")
        run_tool(exp, "--out", os.path.join(d, "two"), "--jobs", "1")
        for f in ("summary.csv", "summary.json", "runs.csv", "series.csv"):
            a = open(os.path.join(d, "one", f), "rb").read()
            b = open(os.path.join(d, "two", f), "rb").read()
            self.assertTrue(a, f)
            self.assertEqual(a, b, f"{f} differs between two runs of the same seeds")
        doc = json.load(open(os.path.join(d, "one", "summary.json")))
        self.assertEqual([g["id"] for g in doc["groups"]], ["A_revisit_on", "B_revisit_off"])
        g = doc["groups"][0]
        self.assertEqual(g["runs"], 4)
        self.assertEqual(g["status"]["complete"] + g["status"]["step_limit"], 4)
        m = g["metrics"]["mission_time_s"]
        self.assertEqual(m["n"], 4)
        self.assertLessEqual(m["ci_low"], m["mean"])
        self.assertLessEqual(m["mean"], m["ci_high"])
        rows = list(csv.DictReader(open(os.path.join(d, "one", "summary.csv"))))
        self.assertEqual(len(rows), 2 * 6)  # 5 metrics + 'completed', per group
        self.assertTrue(os.path.exists(os.path.join(d, "one", "timing.json")))


class PlotTest(unittest.TestCase):
    def test_plots_of_experiment_and_run(self):
        import matplotlib.figure
        import plot
        d = fresh("plot")
        exp, out = tiny_experiment(d, runs=3, steps=80), os.path.join(d, "out")
        run_tool(exp, "--out", out)
        axes = {}
        orig = matplotlib.figure.Figure.savefig

        def spy(fig, path, *a, **k):
            axes[os.path.basename(path)] = len([ax for ax in fig.axes if ax.get_visible()])
            return orig(fig, path, *a, **k)
        matplotlib.figure.Figure.savefig = spy
        try:
            self.assertEqual(plot.main([out, "--dpi", "60"]), 0)
            run = os.path.join(out, "runs", "A_revisit_on", "seed1")
            self.assertEqual(plot.main([run, "--times", "1,3", "--dpi", "60"]), 0)
        finally:
            matplotlib.figure.Figure.savefig = orig
        self.assertEqual(axes, {"bars.png": 3, "series_avg_uncertainty.png": 1, "series_coverage.png": 1,
                                "snapshots.png": 2, "timeseries.png": 6, "links_quality.png": 4})
        for folder, names in ((out, ["bars.png", "series_avg_uncertainty.png", "series_coverage.png"]),
                              (run, ["snapshots.png", "timeseries.png", "links_quality.png"])):
            for n in names:
                data = open(os.path.join(folder, "plots", n), "rb").read()
                self.assertTrue(data.startswith(b"\x89PNG"), n)
                self.assertGreater(len(data), 2000, n)

    def test_swarm_plot_command_line(self):
        d = fresh("plotcli")
        exp, out = tiny_experiment(d, runs=2), os.path.join(d, "out")
        run_tool(exp, "--out", out)
        p = subprocess.run([PY, os.path.join(TOOLS, "plot.py"), out], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("bars.png", p.stdout)


class DistributedTest(unittest.TestCase):
    """--distributed: world + agent processes over DDS give the same runs.csv as swarm-sim."""

    def test_distributed_equals_embedded(self):
        bin_dir = os.environ.get("SWARM_BIN_DIR")
        if not bin_dir or not os.path.exists(os.path.join(bin_dir, "world", "swarm-world")):
            self.skipTest("no swarm-world in SWARM_BIN_DIR")
        d = fresh("distributed")
        exp = tiny_experiment(d, runs=2)
        run_tool(exp, "--out", os.path.join(d, "emb"))
        p = subprocess.run([PY, os.path.join(TOOLS, "experiment.py"), exp, "--out", os.path.join(d, "dds"),
                            "--distributed", "--domain-base", os.environ.get("SWARM_TEST_DOMAIN", "140")],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=240)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(len(launches(os.path.join(d, "dds"))), 4)
        for f in ("runs.csv", "summary.csv"):
            self.assertEqual(open(os.path.join(d, "emb", f)).read(), open(os.path.join(d, "dds", f)).read(), f)
        self.assertTrue(os.path.exists(os.path.join(d, "dds", "runs", "A_revisit_on", "seed1", "world.log")))


if __name__ == "__main__":
    unittest.main(verbosity=2)
