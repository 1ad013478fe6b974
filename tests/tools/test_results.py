#!/usr/bin/python3
"""Tests of launch/tools/results.py and the statistics it shares (swarmstats, metrics), run by ctest.

No simulation: they read the committed docs/results and synthetic summaries.
    test_results.py ResultsTest
"""
import copy
import json
import math
import os
import re
import shutil
import sys
import tempfile
import unittest

import numpy as np
import scipy.stats

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
TOOLS = os.path.join(ROOT, "launch", "tools")
sys.path.insert(0, TOOLS)
import metrics as reg  # noqa: E402
import results  # noqa: E402
import swarmstats as st  # noqa: E402
import calibrate  # noqa: E402


def summary(mean, sd, n):
    h = st.ci_half_width(sd, n)
    return {"n": n, "mean": mean, "sd": sd, "ci_low": None if h is None else mean - h,
            "ci_high": None if h is None else mean + h}


def data_of(groups, exp="e"):
    """A results.load()-like structure: {exp: {groups: {id: {...}}}} from {id: {metric: (mean, sd, n)}}."""
    gs = {}
    for gid, ms in groups.items():
        gs[gid] = {"id": gid, "label": gid.replace("_", " "), "runs": 10, "status": {"complete": 10, "step_limit": 0},
                   "metrics": {m: summary(*v) for m, v in ms.items()}}
    return {exp: {"doc": {"groups": list(gs.values())}, "groups": gs}}


class StatisticsTest(unittest.TestCase):
    def test_welch_matches_scipy_on_samples(self):
        rng = np.random.default_rng(7)
        a, b = rng.normal(10, 2, 15), rng.normal(12, 5, 40)
        w = st.welch(list(a), list(b))
        ref = scipy.stats.ttest_ind(a, b, equal_var=False)
        self.assertAlmostEqual(w["p"], ref.pvalue, places=12)
        self.assertAlmostEqual(w["diff"], a.mean() - b.mean(), places=12)
        # the CI excludes 0 exactly when the two-sided p-value is below 0.05
        self.assertEqual(w["hi"] < 0 or w["lo"] > 0, ref.pvalue < 0.05)
        # Welch-Satterthwaite df, t quantile of scipy
        va, vb = a.var(ddof=1) / 15, b.var(ddof=1) / 40
        df = (va + vb) ** 2 / (va ** 2 / 14 + vb ** 2 / 39)
        self.assertAlmostEqual(w["df"], df, places=9)
        self.assertAlmostEqual(w["hi"] - w["diff"], scipy.stats.t.ppf(0.975, df) * math.sqrt(va + vb), places=12)

    def test_welch_degenerate(self):
        self.assertIsNone(st.welch(summary(1.0, None, 1), summary(2.0, 1.0, 5)))
        self.assertIsNone(st.welch(None, summary(2.0, 1.0, 5)))
        w = st.welch(summary(3.0, 0.0, 5), summary(3.0, 0.0, 5))
        self.assertEqual((w["diff"], w["lo"], w["hi"]), (0.0, 0.0, 0.0))
        self.assertEqual(results.direction(w, -1), "n.s.")

    def test_describe_ci_is_scipy_t_interval(self):
        x = [3.1, 2.7, 4.4, 3.9, 5.0, 2.2, 3.3]
        d = st.describe(x)
        lo, hi = scipy.stats.t.interval(0.95, len(x) - 1, loc=np.mean(x), scale=scipy.stats.sem(x))
        self.assertAlmostEqual(d["ci_low"], lo, places=12)
        self.assertAlmostEqual(d["ci_high"], hi, places=12)
        self.assertAlmostEqual(st.ci_half_width(d["sd"], len(x)), d["half_width"], places=14)

    def test_direction(self):
        self.assertEqual(results.direction({"diff": -2, "lo": -3, "hi": -1}, -1), "yes")
        self.assertEqual(results.direction({"diff": 2, "lo": 1, "hi": 3}, -1), "opposite")
        self.assertEqual(results.direction({"diff": 0.5, "lo": -1, "hi": 2}, +1), "n.s.")
        self.assertEqual(results.direction(None, +1), "n.s.")


