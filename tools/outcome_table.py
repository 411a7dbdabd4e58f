#!/usr/bin/env python3
"""Markdown tables of episode outcomes from `fitbench export --format csv`.

Usage:
  fitbench export --suite sensitivity > s.csv && outcome_table.py s.csv
      one row per group and scene-key override (or label), one column per
      controller; a cell is the outcome and, for an e-stop or a success, when;
      over several starts or replicas, the count of each outcome.
  (`fitbench leaderboard --by KEY` pivots any swept key with intervals.)
  fitbench export --suite pd_sweep > p.csv && outcome_table.py p.csv --grid
      the PD sweep: one row per K_P, one column per K_D (from labels kpX_kdY).

Only the standard library.
"""
import argparse
import csv
import re
import sys

ORDER = ["pd_l", "pd_h", "cwdob", "dwdob"]


def cell(r):
    o = r["outcome"]
    if o == "estop":
        return "estop %.2f s" % float(r["sim_time_s"])
    if r["success"] == "1":
        return "**%s** %.2f s" % (o, float(r["time_to_insert_s"]))
    return o


def cells(rs):
    """A cell over every episode in it (its starts and replicas): one episode as
    cell(); several as the count of each outcome, successes first, with n."""
    if len(rs) == 1:
        return cell(rs[0])
    counts = {}
    for r in rs:
        counts[r["outcome"]] = counts.get(r["outcome"], 0) + 1
    ok = sum(r["success"] == "1" for r in rs)
    parts = ["**%d/%d inserted**" % (ok, len(rs))] if ok else ["0/%d inserted" % len(rs)]
    parts += ["%s %d" % (o, c) for o, c in sorted(counts.items()) if o != "inserted"]
    return ", ".join(parts)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("csv")
    p.add_argument("--grid", action="store_true", help="PD sweep: rows K_P, columns K_D, from the labels")
    a = p.parse_args()
    with open(a.csv, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        sys.exit(f"{a.csv}: no episodes")
    if a.grid:
        grid, kps, kds = {}, set(), set()
        for r in rows:
            m = re.fullmatch(r"kp([0-9.e-]+)_kd([0-9.e-]+)", r.get("label", ""))
            if not m:
                continue
            kp, kd = float(m.group(1)), float(m.group(2))
            kps.add(kp)
            kds.add(kd)
            grid.setdefault((kp, kd), []).append(r)
        if not grid:
            sys.exit(f"{a.csv}: no labels of the form kpX_kdY")
        kds = sorted(kds)
        print("| K_P (forces; torques ×5) \\ K_D [s] (forces; torques ×6) | " + " | ".join("%g" % d for d in kds) + " |")
        print("|---|" + "---|" * len(kds))
        for kp in sorted(kps):
            print("| %g | " % kp + " | ".join(cells(grid[(kp, d)]) if (kp, d) in grid else "" for d in kds) + " |")
        return
    table, keys, ctrls = {}, [], []
    for r in rows:
        variant = r.get("overrides") or r.get("label") or "(shipped)"
        k = (r["group"], variant)
        if k not in keys:
            keys.append(k)
        if r["controller"] not in ctrls:
            ctrls.append(r["controller"])
        table.setdefault((k, r["controller"]), []).append(r)
    ctrls.sort(key=lambda c: ORDER.index(c) if c in ORDER else len(ORDER))
    print("| group | setting | " + " | ".join(ctrls) + " |")
    print("|---|---|" + "---|" * len(ctrls))
    for k in keys:
        print("| %s | %s | " % k + " | ".join(cells(table[(k, c)]) if (k, c) in table else "" for c in ctrls) + " |")


if __name__ == "__main__":
    main()
