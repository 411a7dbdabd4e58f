#!/usr/bin/env python3
"""The documentation holds together: every relative Markdown link in the README
and docs/ resolves to a file of the repository, every file of docs/ is linked
from the README, the README stays a front door (at most 300 lines), and nothing
in the tree points outside the repository (../ paths above it, or the brief's
documents, which are not part of it)."""
import pathlib
import re
import subprocess
import sys

root = pathlib.Path(__file__).resolve().parents[2]
failures = []
readme = (root / "README.md").read_text()
if len(readme.splitlines()) > 300:
    failures.append(f"README.md has {len(readme.splitlines())} lines (at most 300: depth goes to docs/)")
docs = sorted((root / "docs").glob("*.md"))
for page in [root / "README.md"] + docs:
    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text()):
        if re.match(r"[a-z]+://", target):
            continue
        if not (page.parent / target).resolve().exists():
            failures.append(f"{page.relative_to(root)}: link to {target}: no such file")
for d in docs:
    if f"docs/{d.name}" not in readme:
        failures.append(f"README.md does not link docs/{d.name}")
try:
    tracked = subprocess.run(["git", "ls-files"], cwd=root, capture_output=True, text=True, check=True).stdout.split()
except (OSError, subprocess.CalledProcessError):  # not a checkout: the source files themselves
    tracked = [str(p.relative_to(root)) for p in root.rglob("*")
               if p.is_file() and not any(part.startswith(("build", ".")) for part in p.relative_to(root).parts)]
outside = re.compile(r"FEASIBILITY\.md|DESIGN\.md|STYLE\.md|\.\./shared/")
for f in tracked:
    p = root / f
    if f == "tests/tools/docs_test.py" or not p.is_file() or p.suffix in {".png", ".db", ".stl", ".glb"}:
        continue
    try:
        text = p.read_text()
    except UnicodeDecodeError:
        continue
    for n, line in enumerate(text.splitlines(), 1):
        if outside.search(line):
            failures.append(f"{f}:{n}: points outside the repository: {line.strip()[:80]}")
for f in failures:
    print("docs_test:", f)
print(f"docs_test: {len(docs)} docs, {len(tracked)} files checked, {len(failures)} failures")
sys.exit(1 if failures else 0)
