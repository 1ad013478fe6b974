#!/usr/bin/python3
"""Tests of the front door (launch/swarm, launch/cli.sh, launch/run_mission.sh) and of the
checks and provenance of swarm experiment, run by ctest.

Environment: SWARM_BIN_DIR = the build folder (its world/swarm-sim is run),
SWARM_TEST_DIR = a scratch folder. Each test class can be run alone:
    test_cli.py CliTest
"""
import json
import os
import re
import shutil
import subprocess
import sys
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
SWARM = os.path.join(ROOT, "launch", "swarm")
MISSION = os.path.join(ROOT, "launch", "run_mission.sh")
PY = "/usr/bin/python3"
BIN = os.environ.get("SWARM_BIN_DIR", os.path.join(ROOT, "build"))
SIM = os.path.join(BIN, "world", "swarm-sim")
SCRATCH = os.environ.get("SWARM_TEST_DIR", "/tmp/swarm-cli-test")
SCENARIOS = sorted(f[:-5] for f in os.listdir(os.path.join(ROOT, "launch", "scenarios")) if f.endswith(".yaml"))
SHORT = ["--set", "time.max_steps=20"]


def fresh(name):
    d = os.path.join(SCRATCH, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def swarm(*args, env=None, timeout=120):
    e = dict(os.environ, SWARM_BUILD_DIR=BIN)
    e.pop("SWARM_BIN_DIR", None)  # swarm experiment: the build's own binaries
    e.update(env or {})
    return subprocess.run(["bash", SWARM, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          timeout=timeout, env=e, stdin=subprocess.DEVNULL)


class CliTest(unittest.TestCase):
    def test_bad_option_exits_2(self):
        for cmd in (["sim", "scenario3"], ["run", "scenario3"], ["plot", SCRATCH], ["bench"],
                    ["experiment", os.path.join(ROOT, "launch", "experiments", "s51_revisit.yaml")]):
            p = swarm(*cmd, "--no-such-option")
            self.assertEqual(p.returncode, 2, f"{cmd}: {p.stderr}")
            self.assertRegex(p.stderr, r"(?m)^swarm [a-z]+: error: ", cmd)
        p = subprocess.run(["bash", MISSION, "scenario3", "--bogus"], stderr=subprocess.PIPE, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertTrue(p.stderr.startswith("run_mission: error: unknown option '--bogus'"), p.stderr)
        for bad in (["--seed", "x"], ["--agents", "0"], ["--domain", "300"], ["--set", "novalue"], ["--pace", "-1"]):
            p = swarm("sim", "scenario3", *bad)
            self.assertEqual(p.returncode, 2, f"{bad}: {p.stderr}")
            self.assertIn("swarm sim: error:", p.stderr)
        p = swarm("nosuchcommand")
        self.assertEqual((p.returncode, p.stderr.split(":")[0]), (2, "swarm"))

    def test_named_scenario_and_quiet(self):
        d = fresh("named")
        out = os.path.join(d, "run")
        p = swarm("sim", "scenario3", "-q", "-o", out, *SHORT)
        self.assertIn(p.returncode, (0, 3), p.stderr)
        self.assertEqual((p.stdout, p.stderr), ("", ""), "-q left output")
        cfg = open(os.path.join(out, "config.yaml")).read()
        self.assertIn("scenario3", cfg)
        self.assertTrue(os.path.exists(os.path.join(out, "summary.json")))
        # scenario3.yaml names the same file
        p = swarm("sim", "scenario3.yaml", "-q", "-o", os.path.join(d, "run2"), *SHORT)
        self.assertIn(p.returncode, (0, 3), p.stderr)

    def test_run_quiet_quiets_every_process(self):
        if not os.path.exists(os.path.join(BIN, "world", "swarm-world")):
            self.skipTest("no swarm-world in SWARM_BIN_DIR")
        out = os.path.join(fresh("runquiet"), "run")
        p = swarm("run", "scenario3", "-q", "-o", out, "--domain", os.environ.get("SWARM_TEST_DOMAIN", "150"),
                  "--agents", "2", "--set", "team.placement=random", *SHORT,
                  env={"SWARM_QOS_FILE": os.path.join(ROOT, "common", "dds", "swarm_qos.xml")})
        self.assertIn(p.returncode, (0, 3), p.stderr)
        self.assertEqual((p.stdout, p.stderr), ("", ""), "swarm run -q left output")
        self.assertTrue(os.path.exists(os.path.join(out, "agent-2.log")))

    def test_unknown_scenario_lists_the_names(self):
        for cmd in ("sim", "run"):
            p = swarm(cmd, "scenario99")
            self.assertEqual(p.returncode, 2)
            self.assertIn(f"swarm {cmd}: error: no scenario file or scenario name 'scenario99'", p.stderr)
            for name in SCENARIOS:
                self.assertIn(f"  {name}\n", p.stderr)

    def test_agents_with_table_placement(self):
        for cmd in ("sim", "run"):
            p = swarm(cmd, "scenario1", "--agents", "6")
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("team.placement: table", p.stderr)
            self.assertIn("--set team.placement=random", p.stderr)
        p = subprocess.run(["bash", MISSION, "scenario1", "--agents", "6"], stderr=subprocess.PIPE, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--set team.placement=random", p.stderr)
        # what the message says works; the table's own length works too
        d = fresh("agents")
        p = swarm("sim", "scenario1", "--agents", "6", "--set", "team.placement=random", "-q",
                  "-o", os.path.join(d, "six"), *SHORT)
        self.assertIn(p.returncode, (0, 3), p.stderr)
        self.assertIn("size: 6", open(os.path.join(d, "six", "config.yaml")).read())
        p = swarm("sim", "scenario1", "--agents", "4", "-q", "-o", os.path.join(d, "four"), *SHORT)
        self.assertIn(p.returncode, (0, 3), p.stderr)

    def test_help_pages_document_every_option(self):
        run_opts = ["--out", "-o", "--seed", "--set", "--agents", "--realtime", "--pace", "--quiet", "-q",
                    "--domain", "--secure", "--help", "SCENARIO"]
        pages = {
            "sim": run_opts, "run": run_opts,
            "experiment": ["--runs", "--seed-start", "--jobs", "--out", "--distributed", "--domain-base", "--sim",
                           "--nice", "--list", "--allow-other-revision", "--quiet", "--help"],
            "plot": ["--times", "--trail", "--dpi", "--out", "--format", "--video", "--uav", "--layer", "--fps",
                     "--every", "--help"],
            "bench": ["OUT.md", "--help", "SWARM_BENCH_STEPS"],
            "test": ["CTEST ARGS", "--help", "-L"],
            "setup": ["--help"], "demo": ["--help"],
            "keys": ["DIR", "--agents", "--only", "--not-before", "--not-after", "--days", "--help"],
        }
        for cmd, opts in pages.items():
            p = swarm(cmd, "--help")
            self.assertEqual(p.returncode, 0, f"{cmd}: {p.stderr}")
            self.assertIn(f"swarm {cmd}", p.stdout.splitlines()[0])
            for o in opts:
                self.assertRegex(p.stdout, rf"(^|[\s,\[]){re.escape(o)}\b", f"swarm {cmd} --help lacks {o}")
        # the options the tools define are all on their pages (argparse lists every one)
        p = subprocess.run(["bash", MISSION, "--help"], stdout=subprocess.PIPE, text=True)
        for o in run_opts:
            self.assertIn(o, p.stdout, f"run_mission.sh --help lacks {o}")
        main = swarm("--help").stdout
        for cmd in pages:
            self.assertIn(f"swarm {cmd}", main)

    def test_plot_links_from_the_run_or_recomputed(self):
        sys.path.insert(0, os.path.join(ROOT, "launch", "tools"))
        import plot
        d = fresh("links")
        self.assertIsNone(plot.read_links(d))
        with open(os.path.join(d, "links.csv"), "w") as f:
            f.write("step,a,b,maintained\n7,1,2,1\n7,2,3,0\n8,1,3,1\n")
        rec = plot.read_links(d)
        now = [(1, 0.0, 0.0, 0.0), (2, 10.0, 0.0, 0.0), (3, 500.0, 0.0, 0.0)]
        self.assertEqual(plot.links_at(rec, 7, now, 100.0), ([(1, 2)], [(2, 3)]))
        self.assertEqual(plot.links_at(rec, 9, now, 100.0), ([], []))
        self.assertEqual(plot.links_at(None, 7, now, 100.0), ([(1, 2)], []))  # recomputed: only 1-2 in range
        fig, ax = plot.figure()
        ax.plot([0, 1], [0, 0])
        plot.keep_zero_visible(ax, [0.0, 0.0])
        self.assertLess(ax.get_ylim()[0], 0.0)
        self.assertGreater(ax.get_ylim()[1], 0.0)

    def test_version(self):
        p = swarm("--version")
        self.assertEqual(p.returncode, 0)
        with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
            version = re.search(r"project\(swarmsearch VERSION ([0-9.]+)", f.read()).group(1)
        self.assertTrue(p.stdout.startswith(f"swarm {version} (git "), p.stdout)


class StaleBuildTest(unittest.TestCase):
    """swarm sim rebuilds when a source is newer than the binary: a two-rule ninja build
    (a 'compiler' that copies a script) stands in for the real one, so this takes no time."""

    def test_touch_a_source_and_sim_rebuilds(self):
        if not shutil.which("ninja"):
            self.skipTest("no ninja")
        d = fresh("stale")
        os.makedirs(os.path.join(d, "src"))
        src = os.path.join(d, "src", "sim.sh")
        with open(src, "w") as f:
            f.write('#!/bin/sh\necho "fake swarm-sim $*"\n')
        with open(os.path.join(d, "build.ninja"), "w") as f:
            f.write("rule cp\n  command = mkdir -p world && cp $in $out && chmod +x $out\n"
                    "build world/swarm-sim: cp src/sim.sh\n"
                    "build swarm-sim: phony world/swarm-sim\n")
        env = {"SWARM_BUILD_DIR": d}
        p = swarm("sim", "scenario3", env=env)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("swarm sim: sources changed since the last build: rebuilding swarm-sim", p.stderr)
        self.assertIn("fake swarm-sim " + os.path.join(ROOT, "launch", "scenarios", "scenario3.yaml"), p.stdout)
        p = swarm("sim", "scenario3", env=env)
        self.assertEqual((p.returncode, p.stderr), (0, ""), "up to date, yet a build message")
        t = time.time() + 5
        os.utime(src, (t, t))  # the source changed
        p = swarm("sim", "scenario3", env=env)
        self.assertIn("rebuilding swarm-sim", p.stderr)
        p = swarm("sim", "scenario3", "-q", env=env)
        self.assertEqual(p.stderr, "")
        # -q: a rebuild is silent too
        os.utime(src, (t + 5, t + 5))
        p = swarm("sim", "scenario3", "-q", env=env)
        self.assertEqual((p.returncode, p.stderr), (0, ""))
        self.assertIn("fake swarm-sim", p.stdout)
        # a failing build stops before the stale binary runs
        os.utime(src, (t + 10, t + 10))
        with open(os.path.join(d, "build.ninja"), "w") as f:
            f.write("rule fail\n  command = echo compile error; false\n"
                    "build world/swarm-sim: fail src/sim.sh\nbuild swarm-sim: phony world/swarm-sim\n")
        p = swarm("sim", "scenario3", env=env)
        self.assertEqual(p.returncode, 1)
        self.assertIn("compile error", p.stderr)
        self.assertIn("swarm sim: error: the build failed", p.stderr)
        self.assertNotIn("fake swarm-sim", p.stdout)

    def test_real_build_up_to_date_is_silent(self):
        if not os.path.exists(os.path.join(BIN, "build.ninja")) or not shutil.which("ninja"):
            self.skipTest("no ninja build in SWARM_BIN_DIR")
        plan = subprocess.run(["ninja", "-C", BIN, "-n", "swarm-sim"], stdout=subprocess.PIPE, text=True).stdout
        if "no work to do" not in plan:
            self.skipTest("the build is not up to date")
        p = swarm("sim", "scenario3", "-o", os.path.join(fresh("uptodate"), "run"), *SHORT)
        self.assertNotIn("rebuilding", p.stderr)


TINY = """name: tiny
scenario: {scenario}
runs: 2
set: [grid.cells_x=12, grid.cells_y=12, team.size=2, team.placement=random, time.max_steps=40]
groups:
  - label: A
  - label: B
    set: [{bad}]
metrics: [mission_time_s]
series: [avg_uncertainty]
"""


def tiny(folder, bad="pheromone.revisit=false"):
    path = os.path.join(folder, "tiny.yaml")
    with open(path, "w") as f:
        f.write(TINY.format(scenario=os.path.join(ROOT, "launch", "scenarios", "scenario3.yaml"), bad=bad))
    return path


def experiment(*args):
    return subprocess.run([PY, os.path.join(ROOT, "launch", "tools", "experiment.py"), *args, "--sim", SIM, "-q"],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=240)


class ExperimentCheckTest(unittest.TestCase):
    def test_bad_override_exits_2_before_any_run(self):
        d = fresh("badoverride")
        out = os.path.join(d, "out")
        for bad in ("sensor.no_such_key=1", "sensor.p_detect=7"):
            p = experiment(tiny(d, bad), "--out", out)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("swarm experiment: error: invalid overrides, nothing was run", p.stderr)
            self.assertIn(bad.split("=")[0], p.stderr)
            self.assertFalse(os.path.exists(os.path.join(out, "launch.log")), "a run was launched")
            self.assertFalse(os.path.exists(os.path.join(out, "runs")), "a run was launched")

    def test_provenance_and_resume_with_another_revision(self):
        d = fresh("provenance")
        exp, out = tiny(d), os.path.join(d, "out")
        p = experiment(exp, "--out", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        path = os.path.join(out, "provenance.json")
        doc = json.load(open(path))
        first = doc["created"]
        for k in ("git_revision", "git_dirty", "git_describe", "host", "sim", "sim_version", "started_utc"):
            self.assertIn(k, first)
        head = subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], stdout=subprocess.PIPE, text=True).stdout
        self.assertEqual(first["git_revision"], head.strip())
        self.assertIsInstance(first["git_dirty"], bool)
        # the same revision resumes (and records it)
        p = experiment(exp, "--out", out, "--runs", "3")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(len(json.load(open(path))["resumed"]), 1)
        # runs of another revision: refused, nothing launched
        doc = json.load(open(path))
        doc["created"]["git_revision"] = "0" * 40
        json.dump(doc, open(path, "w"))
        before = open(os.path.join(out, "launch.log")).read()
        p = experiment(exp, "--out", out, "--runs", "4")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--allow-other-revision", p.stderr)
        self.assertIn("0" * 40, p.stderr)
        self.assertEqual(open(os.path.join(out, "launch.log")).read(), before)
        p = experiment(exp, "--out", out, "--runs", "4", "--allow-other-revision")
        self.assertEqual(p.returncode, 0, p.stderr)
        doc = json.load(open(path))
        self.assertTrue(doc["resumed"][-1]["other_revision_allowed"])
        self.assertEqual(doc["created"]["git_revision"], "0" * 40, "the first revision is kept")


if __name__ == "__main__":
    unittest.main(verbosity=2)
