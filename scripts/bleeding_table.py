#!/usr/bin/python3
"""The cut vessel section's bleeding at three squeeze depths, as docs/vessel_bleeding.csv.

    /usr/bin/python3 scripts/bleeding_table.py      # about 10 s; needs the test built:
                                                    # scripts/build.sh validation_vessel_bleeding

Runs the test validation_vessel_bleeding (config/scenes/vessel_cut_2d.yaml squeezed 1, 2.5 and
4 mm and cut at t = 0.05 s, and the 4 mm squeeze without the cut) on one thread, as CTest does,
reads the values it prints, writes docs/vessel_bleeding.csv:
  case, squeeze_mm, pressure_pa (the blood's mean pressure over the 10 ms before the cut),
  leak_rate_m2_s and particles (the leak rate over the 20 ms after the cut, and the particles
  that leaked in them), leaked_m2 and bleeding_events (without the cut: all that leaked over the
  0.1 s run, and the bleeding events)
and refreshes the table in docs/bleeding.md (scripts/docs_tables.py).
"""
import csv
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TEST = os.path.join(ROOT, "build", "devel", "lib", "mps_sim", "validation_vessel_bleeding")
CUT = re.compile(r"cut, ([\d.]+) mm squeeze: blood pressure ([\d.e+-]+) Pa, leak rate "
                 r"([\d.e+-]+) m\^2/s \(([\d.]+) particles")
INTACT = re.compile(r"intact, ([\d.]+) mm squeeze: blood pressure ([\d.e+-]+) Pa, leaked "
                    r"([\d.e+-]+) m\^2, (\d+) bleeding events")


def main():
    if not os.path.exists(TEST):
        sys.exit(f"{TEST} not built (scripts/build.sh validation_vessel_bleeding)")
    env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
    run = subprocess.run([TEST], env=env, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"bleeding_table: the test failed:\n{run.stdout[-2000:]}{run.stderr[-2000:]}")
    rows = []
    for m in CUT.finditer(run.stdout):
        rows.append({"case": "cut", "squeeze_mm": m[1], "pressure_pa": m[2],
                     "leak_rate_m2_s": m[3], "particles": m[4], "leaked_m2": "",
                     "bleeding_events": ""})
    for m in INTACT.finditer(run.stdout):
        rows.append({"case": "no cut", "squeeze_mm": m[1], "pressure_pa": m[2],
                     "leak_rate_m2_s": "", "particles": "", "leaked_m2": m[3],
                     "bleeding_events": m[4]})
    if len(rows) != 4:
        sys.exit(f"bleeding_table: expected 4 cases in the test's output, found {len(rows)}")
    path = os.path.join(ROOT, "docs", "vessel_bleeding.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    print(f"bleeding_table: wrote {os.path.relpath(path, ROOT)}")
    subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "docs_tables.py")], check=True)


if __name__ == "__main__":
    main()
