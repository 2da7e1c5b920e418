#!/usr/bin/env python3
"""Table and plot of the vessel variants (scripts/vessel_variants.sh).

For each variant directory under OUT (blood, elastic, empty) reads probes.csv and summary.yaml and
writes OUT/table.csv, OUT/table.md and OUT/variants.png (with --docs also docs/vessel_variants.csv
and docs/vessel_variants.png, and refreshes the table in docs/elasticity.md):

    /usr/bin/python3 scripts/figures/vessel_table.py [OUT] [--docs]

  peak wall deflection   the largest |x - x0| of any wall particle over the run (mm)
  hold deflection        its mean while the jaw holds still (t in [0.3, 0.4] s)
  hold bulge             the largest sideways (z) displacement of the wall in the hold: how far
                         the squeezed cross-section spreads out
  peak jaw force         the largest |F| on the jaw (N), from the jaw's wrench
  hold jaw force         the mean |F| while the jaw holds still (the peak of a noisy MPS force
                         is less telling than its mean)
"""
import csv
import math
import os
import shutil
import subprocess
import sys

HOLD = (0.3, 0.4)
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_probes(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows


def summary_value(path, key):
    with open(path) as f:
        for line in f:
            if line.startswith(key + ":"):
                return line.split(":", 1)[1].strip()
    return ""


def analyse(directory):
    rows = read_probes(os.path.join(directory, "probes.csv"))
    t = [float(r["time"]) for r in rows]
    d = [1e3 * float(r["wall_deflection"]) for r in rows]
    bulge = [1e3 * float(r["wall_bulge"]) for r in rows]
    f = [math.sqrt(sum(float(r["jaw_f" + a]) ** 2 for a in "xyz")) for r in rows]
    hold = [k for k, tk in enumerate(t) if HOLD[0] <= tk <= HOLD[1]]
    mean = lambda v: sum(v[k] for k in hold) / len(hold) if hold else float("nan")
    summary = os.path.join(directory, "summary.yaml")
    return {
        "t": t, "d": d, "f": f,
        "peak_deflection_mm": max(d), "hold_deflection_mm": mean(d), "hold_bulge_mm": mean(bulge),
        "peak_jaw_force_N": max(f), "hold_jaw_force_N": mean(f),
        "sim_time_s": float(summary_value(summary, "sim_time_s") or "nan"),
        "wall_time_s": float(summary_value(summary, "wall_time_s") or "nan"),
    }


def main():
    args = [a for a in sys.argv[1:] if a != "--docs"]
    docs = len(args) < len(sys.argv) - 1
    out = args[0] if args else "out/vessel_variants"
    variants = [v for v in ("elastic", "blood", "empty") if os.path.isfile(os.path.join(out, v, "probes.csv"))]
    if not variants:
        sys.exit(f"vessel_table: no variant results under {out}")
    results = {v: analyse(os.path.join(out, v)) for v in variants}
    keys = ["peak_deflection_mm", "hold_deflection_mm", "hold_bulge_mm", "peak_jaw_force_N", "hold_jaw_force_N",
            "sim_time_s", "wall_time_s"]
    with open(os.path.join(out, "table.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant"] + keys)
        for v in variants:
            w.writerow([v] + [f"{results[v][k]:.4g}" for k in keys])
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("| interior | peak wall deflection (mm) | deflection in hold (mm) | sideways bulge in hold (mm) "
                "| peak jaw force (N) | jaw force in hold (N) | wall time (s) per simulated s |\n"
                "|---|---|---|---|---|---|---|\n")
        for v in variants:
            r = results[v]
            f.write(f"| {v} | {r['peak_deflection_mm']:.2f} | {r['hold_deflection_mm']:.2f} | "
                    f"{r['hold_bulge_mm']:.2f} | "
                    f"{r['peak_jaw_force_N']:.3f} | {r['hold_jaw_force_N']:.3f} | "
                    f"{r['wall_time_s'] / r['sim_time_s']:.0f} |\n")
    print(open(os.path.join(out, "table.md")).read())
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("vessel_table: matplotlib missing, no plot")
        return
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for v in variants:
        r = results[v]
        a.plot(r["t"], r["d"], label=v)
        b.plot(r["t"], r["f"], label=v, lw=0.8)
    a.set_ylabel("peak wall displacement (mm)")
    b.set_ylabel("|force on jaw| (N)")
    b.set_xlabel("time (s)")
    for ax in (a, b):
        ax.axvspan(*HOLD, color="0.9")
        ax.legend()
    a.set_title("Vessel pushed by the jaw: interior elastic, blood or empty (Fig. 10)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "variants.png"), dpi=110)
    if docs:
        shutil.copy(os.path.join(out, "table.csv"), os.path.join(ROOT, "docs", "vessel_variants.csv"))
        shutil.copy(os.path.join(out, "variants.png"), os.path.join(ROOT, "docs", "vessel_variants.png"))
        subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "docs_tables.py")], check=True)


if __name__ == "__main__":
    main()