class RegistryTest(unittest.TestCase):
    def test_every_family_is_complete(self):
        for m in reg.REGISTRY:
            self.assertTrue(m.help and m.label, m.key)
            self.assertIn(m.unit, ("s", "%", "m", "B", ""), m.key)
        for name, unit in (("t_eta_0.1_s", "s"), ("coverage_at_20s", "%"), ("revisited_rate_mean_35s", "%"),
                           ("min_distance_m", "m"), ("uncertainty_at_60s", ""), ("eta_auc_60s", "s"),
                           ("confirm_T3_s", "s"), ("deviation_mean", "")):
            self.assertTrue(reg.is_metric(name), name)
            self.assertEqual(reg.unit(name), unit, name)
        self.assertFalse(reg.is_metric("no_such_metric"))
        self.assertEqual(reg.family("t_dev_0.01_s"), "t_dev_<x>_s")
        self.assertEqual(reg.label("t_eta_0.1_s"), "time to η̄ ≤ 0.1 (s)")
        self.assertEqual(reg.label("confirm_T2_s"), "confirmation of T2 (s)")

    def test_compute_on_a_small_run(self):
        s = {"status": "complete", "mission_time_s": 0.4, "collisions": 2, "min_lambda2": None,
             "targets": [{"id": 1, "confirmed_s": 0.2, "first_detection_s": 0.1}, {"id": 2, "confirmed_s": None}],
             "final_coverage": 0.5}
        cols = {"t_s": [0.0, 0.1, 0.2, 0.3, 0.4], "avg_uncertainty": [0.7, 0.5, 0.3, 0.2, 0.1],
                "deviation": [0.0, 0.2, 0.1, 0.05, 0.0], "coverage": [0.1, 0.2, 0.3, 0.4, 0.5],
                "revisited_rate": [0.0, 0.0, 0.01, 0.01, 0.0]}
        v = reg.compute(s, cols, ["mission_time_s", "completed", "last_confirmation_s", "unconfirmed_targets",
                                  "confirm_T1_s", "confirm_T2_s", "detect_T1_s", "t_eta_0.3_s", "t_dev_0.05_s",
                                  "coverage_at_0.2s", "coverage_at_9s", "final_coverage", "revisited_rate_mean",
                                  "eta_auc_0.2s", "min_lambda2", "collisions", "deviation_max"])
        self.assertEqual(v["mission_time_s"], 0.4)
        self.assertEqual(v["completed"], 1.0)
        self.assertEqual(v["last_confirmation_s"], 0.4)  # T2 unconfirmed counts the end
        self.assertEqual(v["unconfirmed_targets"], 1.0)
        self.assertEqual(v["confirm_T1_s"], 0.2)
        self.assertTrue(math.isnan(v["confirm_T2_s"]))
        self.assertEqual(v["detect_T1_s"], 0.1)
        self.assertEqual(v["t_eta_0.3_s"], 0.2)
        self.assertEqual(v["t_dev_0.05_s"], 0.3)
        self.assertAlmostEqual(v["coverage_at_0.2s"], 30.0)
        self.assertAlmostEqual(v["coverage_at_9s"], 50.0)
        self.assertAlmostEqual(v["final_coverage"], 50.0)
        self.assertAlmostEqual(v["revisited_rate_mean"], 0.4)
        self.assertAlmostEqual(v["eta_auc_0.2s"], (0.7 + 0.5) * 0.1)
        self.assertTrue(math.isnan(v["min_lambda2"]))
        self.assertEqual(v["collisions"], 2.0)
        self.assertEqual(v["deviation_max"], 0.2)
        with self.assertRaises(KeyError):
            reg.compute(s, cols, ["nope"])


