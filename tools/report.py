#!/usr/bin/env python3
"""fitbench report: plots of the paper's kinds from an exported results CSV and
the per-cycle traces it names. Called by `fitbench report --out DIR`.

Usage: report.py EPISODES.csv OUT_DIR

Writes OUT_DIR/*.png, OUT_DIR/report.md and OUT_DIR/report.html (images inlined
as base64, so the HTML opens offline). matplotlib (Debian python3-matplotlib) with
the non-interactive Agg backend; only the standard library otherwise.
"""
import argparse
import base64
import csv
import html
import math
import os
import sys
from collections import OrderedDict, defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ORDER = ["pd_l", "pd_h", "cwdob", "dwdob"]


def name(r):
    """The controller as the leaderboard shows it: with its variant label and its
    scene-key overrides, if any."""
    v = r["controller"] + ("/" + r["label"] if r.get("label") else "")
    return v + (" [%s]" % r["overrides"] if r.get("overrides") else "")


variant_name = name  # main() uses `name` for figure names


def controllers_in(rows):
    def rank(c):
        base = c.split("/")[0]
        return (ORDER.index(base) if base in ORDER else 99, c)
    return sorted({name(r) for r in rows}, key=rank)


def read_trace(path):
    """The control phase of a trace (rows from the controller's first cycle on;
    the seating rows, phase `seat`, are the harness's)."""
    if not path or not os.path.exists(path):
        return None
    cols = defaultdict(list)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row.get("phase") == "seat":
                continue
            for k, v in row.items():
                try:
                    cols[k].append(float(v))
                except ValueError:
                    cols[k].append(float("nan"))
    return cols if cols.get("t_s") else None


def wilson(k, n, z=1.959963984540054):
    if n == 0:
        return 0.0, 1.0
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def save(fig, out, name, figures, caption, laid_out=False):
    path = os.path.join(out, name)
    if not laid_out:
        fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    figures.append((name, caption))


def exp1_figures(rows, out, figures):
    runs = [r for r in rows if r["group"] == "exp1"]
    traced = [(r, read_trace(r["trace_path"])) for r in runs]
    traced = [(r, t) for r, t in traced if t]
    if not traced:
        return
    traced.sort(key=lambda rt: controllers_in(runs).index(rt[0]["controller"]))
    fig, axes = plt.subplots(5, 1, figsize=(8, 11), sharex=True)
    for r, t in traced:
        label = "%s (%s)" % (r["controller"], r["outcome"])
        for ax, key, unit in zip(axes, ["Fx_N", "Fy_N", "Tx_Nm", "Ty_Nm"], ["N", "N", "N m", "N m"]):
            ax.plot(t["t_s"], t[key], label=label, lw=1)
            ax.set_ylabel("%s [%s]" % (key.split("_")[0], unit))
        axes[4].plot(t["t_s"], [1e3 * d for d in t["depth_m"]], label=label, lw=1)
    axes[4].set_ylabel("depth [mm]")
    axes[4].set_xlabel("time since the controller started [s]")
    axes[0].legend(fontsize=8)
    axes[0].set_title("Experiment 1: measured wrench (sensor frame) and insertion depth")
    save(fig, out, "exp1_wrench_depth.png", figures,
         "Experiment 1 (paper fig. 5 kind): Fx, Fy, Tx, Ty at the F/T sensor and depth of the peg tip below the entry.")
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for r, t in traced:
        label = "%s (%s)" % (r["controller"], r["outcome"])
        axes[0].plot(t["t_s"], t["E_port_J"], label=label, lw=1)
        axes[1].plot(t["t_s"], t["rho_J"], label=label, lw=1)
    axes[0].set_ylabel("E_port [J]")
    axes[1].set_ylabel("passivity residual ρ [J]")
    axes[1].axhline(0.0, color="k", lw=0.5)
    axes[1].set_xlabel("time since the controller started [s]")
    axes[0].legend(fontsize=8)
    axes[0].set_title("Experiment 1: cumulative port energy and passivity residual")
    save(fig, out, "exp1_passivity.png", figures,
         "Experiment 1 (paper fig. 6 kind): E_port = ∫F_extᵀẋ dt and ρ = ΔS − E_port (ρ > 0: energy injected).")


