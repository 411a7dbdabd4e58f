"""Tests of tools/side_by_side.py: its refusals and its paired ratio."""
import os
import re
import subprocess
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "..", "tools", "side_by_side.py")


def run(*args):
    return subprocess.run([sys.executable, TOOL] + list(args), capture_output=True, text=True)


class SideBySide(unittest.TestCase):
    def test_paired_ratio_of_two_known_durations(self):
        # A sleeps twice as long as B: the wall ratio is near 2 and the CPU time near 0.
        r = run("-n", "3", "--warmup", "0", "--a", "sleep 0.3", "--b", "sleep 0.15")
        self.assertEqual(r.returncode, 0, r.stderr)
        m = re.search(r"A/B paired \(3 pairs\): wall [0-9.]+ / ([0-9.]+) / ", r.stdout)
        self.assertIsNotNone(m, r.stdout)
        self.assertGreater(float(m.group(1)), 1.5)
        self.assertLess(float(m.group(1)), 2.5)
        cpu = re.search(r"A: wall s .*; cpu s [0-9.]+ / ([0-9.]+) / ", r.stdout)
        self.assertLess(float(cpu.group(1)), 0.1)

    def test_a_failing_command_is_an_error(self):
        r = run("-n", "1", "--a", "false", "--b", "true")
        self.assertEqual(r.returncode, 1)
        self.assertIn("command A exited 1", r.stderr)

    def test_bad_counts_are_refused(self):
        r = run("-n", "0", "--a", "true", "--b", "true")
        self.assertEqual(r.returncode, 2)
        self.assertIn("-n must be >= 1", r.stderr)


if __name__ == "__main__":
    unittest.main()