class ClaimsTest(unittest.TestCase):
    def claim(self, data, **c):
        base = {"section": "9", "experiment": "e", "claim": "c"}
        return results.evaluate_claim(data, {**base, **c})

    def test_difference(self):
        d = data_of({"A": {"x_s": (10.0, 1.0, 10)}, "B": {"x_s": (20.0, 1.0, 10)}, "C": {"x_s": (10.5, 3.0, 10)}})
        # x_s is not a registered metric: no unit
        sec, claim, meas, verdict = self.claim(d, difference={"metric": "x_s", "groups": ["A", "B"],
                                                              "direction": "lower"},
                                               measured="A − B = {diff} (A {mci:A:x_s}, runs {runs:A})")
        self.assertEqual(verdict, "**holds**")
        self.assertTrue(meas.startswith("A − B = -10.0 ["), meas)
        self.assertIn("runs 10", meas)
        self.assertIn("opposite", self.claim(d, difference={"metric": "x_s", "groups": ["A", "B"],
                                                            "direction": "higher"}, measured="{diff}")[3])
        self.assertEqual(self.claim(d, difference={"metric": "x_s", "groups": ["A", "C"], "direction": "lower"},
                                    measured="{diff}")[3], "not significant")
        # a check appends its yes/no; an unknown group leaves the claim out
        v = self.claim(d, difference={"metric": "x_s", "groups": ["A", "B"], "direction": "lower"},
                       check={"metric": "x_s", "group": "A", "below": 11, "text": "A small"}, measured="{diff}")[3]
        self.assertEqual(v, "**holds**; A small: yes")
        self.assertIsNone(self.claim(d, difference={"metric": "x_s", "groups": ["A", "Z"], "direction": "lower"},
                                     measured="{diff}"))
        with self.assertRaises(results.ClaimError):
            self.claim(d, difference={"metric": "x_s", "groups": ["A", "B"], "direction": "lower"},
                       measured="{steps}")

    def test_trend_and_flat(self):
        d = data_of({"g1": {"mission_time_s": (30.0, 1.0, 10)}, "g2": {"mission_time_s": (20.0, 1.0, 10)},
                     "g3": {"mission_time_s": (20.1, 1.0, 10)}})
        t = {"metric": "mission_time_s", "groups": ["g1", "g2", "g3"], "direction": "lower"}
        _, _, meas, verdict = self.claim(d, trend=t, measured="AMCT {values}; steps {steps}")
        self.assertEqual(verdict, "partly (overall yes, not monotone); adjacent steps significant: 1 of 2")
        self.assertIn("g1: 30.0 s [", meas)
        self.assertIn("g1→g2: -10.0 s [", meas)
        _, _, _, verdict = self.claim(d, trend={**t, "flat_last": True}, measured="{values}")
        self.assertEqual(verdict, "**holds**; adjacent steps significant: 1 of 2; flattens at the end: yes (last step n.s.)")
        _, _, _, verdict = self.claim(d, trend={**t, "direction": "higher"}, measured="{values}")
        self.assertTrue(verdict.startswith("**does not hold** (opposite trend)"))
        v = self.claim(d, flat=t, verdicts={"n.s.": "flat", "yes": "still falling"}, measured="{steps}")[3]
        self.assertEqual(v, "flat")

    def test_zero_and_each_against(self):
        d = data_of({"A": {"collisions": (0.0, 0.0, 10), "m_s": (5.0, 1.0, 10)},
                     "B": {"collisions": (0.3, 0.5, 10), "m_s": (9.0, 1.0, 10)},
                     "base": {"collisions": (0.0, 0.0, 10), "m_s": (7.0, 1.0, 10)}})
        z = {"metric": "collisions", "in": [{"experiment": "e", "groups": ["A"], "tag": "S1", "where": "one"},
                                            {"experiment": "e", "groups": ["B"], "tag": "S2", "where": "two"}]}
        _, _, meas, verdict = self.claim(d, zero=z, measured="{counts}")
        self.assertEqual(meas, "A (S1): 0 in 10 runs; B (S2): 3 in 10 runs")
        self.assertEqual(verdict, "**holds** in one; not in every two run (see the counts)")
        z1 = {"metric": "collisions", "in": [z["in"][0]]}
        self.assertEqual(self.claim(d, zero=z1, measured="{counts}")[3], "**holds**")
        e = {"base": "base", "metrics": [{"metric": "m_s", "name": "m", "direction": "lower"}]}
        _, _, meas, verdict = self.claim(d, each_against=e, measured="{each}")
        self.assertEqual(verdict, "**yes** for A")
        self.assertTrue(meas.startswith("A: m -2 ["), meas)
        e["metrics"][0]["direction"] = "higher"
        e["metrics"].append({"metric": "m_s", "name": "again", "direction": "lower"})
        self.assertEqual(self.claim(d, each_against=e, verdicts={"no": "none"}, measured="{each}")[3], "none")