def exp2_figures(rows, out, figures):
    runs = [r for r in rows if r["group"] == "exp2"]
    if not runs:
        return
    for c in controllers_in(runs):
        mine = [(r, read_trace(r["trace_path"])) for r in runs if r["controller"] == c]
        mine = [(r, t) for r, t in mine if t]
        if not mine:
            continue
        fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        for r, t in mine:
            axes[0].plot(t["t_s"], [1e3 * x for x in t["tilt_rad"]], lw=0.8)
            axes[1].plot(t["t_s"], [1e3 * d for d in t["depth_m"]], lw=0.8)
        ok = sum(r["success"] == "1" for r, _ in mine)
        axes[0].set_ylabel("tilt of peg to bore [mrad]")
        axes[1].set_ylabel("depth [mm]")
        axes[1].set_xlabel("time since the controller started [s]")
        axes[0].set_title("Experiment 2, %s: %d trials, %d inserted" % (c, len(mine), ok))
        save(fig, out, "exp2_%s.png" % c, figures,
             "Experiment 2 (paper fig. 7 kind), %s: orientation and depth of the %d trials." % (c, len(mine)))


def clearance_figure(rows, out, figures, bins=8):
    """Success against the realized diametral clearance (as `fitbench leaderboard
    --by clearance`): per size, equal-width bins from the smallest to the largest
    clearance; per controller the rate and its 95 % Wilson interval as a band."""
    iso = [r for r in rows if "/" in r["fit"]]  # ISO 286 fits only: connectors and threads are nominal
    for d in sorted({float(r["diameter_mm"]) for r in iso}):
        mine = [r for r in iso if float(r["diameter_mm"]) == d]
        cs = [2e6 * float(r["radial_clearance_m"]) for r in mine]
        lo, hi = min(cs), max(cs)
        if hi - lo < 1e-9:
            continue
        w = (hi - lo) / bins
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for ctrl in controllers_in(mine):
            k, n = [0] * bins, [0] * bins
            for r, c in zip(mine, cs):
                if name(r) != ctrl:
                    continue
                b = min(bins - 1, int((c - lo) / w))
                n[b] += 1
                k[b] += r["success"] == "1"
            xs = [lo + (b + 0.5) * w for b in range(bins) if n[b]]
            ys = [k[b] / n[b] for b in range(bins) if n[b]]
            band = [wilson(k[b], n[b]) for b in range(bins) if n[b]]
            line, = ax.plot(xs, ys, marker="o", label=ctrl)
            ax.fill_between(xs, [x[0] for x in band], [x[1] for x in band], color=line.get_color(), alpha=0.15)
        ax.set_xlabel("realized diametral clearance [µm] (negative: interference)")
        ax.set_ylabel("success rate (band: 95% Wilson interval)")
        ax.set_ylim(-0.05, 1.05)
        ax.set_title("%g mm: success against realized clearance, %d bins" % (d, bins))
        ax.legend(fontsize=7, ncol=2)
        save(fig, out, "success_vs_clearance_%gmm.png" % d, figures,
             "Success rate against realized clearance per controller at %g mm (%d episodes)." % (d, len(mine)))


