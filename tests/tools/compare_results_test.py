"""Tests of tools/compare_results.py on small synthetic results databases."""
import json
import os
import sqlite3
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "..", "tools", "compare_results.py")


def make_db(rows):
    """rows: list of (config dict, code_version, depth_m, wall_time_s)."""
    path = tempfile.NamedTemporaryFile(suffix=".db", delete=False).name
    con = sqlite3.connect(path)
    con.execute("CREATE TABLE episodes (key TEXT PRIMARY KEY, code_version TEXT, suite TEXT, config_json TEXT, "
                "outcome TEXT, depth_m REAL, wall_time_s REAL)")
    for i, (cfg, version, depth, wall) in enumerate(rows):
        c = dict(cfg, code_version=version)
        con.execute("INSERT INTO episodes VALUES (?,?,?,?,?,?,?)",
                    (f"{version}-{i}", version, "paper", json.dumps(c), "estop", depth, wall))
    con.commit()
    con.close()
    return path


def run(*args):
    return subprocess.run([sys.executable, TOOL] + list(args), capture_output=True, text=True)


A = {"controller": "pd_l", "misalign_rad": [0.02, 0.02]}
B = {"controller": "dwdob", "misalign_rad": [0.02, 0.02]}


class CompareResults(unittest.TestCase):
    def test_same_physics_under_other_versions_and_timings_is_equal(self):
        before = make_db([(A, "v1", 0.001, 1.0), (B, "v1", 0.002, 1.0)])
        after = make_db([(A, "v2", 0.001, 7.0), (B, "v2", 0.002, 0.5)])
        r = run(before, after)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("2 episodes in both, 0 differences", r.stdout)

    def test_a_last_bit_difference_is_reported(self):
        before = make_db([(A, "v1", 0.001, 1.0)])
        after = make_db([(A, "v2", 0.001 + 2.2e-19, 1.0)])  # one ulp of 1e-3 is 2.2e-19
        r = run(before, after)
        self.assertEqual(r.returncode, 1)
        self.assertIn("depth_m", r.stdout)

    def test_the_summary_gives_relative_differences_and_outcome_changes(self):
        before = make_db([(A, "v1", 0.001, 1.0), (B, "v1", 0.002, 1.0)])
        after = make_db([(A, "v2", 0.0011, 1.0), (B, "v2", 0.002, 1.0)])
        r = run(before, after, "--summary")
        self.assertEqual(r.returncode, 1)
        self.assertIn("outcome changed in 0 of 2 episodes", r.stdout)
        self.assertIn("depth_m: 1 of 2 differ, median 9.09e-02, largest 9.09e-02", r.stdout)
        con = sqlite3.connect(after)
        con.execute("UPDATE episodes SET outcome = 'success' WHERE depth_m = 0.002")
        con.commit()
        con.close()
        r = run(before, after, "--summary")
        self.assertIn("outcome changed in 1 of 2 episodes", r.stdout)
        self.assertIn("estop -> success", r.stdout)

    def test_a_missing_episode_is_reported(self):
        before = make_db([(A, "v1", 0.001, 1.0), (B, "v1", 0.002, 1.0)])
        after = make_db([(A, "v2", 0.001, 1.0)])
        r = run(before, after)
        self.assertEqual(r.returncode, 1)
        self.assertIn("only in", r.stdout)

    def test_an_edited_scene_file_matches_only_when_its_text_is_ignored(self):
        before = make_db([(dict(A, scene_sha="aaaa"), "v1", 0.001, 1.0)])
        after = make_db([(dict(A, scene_sha="bbbb"), "v2", 0.001, 1.0)])
        self.assertEqual(run(before, after).returncode, 1)
        r = run(before, after, "--ignore-scene-text")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("1 episodes in both, 0 differences", r.stdout)

    def test_a_bad_file_is_a_usage_error(self):
        r = run("/nonexistent/a.db", "/nonexistent/b.db")
        self.assertEqual(r.returncode, 2)


if __name__ == "__main__":
    unittest.main()
