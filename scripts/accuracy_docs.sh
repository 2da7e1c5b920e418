#!/usr/bin/env bash
# Regenerates docs/accuracy.csv (the accuracy-against-cost report), docs/accuracy.png and the
# tables of docs/validation.md.
#   scripts/accuracy_docs.sh [--problem NAME]... [other mps_accuracy options]
# Runs mps_accuracy into out/accuracy (without --problem: every problem, about 40 min on one
# thread; `mps_accuracy --list` names them), then replaces the rows of the problems it ran in
# docs/accuracy.csv; the other problems' rows stay as they are.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="/usr/bin:$PATH" OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
ACCURACY=./build/devel/lib/mps_sim/mps_accuracy
[ -x "$ACCURACY" ] || scripts/build.sh mps_accuracy
"$ACCURACY" --out out/accuracy "$@"
/usr/bin/python3 - out/accuracy/accuracy.csv docs/accuracy.csv <<'PY'
import csv
import sys

new_path, docs_path = sys.argv[1:3]
with open(new_path, newline="") as f:
    reader = csv.DictReader(f)
    fields, new = reader.fieldnames, list(reader)
try:
    with open(docs_path, newline="") as f:
        old = list(csv.DictReader(f))
except FileNotFoundError:
    old = []
ran = list(dict.fromkeys(r["problem"] for r in new))
rows, placed = [], set()
for r in old:  # each problem where it was; the ones just run replaced by their new rows
    p = r["problem"]
    if p not in ran:
        rows.append(r)
    elif p not in placed:
        rows += [n for n in new if n["problem"] == p]
        placed.add(p)
rows += [n for n in new if n["problem"] not in placed]
with open(docs_path, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields, restval="", extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
print(f"accuracy_docs: {len(new)} rows of {', '.join(ran)} in {docs_path} ({len(rows)} rows)")
PY
/usr/bin/python3 scripts/figures/plot_accuracy.py docs/accuracy.csv -o docs/accuracy.png
/usr/bin/python3 scripts/docs_tables.py