def graded_figures(rows, out, figures):
    """Per scene and variant: the depth fraction's distribution (every episode a
    dot, the quartiles a bar), and the share of episodes that reached 50 % and
    100 % of the target depth by each time, with its 95 % Wilson band."""
    for scene in sorted({r["scene"] for r in rows}):
        mine = [r for r in rows if r["scene"] == scene and r.get("depth_fraction") not in (None, "")]
        variants = controllers_in(mine)
        if not mine or not variants:
            continue
        fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 0.3 * len(variants) + 2.5),
                                      gridspec_kw={"width_ratios": [1.2, 1, 1]})
        t_end = max(float(r["sim_time_s"]) for r in mine)
        ts = [t_end * i / 200 for i in range(201)]
        cmap = plt.get_cmap("tab20")
        for i, v in enumerate(variants):
            vr = [r for r in mine if name(r) == v]
            d = sorted(float(r["depth_fraction"]) for r in vr)
            a.scatter(d, [i] * len(d), s=8, color=cmap(i % 20))
            q = [d[int(round(p * (len(d) - 1)))] for p in (0.25, 0.5, 0.75)]
            a.plot([q[0], q[2]], [i, i], color=cmap(i % 20), lw=3, alpha=0.5)
            a.plot([q[1]], [i], marker="|", color="k", ms=10)
            for ax, col in ((b, "time_to_depth_50_s"), (c, "time_to_depth_100_s")):
                reached = [float(r[col]) for r in vr]
                k = [sum(0 <= x <= t for x in reached) for t in ts]
                line, = ax.plot(ts, [x / len(vr) for x in k], color=cmap(i % 20), lw=1, label=v)
                band = [wilson(x, len(vr)) for x in k]
                ax.fill_between(ts, [x[0] for x in band], [x[1] for x in band], color=line.get_color(), alpha=0.08)
        a.set_yticks(range(len(variants)))
        a.set_yticklabels(variants, fontsize=7)
        a.set_xlabel("depth reached / target depth (bar: quartiles, |: median)")
        for ax, what in ((b, "50 %"), (c, "100 %")):
            ax.set_xlabel("time since the controller started [s]")
            ax.set_ylabel("share of episodes at %s of the target depth" % what)
            ax.set_ylim(-0.02, 1.02)
        c.legend(fontsize=6, ncol=1, loc="upper left", bbox_to_anchor=(1.01, 1.0))
        a.set_title("%s: depth fraction per variant" % scene)
        b.set_title("time to 50 % depth (band: 95 % Wilson)")
        c.set_title("time to the target depth")
        save(fig, out, "graded_%s.png" % scene, figures,
             "%s: graded outcomes per variant: the depth fraction of every episode, and the cumulative share of "
             "episodes that reached 50 %% and 100 %% of the target depth over time (%d episodes)." % (scene, len(mine)))


def history_figures(path, out, figures):
    """Each headline metric over the recorded history (nightly runs), one line per
    suite and controller, in recording order, labelled by code version."""
    with open(path, newline="") as f:
        hist = list(csv.DictReader(f))
    for metric in sorted({h["metric"] for h in hist}):
        mine = [h for h in hist if h["metric"] == metric]
        times = sorted({h["recorded_at"] for h in mine})
        if not times:
            continue
        fig, ax = plt.subplots(figsize=(8, 4))
        for key in sorted({(h["suite"], h["controller"]) for h in mine}):
            pts = sorted((h["recorded_at"], float(h["value"])) for h in mine if (h["suite"], h["controller"]) == key)
            ax.plot([times.index(t) for t, _ in pts], [v for _, v in pts], marker="o", label="%s/%s" % key)
        versions = {}
        for h in mine:
            versions.setdefault(h["recorded_at"], h["code_version"])
        ax.set_xticks(range(len(times)))
        ax.set_xticklabels([versions[t][:12] for t in times], rotation=45, ha="right", fontsize=7)
        ax.set_ylabel(metric)
        ax.legend(fontsize=6, ncol=2)
        fig.tight_layout()
        save(fig, out, "history_%s.png" % metric, figures, "History of %s per suite and controller." % metric)


