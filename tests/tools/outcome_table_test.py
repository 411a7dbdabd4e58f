"""Tests of tools/outcome_table.py: a cell counts every episode in it (starts and
replicas), not the last one read."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "..", "tools", "outcome_table.py")
FIELDS = ["group", "label", "overrides", "controller", "outcome", "success", "sim_time_s", "time_to_insert_s"]


def table(rows, *args):
    f = tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False, newline="")
    w = csv.DictWriter(f, FIELDS)
    w.writeheader()
    for r in rows:
        w.writerow(dict(zip(FIELDS, r)))
    f.close()
    out = subprocess.run([sys.executable, TOOL, f.name] + list(args), capture_output=True, text=True, check=True)
    return out.stdout


class OutcomeTable(unittest.TestCase):
    def test_every_start_of_a_cell_counts(self):
        rows = [("g", "", "", "pd_l", "estop", 0, 0.1, -1), ("g", "", "", "pd_l", "inserted", 1, 0.5, 0.3),
                ("g", "", "", "pd_l", "estop", 0, 0.2, -1), ("g", "", "", "dwdob", "stuck", 0, 3, -1)]
        out = table(rows)
        self.assertIn("| g | (shipped) | **1/3 inserted**, estop 2 | stuck |", out)

    def test_the_grid_counts_every_start_too(self):
        rows = [("grid", "kp0.1_kd0", "", "pd_l", "stuck", 0, 3, -1),
                ("grid", "kp0.1_kd0", "", "pd_l", "stuck", 0, 3, -1),
                ("grid", "kp0.1_kd0.01", "", "pd_l", "inserted", 1, 0.4, 0.2)]
        out = table(rows, "--grid")
        self.assertIn("| 0.1 | 0/2 inserted, stuck 2 | **inserted** 0.20 s |", out)


if __name__ == "__main__":
    unittest.main()
