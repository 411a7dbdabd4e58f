#!/usr/bin/env python3
"""Checks one replay in headless Chromium (tests/replay/replay_test.sh): the page
loads with no console error and no network request, renders a canvas that is
not blank, and two timeline positions differ where the part moved.

  check_replay.py CHROMIUM REPLAY.html WORKDIR
"""
import json
import os
import re
import subprocess
import sys

from PIL import Image, ImageChops

chromium, page, work = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3]
FLAGS = ["--headless=new", "--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
         "--window-size=1100,700", "--virtual-time-budget=4000", "--disable-background-networking",
         "--no-first-run", "--disable-component-update", "--disable-sync"]
VIEW = (0, 48, 760, 636)  # the 3D view below the text overlay, left of the side panel, above the timeline bar
name = os.path.splitext(os.path.basename(page))[0]
failures = []


def status(frac):
    netlog = os.path.join(work, "%s_%s.netlog.json" % (name, frac))
    out = subprocess.run([chromium] + FLAGS + ["--dump-dom", "--log-net-log=" + netlog,
                                               "file://%s#t=%s&k=10" % (page, frac)],
                         capture_output=True, text=True, timeout=120).stdout
    m = re.search(r'<pre id="status">([^<]*)</pre>', out)
    if not m or not m.group(1):
        failures.append("t=%s: the page never reported ready" % frac)
        return {}
    s = json.loads(m.group(1))
    # Requests the page made: those with a page origin as initiator (the
    # browser's own, such as its component updater, say "not an origin").
    with open(netlog) as f:
        events = json.load(f)["events"]
    requests = sorted({e["params"]["url"] for e in events if "url" in e.get("params", {}) and
                       e["params"].get("initiator", "not an origin") != "not an origin" and
                       not e["params"]["url"].startswith("file://")})
    if requests:
        failures.append("t=%s: network requests: %s" % (frac, requests[:5]))
    if s.get("errors"):
        failures.append("t=%s: console errors: %s" % (frac, s["errors"]))
    if s.get("resources", 0) != 0:
        failures.append("t=%s: %d resources fetched" % (frac, s["resources"]))
    return s


def shot(frac):
    png = os.path.join(work, "%s_%s.png" % (name, frac))
    subprocess.run([chromium] + FLAGS + ["--screenshot=" + png, "file://%s#t=%s&k=10" % (page, frac)],
                   capture_output=True, timeout=120)
    return Image.open(png).convert("RGB").crop(VIEW)


s0, s1 = status("0"), status("1")
a, b = shot("0"), shot("1")
colours = len(a.getcolors(1 << 20) or [])
if colours < 50:
    failures.append("the canvas is blank (%d colours)" % colours)
diff = ImageChops.difference(a, b).convert("L").point(lambda v: 255 if v > 24 else 0)
box = diff.getbbox()
changed = sum(1 for v in diff.getdata() if v)
if not box or changed < 200:
    failures.append("the two timeline positions look the same (%d pixels differ)" % changed)
else:
    # The part's origin on screen, at either position, lies in the changed region.
    box = (box[0] + VIEW[0], box[1] + VIEW[1], box[2] + VIEW[0], box[3] + VIEW[1])  # in page pixels
    near = [p for p in (s0.get("part_px"), s1.get("part_px")) if p and
            box[0] - 20 <= p[0] <= box[2] + 20 and box[1] - 20 <= p[1] <= box[3] + 20]
    if not near:
        failures.append("what changed (%s) is not where the part is (%s, %s)" % (box, s0.get("part_px"), s1.get("part_px")))
for f in failures:
    print("check_replay: %s: %s" % (name, f))
print("check_replay: %s: %d frames, %d colours, %d pixels changed in %s, first frame after %s ms, %d bytes" %
      (name, s0.get("frames", 0), colours, changed, box, s0.get("load_ms"), os.path.getsize(page)))
sys.exit(1 if failures else 0)