def screw_figures(rows, out, figures):
    """Drive torque and depth against turns for the traced screw-driving episodes
    with a coaxial start, one line per controller."""
    runs = [r for r in rows if r["trace_path"] and float(r.get("turns") or 0) > 0
            and float(r["misalign_x_rad"]) == 0 and float(r["misalign_y_rad"]) == 0]
    traces = [(r, read_trace(r["trace_path"])) for r in runs]
    traces = [(r, t) for r, t in traces if t and "drive_torque_Nm" in t]
    if not traces:
        return
    for scene in sorted({r["scene"] for r, _ in traces}):
        mine = [(r, t) for r, t in traces if r["scene"] == scene]
        fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        for r, t in mine:
            turns = [-(w - t["twist_rad"][0]) / (2 * math.pi) for w in t["twist_rad"]]
            label = "%s: %s" % (name(r), r["outcome"])
            a.plot(turns, [q * 1e3 for q in t["drive_torque_Nm"]], lw=0.8, label=label)
            b.plot(turns, [d * 1e3 for d in t["depth_m"]], lw=0.8, label=label)
        a.set_ylabel("spindle torque [mN m]")
        b.set_ylabel("depth [mm]")
        b.set_xlabel("turns driven")
        a.legend(fontsize=6)
        save(fig, out, "screw_%s.png" % scene, figures,
             "%s, coaxial start: spindle torque and depth against turns (one pitch per turn once "
             "engaged; the torque's first spike is the spin-up at the clutch limit)." % scene)


