#!/usr/bin/env python3
"""Time two commands side by side: A B A B ..., whole processes.

Each run's wall time (monotonic clock around the child) and CPU time (the
child's user + system, from the kernel's accounting) are recorded; the ratio
A/B is taken pair by pair, so a drift of the machine's speed during the call
cancels. Prints min, median and max of each, and the median paired ratio.

  tools/side_by_side.py -n 5 --a 'build/fitbench run fits --db /tmp/a.db --force --quiet' \
                              --b 'OLD/fitbench run fits --db /tmp/b.db --force --quiet'
"""
import argparse
import os
import resource
import shlex
import statistics
import subprocess
import sys
import time


def run(cmd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    rc = subprocess.call(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL)
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return rc, wall, cpu


def summary(xs):
    return "%.3f / %.3f / %.3f" % (min(xs), statistics.median(xs), max(xs))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("-n", type=int, default=5, help="pairs (default 5)")
    p.add_argument("--warmup", type=int, default=1, help="uncounted pairs first (default 1)")
    p.add_argument("--a", required=True, help="command A (split as a shell splits words)")
    p.add_argument("--b", required=True, help="command B, the baseline")
    args = p.parse_args()
    if args.n < 1 or args.warmup < 0:
        p.error("-n must be >= 1 and --warmup >= 0")
    a, b = shlex.split(args.a), shlex.split(args.b)
    rows = {"A": [], "B": []}
    for i in range(args.warmup + args.n):
        for name, cmd in (("A", a), ("B", b)):
            rc, wall, cpu = run(cmd)
            if rc != 0:
                print(f"side_by_side: command {name} exited {rc}: {' '.join(cmd)}", file=sys.stderr)
                return 1
            if i >= args.warmup:
                rows[name].append((wall, cpu))
    for name in ("A", "B"):
        print(f"{name}: wall s (min / median / max) {summary([w for w, _ in rows[name]])}; "
              f"cpu s {summary([c for _, c in rows[name]])}")
    wall_ratio = [x[0] / y[0] for x, y in zip(rows["A"], rows["B"])]
    cpu_ratio = [x[1] / y[1] for x, y in zip(rows["A"], rows["B"])]
    print(f"A/B paired ({args.n} pairs): wall {summary(wall_ratio)}; cpu {summary(cpu_ratio)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
