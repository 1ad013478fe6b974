"""launch/tools/compose.py: the committed compose files are its output for N = 4, and the
generated file for N agents has exactly the services world, agent1..agentN with their ids."""
import os
import subprocess
import sys
import unittest

import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "launch", "tools", "compose.py")


def generate(*args):
    return subprocess.run([sys.executable, TOOL, *args], check=True, capture_output=True, text=True).stdout


class ComposeTest(unittest.TestCase):
    def test_committed_files_are_the_generated_ones(self):
        with open(os.path.join(ROOT, "docker", "compose.yaml")) as f:
            self.assertEqual(f.read(), generate("--agents", "4"))
        with open(os.path.join(ROOT, "docker", "compose.secure.yaml")) as f:
            self.assertEqual(f.read(), generate("--agents", "4", "--secure"))

    def test_any_team_size(self):
        for n in (1, 8, 64):
            doc = yaml.safe_load(generate("--agents", str(n), "--context", "/src"))
            names = list(doc["services"])
            self.assertEqual(names, ["world"] + [f"agent{i}" for i in range(1, n + 1)])
            for i in range(1, n + 1):
                self.assertIn(f"--id={i}", doc["services"][f"agent{i}"]["command"])
                self.assertEqual(doc["services"][f"agent{i}"]["build"]["context"], "/src")  # the anchor merged
            self.assertIn(f"--set=team.size=${{SWARM_TEAM_SIZE:-{n}}}", doc["services"]["world"]["command"])
            self.assertFalse(any("team.placement" in a for a in doc["services"]["world"]["command"]))
            world = yaml.safe_load(generate("--agents", str(n), "--placement", "random"))["services"]["world"]
            self.assertIn("--set=team.placement=random", world["command"])
            sec = yaml.safe_load(generate("--agents", str(n), "--secure"))
            self.assertEqual(list(sec["services"]), names)

    def test_bad_sizes_are_refused_naming_the_rule(self):
        for bad in ("0", "129", "x"):
            r = subprocess.run([sys.executable, TOOL, "--agents", bad], capture_output=True, text=True)
            self.assertEqual(r.returncode, 2, bad)
            self.assertIn("--agents", r.stderr)
        r = subprocess.run([sys.executable, TOOL, "--agents", "129"], capture_output=True, text=True)
        self.assertIn("outside 1..128", r.stderr)


if __name__ == "__main__":
    unittest.main()