def traced_group_figures(rows, out, figures):
    """Every traced group: one panel per controller variant (its outcome counts in
    the title), |F| and depth over time, one colour per start (the tilts in the
    shared legend), each panel's time axis cut to where its traces settle or end,
    plus a margin."""
    groups = sorted({r["group"] or "(no group)" for r in rows if r["trace_path"]})
    for g in groups:
        runs = [r for r in rows if (r["group"] or "(no group)") == g and r["trace_path"]]
        traced = [(r, read_trace(r["trace_path"])) for r in runs]
        traced = [(r, t) for r, t in traced if t]
        if not traced:
            continue
        for _, t in traced:  # |F| once per trace
            t["F_N"] = [math.sqrt(x * x + y * y + z * z) for x, y, z in zip(t["Fx_N"], t["Fy_N"], t["Fz_N"])]
        variants = controllers_in([r for r, _ in traced])
        start = lambda r: (float(r["misalign_x_rad"]), float(r["misalign_y_rad"]))
        starts = sorted({start(r) for r, _ in traced})
        cmap = plt.get_cmap("tab10" if len(starts) <= 10 else "tab20")
        colour = {s: cmap(i % cmap.N) for i, s in enumerate(starts)}
        ncol = min(4, len(variants))
        blocks = (len(variants) + ncol - 1) // ncol
        fig, axes = plt.subplots(2 * blocks, ncol, figsize=(3.8 * ncol + 2.2, 4.2 * blocks + 0.6), squeeze=False)
        f_max = max(max(t["F_N"]) for _, t in traced)
        ends = []
        for j, v in enumerate(variants):
            top, bottom = axes[2 * (j // ncol)][j % ncol], axes[2 * (j // ncol) + 1][j % ncol]
            mine = [(r, t) for r, t in traced if name(r) == v]
            for r, t in mine:
                top.plot(t["t_s"], t["F_N"], lw=0.9, color=colour[start(r)])
                bottom.plot(t["t_s"], [1e3 * d for d in t["depth_m"]], lw=0.9, color=colour[start(r)])
            t_end = max(activity_end(r, t) for r, t in mine)
            t_end = min(t_end * 1.15 + 0.02, max(t["t_s"][-1] for _, t in mine))
            ends.append(t_end)
            counts = defaultdict(int)
            for r, _ in mine:
                counts[r["outcome"]] += 1
            top.set_title("%s: %s" % (v, ", ".join("%s %d" % kv for kv in sorted(counts.items()))), fontsize=8)
            top.set_ylim(0, 1.05 * f_max)
            top.set_ylabel("|F| at the sensor [N]", fontsize=8)
            bottom.set_ylabel("depth [mm]", fontsize=8)
            bottom.set_xlabel("time since the controller started [s]", fontsize=8)
            for ax in (top, bottom):
                ax.set_xlim(0, t_end)
            lo, hi = bottom.get_ylim()  # at least 1 mm of depth: a stuck peg's µm creep is not drawn as motion
            if hi - lo < 1.0:
                mid = 0.5 * (lo + hi)
                bottom.set_ylim(mid - 0.5, mid + 0.5)
            bottom.ticklabel_format(axis="y", useOffset=False)
        for j in range(len(variants), blocks * ncol):  # empty cells of the last block
            axes[2 * (j // ncol)][j % ncol].axis("off")
            axes[2 * (j // ncol) + 1][j % ncol].axis("off")
        handles = [plt.Line2D([], [], color=colour[s], lw=1.5) for s in starts]
        fig.legend(handles, ["tilt (%.1f, %.1f) mrad" % (1e3 * s[0], 1e3 * s[1]) for s in starts], fontsize=7,
                   loc="upper right", title="start", title_fontsize=8)
        fig.tight_layout(rect=(0, 0, 1 - 1.9 / (3.8 * ncol + 2.2), 1))
        fname = "group_%s.png" % "".join(c if c.isalnum() else "_" for c in g)
        save(fig, out, fname, figures,
             "Group %s: |F| and depth per controller (one panel each, its outcomes in the title), one colour per "
             "start; each panel's time axis ends where its traces settle or end (%.2f-%.2f s)." % (g, min(ends), max(ends)),
             laid_out=True)


def activity_end(r, t):
    """When a trace stops changing: the last time its |F| (F_N) is more than 5 %
    of its range from its final value, or its depth more than 1 % (at least 1 µm)."""
    ts, f, d = t["t_s"], t["F_N"], t["depth_m"]
    tol_f = 0.05 * (max(f) - min(f)) + 1e-9
    tol_d = max(0.01 * (max(d) - min(d)), 1e-6)
    last = 0.0
    for i in range(len(ts)):
        if abs(f[i] - f[-1]) > tol_f or abs(d[i] - d[-1]) > tol_d:
            last = ts[i]
    return min(last, float(r["sim_time_s"]) if r.get("sim_time_s") else last)


def read_csv(path):
    if not path or not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def success_chart(board_rows, out, figures):
    """Per leaderboard table: every row's success rate with its 95 % interval (the
    leaderboard's: Wilson, or stratified bootstrap with replicas) and its tie group."""
    for table in OrderedDict((r["table"], 1) for r in board_rows):
        mine = [r for r in board_rows if r["table"] == table]
        fig, ax = plt.subplots(figsize=(8, 0.32 * len(mine) + 1.4))
        for i, r in enumerate(mine):
            rate, lo, hi = float(r["rate"]), float(r["ci_lo"]), float(r["ci_hi"])
            ax.errorbar([rate], [i], xerr=[[max(0.0, rate - lo)], [max(0.0, hi - rate)]], fmt="o", color="C0", capsize=3)
            ax.text(1.02, i, "%s  %s/%s" % (r["group"], r["successes"], r["n"]), va="center", fontsize=7,
                    transform=ax.get_yaxis_transform())
        ax.set_yticks(range(len(mine)))
        ax.set_yticklabels([r["row"] for r in mine], fontsize=7)
        ax.invert_yaxis()
        ax.set_xlim(-0.02, 1.02)
        ax.set_xlabel("success rate (bar: 95 % interval; right: tie group, successes/episodes)")
        ax.set_title(table, fontsize=9)
        fname = "success_%s.png" % "".join(c if c.isalnum() else "_" for c in table)
        save(fig, out, fname, figures,
             "%s: success of every leaderboard row with its 95 %% interval; rows sharing a letter do not differ "
             "(Boschloo, Holm)." % table)


def sweep_figures(swept, out, figures):
    """Per table, variant and swept field (a configuration field that splits the
    variant's rows): success with its interval and the depth fraction's median and
    quartiles against the field's value."""
    keys = OrderedDict(((r["table"], r["variant"], r["field"]), 1) for r in swept)
    for table, variant, field in keys:
        pts = [r for r in swept if (r["table"], r["variant"], r["field"]) == (table, variant, field)]
        if len({r["value"] for r in pts}) < 2:
            continue
        try:
            xs = [float(r["value"]) for r in pts]
            numeric = True
        except ValueError:
            xs, numeric = list(range(len(pts))), False
        order = sorted(range(len(pts)), key=lambda i: (xs[i], pts[i]["value"]))
        pts = [pts[i] for i in order]
        xs = [xs[i] for i in order] if numeric else list(range(len(pts)))
        fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
        rate = [float(r["rate"]) for r in pts]
        a.errorbar(xs, rate, yerr=[[max(0.0, x - float(r["ci_lo"])) for x, r in zip(rate, pts)],
                                   [max(0.0, float(r["ci_hi"]) - x) for x, r in zip(rate, pts)]], fmt="o-", capsize=3)
        q50 = [float(r["depth_q50"]) for r in pts]
        b.errorbar(xs, q50, yerr=[[max(0.0, x - float(r["depth_q25"])) for x, r in zip(q50, pts)],
                                  [max(0.0, float(r["depth_q75"]) - x) for x, r in zip(q50, pts)]], fmt="s-", capsize=3,
                   color="C1")
        for ax in (a, b):
            ax.set_xlabel(field)
            if not numeric:
                ax.set_xticks(xs)
                ax.set_xticklabels([r["value"] for r in pts], rotation=30, ha="right", fontsize=7)
        a.set_ylabel("success rate (95 % interval)")
        a.set_ylim(-0.05, 1.05)
        b.set_ylabel("depth fraction: median (bar: q25-q75)")
        a.set_title("%s: success against %s" % (variant, field), fontsize=9)
        b.set_title("%s" % table, fontsize=9)
        fname = "sweep_%s.png" % "".join(c if c.isalnum() else "_" for c in "%s_%s_%s" % (table, variant, field))
        save(fig, out, fname, figures,
             "%s, %s: success (with its interval) and the depth fraction against %s (%d values)."
             % (table, variant, field, len(pts)))


def md_to_html(text):
    """The leaderboard's Markdown (headings, pipe tables, paragraphs) as HTML."""
    h, rows = [], []

    def cells(line):
        parts, cur, esc = [], "", False
        for ch in line.strip()[1:-1]:
            if esc:
                cur += ch
                esc = False
            elif ch == "\\":
                esc = True
            elif ch == "|":
                parts.append(cur.strip())
                cur = ""
            else:
                cur += ch
        parts.append(cur.strip())
        return parts

    def flush():
        if rows:
            head, body = rows[0], [r for r in rows[2:]]
            h.append("<table><tr>%s</tr>" % "".join("<th>%s</th>" % html.escape(c) for c in head))
            h.extend("<tr>%s</tr>" % "".join("<td>%s</td>" % html.escape(c) for c in r) for r in body)
            h.append("</table>")
            rows.clear()

    for line in text.splitlines():
        if line.startswith("|"):
            rows.append(cells(line))
            continue
        flush()
        if line.startswith("#"):
            level = len(line) - len(line.lstrip("#"))
            h.append("<h%d>%s</h%d>" % (level, html.escape(line.lstrip("#").strip()), level))
        elif line.strip():
            h.append("<p>%s</p>" % html.escape(line))
    flush()
    return "\n".join(h)


def main():
    ap = argparse.ArgumentParser(description="fitbench's report: figures, report.md and report.html")
    ap.add_argument("episodes")
    ap.add_argument("out")
    ap.add_argument("--board", help="the leaderboard's Markdown (the report's tables)")
    ap.add_argument("--rows", help="the leaderboard's rows (CSV)")
    ap.add_argument("--swept", help="the rows split by a configuration field, with its value (CSV)")
    ap.add_argument("--history", help="the nightly history (CSV)")
    ap.add_argument("--replays", help="key,file,role of the 3D replays written beside the report")
    a = ap.parse_args()
    src, out = a.episodes, a.out
    replays = {"traced": {}, "worst": {}}
    for r in read_csv(a.replays):
        replays[r["role"]][r["key"]] = r["file"]
    rows = read_csv(src)
    if not rows:
        sys.exit("report.py: %s: no episodes" % src)
    os.makedirs(out, exist_ok=True)
    figures = []
    success_chart(read_csv(a.rows), out, figures)
    sweep_figures(read_csv(a.swept), out, figures)
    traced_group_figures(rows, out, figures)
    exp1_figures(rows, out, figures)
    exp2_figures(rows, out, figures)
    clearance_figure(rows, out, figures)
    graded_figures(rows, out, figures)
    screw_figures(rows, out, figures)
    if a.history:
        history_figures(a.history, out, figures)
    board_md = open(a.board).read() if a.board and os.path.exists(a.board) else ""
    versions = sorted({r["code_version"] for r in rows})
    md = ["# fitbench report", "", "%d episodes; code version %s." % (len(rows), ", ".join(versions)), "",
          "## Leaderboard", "", board_md.rstrip(), ""]
    worst = [(r, replays["worst"][r["key"]]) for r in rows if r["key"] in replays["worst"]]
    if worst:
        md += ["## Replays of each row's worst episode", ""]
        md += ["- [%s on %s %s: %s](%s)" % (variant_name(r), r["scene"], r["fit"], r["outcome"], f) for r, f in worst]
        md.append("")
    traced = [(r, replays["traced"][r["key"]]) for r in rows if r["key"] in replays["traced"]]
    if traced:
        md += ["## Replays of the traced episodes", ""]
        md += ["- [%s, %s, %s](%s)" % (variant_name(r), r["fit"], r["outcome"], f) for r, f in traced]
        md.append("")
    md += ["## Figures", ""]
    for fname, caption in figures:
        md += ["![%s](%s)" % (caption, fname), "", caption, ""]
    if not figures:
        md.append("(no figures: suites write traces for entries with `trace: true`)")
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    h = ["<!doctype html><html><head><meta charset='utf-8'><title>fitbench report</title>",
         "<style>body{font-family:sans-serif;max-width:80em;margin:auto}table{border-collapse:collapse;font-size:80%}"
         "td,th{border:1px solid #999;padding:2px 6px}img{max-width:100%}</style></head><body>",
         "<h1>fitbench report</h1><p>%d episodes; code version %s.</p>" % (len(rows), html.escape(", ".join(versions))),
         "<h2>Leaderboard</h2>", md_to_html(board_md)]
    for title, items in (("Replays of each row's worst episode", worst), ("Replays of the traced episodes", traced)):
        if items:
            h.append("<h2>%s</h2><ul>%s</ul>" % (title, "".join(
                "<li><a href='%s'>%s, %s, %s</a></li>" % (html.escape(f), html.escape(variant_name(r)),
                                                           html.escape(r["fit"]), html.escape(r["outcome"]))
                for r, f in items)))
    h.append("<h2>Figures</h2>")
    for fname, caption in figures:
        with open(os.path.join(out, fname), "rb") as f:
            data = base64.b64encode(f.read()).decode()
        h.append("<figure><img alt='%s' src='data:image/png;base64,%s'><figcaption>%s</figcaption></figure>"
                 % (html.escape(fname), data, html.escape(caption)))
    h.append("</body></html>")
    with open(os.path.join(out, "report.html"), "w") as f:
        f.write("\n".join(h) + "\n")


if __name__ == "__main__":
    main()