class ReportTest(unittest.TestCase):
    def test_committed_results_md_is_reproduced(self):
        """RESULTS.md is regenerated byte for byte from the committed summaries, claims and discussion."""
        with tempfile.TemporaryDirectory() as tmp:
            docs = os.path.join(tmp, "docs")
            shutil.copytree(os.path.join(ROOT, "docs", "results"), os.path.join(docs, "results"))
            self.assertEqual(results.main(["--docs", docs]), 0)
            with open(os.path.join(docs, "RESULTS.md"), "rb") as f:
                new = f.read()
        with open(os.path.join(ROOT, "docs", "RESULTS.md"), "rb") as f:
            self.assertEqual(new, f.read(), "docs/RESULTS.md is not what results.py writes from docs/results")

    def test_every_declared_claim_is_evaluated(self):
        spec = results.load_spec()
        data = results.load(os.path.join(ROOT, "docs"), list(spec["tables"]))
        for c in spec["claims"]:
            row = results.evaluate_claim(data, c)
            self.assertIsNotNone(row, c["claim"])
            self.assertNotIn("{", row[2], c["claim"])
        for e, ms in spec["tables"].items():
            self.assertTrue(os.path.exists(os.path.join(ROOT, "launch", "experiments", f"{e}.yaml")), e)
            for m in ms:
                self.assertTrue(reg.is_metric(m), m)

    def test_a_changed_summary_changes_the_verdict(self):
        spec = results.load_spec()
        data = results.load(os.path.join(ROOT, "docs"), list(spec["tables"]))
        c = next(c for c in spec["claims"] if c.get("experiment") == "s57_cooperation" and "difference" in c)
        self.assertEqual(results.evaluate_claim(data, c)[3], "**holds**")
        d2 = copy.deepcopy(data)
        g = d2["s57_cooperation"]["groups"]
        g["B_cooperative"]["metrics"]["mission_time_s"] = dict(g["A_uncooperative"]["metrics"]["mission_time_s"])
        self.assertEqual(results.evaluate_claim(d2, c)[3], "not significant")


class CalibrationTest(unittest.TestCase):
    """launch/tools/calibrate.py without the engine: design decoding, aggregation, Pareto front."""

    def test_decode_encode_round_trip(self):
        p = calibrate.decode([0.5] * len(calibrate.SPACE))
        self.assertAlmostEqual(p["maps.p_max"], 0.795)                    # 0.6 + 0.5 * 0.39
        self.assertEqual(p["maps.fusion"], "evidence")                    # [0.5, 1) -> the second
        self.assertAlmostEqual(p["planner.lambda_b"], math.sqrt(0.02 * 5), places=3)  # log midpoint 0.316
        self.assertEqual(p["planner.horizon"], 3)                         # 2, 3, 4: the middle third
        self.assertEqual(calibrate.decode(calibrate.encode(p)), p)

    def test_aggregate_distance_and_claims(self):
        """Every group confirms T_j at 10 j s in run 1 and 10 j + 2 s in run 2 (mean 10 j + 1), except
        S1_off T3, unconfirmed in run 2 at mission end 50 s: mean (30 + 50) / 2 = 40."""
        rows = []
        for g in calibrate.GROUPS:
            for seed in (1, 2):
                r = {"stage": "lhs", "point": "0", **{k: "1" for k in calibrate.NAMES}, "group": g, "seed": str(seed),
                     "status": "complete", "mission_time_s": "50" if g == "S1_off" else "40",
                     "t_eta_0.1_s": "20", "last_confirmation_s": "30", "cpu_s": "0.5"}
                for j in (1, 2, 3):
                    r[f"confirm_T{j}_s"] = str(10 * j + 2 * (seed - 1))
                if g == "S1_off" and seed == 2:
                    r["confirm_T3_s"] = ""
                    r["last_confirmation_s"] = "50"
                rows.append(r)
        (a,) = calibrate.aggregate(rows)
        self.assertEqual(a["S1_off_T3"], 40.0)
        self.assertEqual(a["S1_off_T3_unconfirmed"], 1)
        errs = [(10 * j + 1 if (g, j) != ("S1_off", 3) else 40.0) - t for (g, j), t in calibrate.PAPER.items()]
        self.assertAlmostEqual(a["distance_rms_s"], math.sqrt(sum(e * e for e in errs) / 12))
        self.assertEqual(a["d_last_confirmation_s"], 30 - 40)   # on 30, off (30 + 50) / 2
        self.assertEqual(a["d_mission_time_s"], 40 - 50)
        self.assertEqual(a["cpu_s"], 4.0)

    def test_pareto_front(self):
        pts = [{"x": 1, "y": 5}, {"x": 2, "y": 3}, {"x": 3, "y": 4}, {"x": 4, "y": 1}, {"x": 2, "y": 6}]
        self.assertEqual(calibrate.pareto(pts, "x", "y"), [0, 1, 3])  # (3, 4) and (2, 6) are dominated


if __name__ == "__main__":
    unittest.main(verbosity=2)
