#!/usr/bin/env python3
"""Table 1 of the chapter as an experiment: the stretch length at break of the spinnability scene
for each constitutive model and pulling speed.

    export PATH=/usr/bin:$PATH OMP_WAIT_POLICY=passive
    scripts/figures/spinnability_table.py [--out DIR] [--spacing 0.0014] [--jobs 2]
        [--models giesekus larson ptt] [--speeds 0.018 0.068 0.100 0.140 0.180]
        [--max-stretch 0.05] [--set KEY=VALUE ...] [--seeds N] [--docs]
        [--replot]

Each run is mps_run config/scenes/spinnability.yaml with the model and the grips' keyframes
overridden: the grips separate at `speed` (each moves at speed / 2) for max-stretch / speed
seconds, and the run stops 5 ms after the thread_broke event (mps_run --stop-after). The stretch
length is that event's value (thread_break: how far the grips have moved apart since t = 0).
Writes into DIR (default out/spinnability_table):
  table.csv   model, speed_m_s, seed, stretch_mm (empty: no break within max-stretch),
              break_time_s, wall_s, status
  table.md    the same as a Markdown table, with the chapter's Table 1 beside it
  table.png   stretch length at break against speed, one line per model (the chapter's dashed)
--set passes further scene overrides to every run (mps_run --set), e.g. --set
effects[1].polymer_viscosity=20 effects[1].modulus=40.
--seeds N runs each cell N times with the body's jitter_seed 0..N-1 (a thread breaks where the
particles let it: one run is one sample) and reports the median and range.
--docs copies them to docs/spinnability_table.{csv,md,png} and refreshes the table in
docs/viscoelasticity.md (scripts/docs_tables.py); --replot rewrites table.md and
table.png from DIR/table.csv without running.
The chapter's size is l0 = 1 mm (2,744 fluid particles); the default spacing is 1.4 mm (1,000
fluid particles), coarser to keep 15 runs within minutes on two cores.
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENE = os.path.join(ROOT, "config", "scenes", "spinnability.yaml")
MPS_RUN = os.path.join(ROOT, "build", "devel", "lib", "mps_sim", "mps_run")
GRIP_X0 = 0.00705  # the grips' frames at t = 0 (config/scenes/spinnability.yaml)
# Table 1 of the chapter: speed (m/s) -> stretch length (mm), Giesekus and Larson.
CHAPTER = {0.018: (2.3, 14.7), 0.068: (2.3, 21.4), 0.100: (2.4, 22.8), 0.140: (2.4, 25.8),
           0.180: (2.4, 28.4)}


# The keys of each model (a model takes only its own): the scene's Giesekus has alpha = 0.5; the
# Larson and PTT runs replace it with theirs (G = mu0 / lambda = 20 Pa).
MODEL_SETS = {
    "giesekus": [],
    "larson": ["effects[1].alpha=~", "effects[1].zeta=0.01", "effects[1].modulus=20.0"],
    "ptt": ["effects[1].alpha=~", "effects[1].epsilon=0.01"],
}


def run_one(model, speed, seed, args):
    tag = f"{model}_{speed:.3f}" + (f"_seed{seed}" if args.seeds > 1 else "")
    out = os.path.join(args.out, "runs", tag)
    duration = args.max_stretch / speed
    x_end = GRIP_X0 + 0.5 * speed * duration
    sets = [f"spacing={args.spacing}", f"effects[1].model={model}", f"duration={duration}",
            f"tools[0].trajectory[0].t={duration}",
            f"tools[0].trajectory[0].position=[{-x_end}, 0.0, 0.0]",
            f"tools[1].trajectory[0].t={duration}",
            f"tools[1].trajectory[0].position=[{x_end}, 0.0, 0.0]"] + MODEL_SETS[model] + args.set
    if seed > 0:
        sets.append(f"bodies[0].jitter_seed={seed}")
    cmd = [MPS_RUN, SCENE, "--out", out, "--quiet", "--no-frames", "--stop-after",
           "thread_broke:0.005"]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, OMP_WAIT_POLICY="passive", OMP_NUM_THREADS=str(args.threads))
    t0 = time.time()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.time() - t0
    row = {"model": model, "speed_m_s": speed, "seed": seed, "stretch_mm": "", "break_time_s": "",
           "wall_s": f"{wall:.1f}", "status": "no break"}
    events = os.path.join(out, "events.csv")
    if os.path.exists(events):
        with open(events) as f:
            for e in csv.DictReader(f):
                if e["type"] == "thread_broke":
                    row["stretch_mm"] = f"{1e3 * float(e['value']):.2f}"
                    row["break_time_s"] = f"{float(e['time']):.4f}"
                    row["status"] = "broke"
                    break
    if proc.returncode != 0 and row["status"] != "broke":
        why = (proc.stderr.strip().splitlines() or ["?"])[-1]
        row["status"] = "failed: " + why.replace("mps_run: ", "").split(":")[0][:80]
    print(f"{tag}: {row['status']} stretch {row['stretch_mm'] or '-'} mm ({wall:.0f} s)",
          flush=True)
    return row


def cell_text(runs, args):
    """One table cell: the stretch of one run, or of several seeds their median (min-max) and,
    where some did not break, how many did."""
    broke = sorted(float(r["stretch_mm"]) for r in runs if r["stretch_mm"])
    if len(runs) == 1:
        r = runs[0]
        return r["stretch_mm"] or (f"> {1e3 * args.max_stretch:g}" if r["status"] == "no break"
                                   else "unstable")
    text = f"{median(broke):.1f} ({broke[0]:.1f}-{broke[-1]:.1f})" if broke else "-"
    if len(broke) < len(runs):
        text += f", {len(broke)}/{len(runs)} broke"
    return text


def median(values):
    n = len(values)
    return 0.5 * (values[(n - 1) // 2] + values[n // 2])


def write_markdown(rows, path, args):
    models = list(dict.fromkeys(r["model"] for r in rows))
    speeds = sorted({r["speed_m_s"] for r in rows})
    seeds = len({r.get("seed", 0) for r in rows})
    with open(path, "w") as f:
        f.write(f"Stretch length at break (mm), spinnability scene at l0 = {1e3 * args.spacing:g} mm"
                f" (no break within {1e3 * args.max_stretch:g} mm: '>'); chapter Table 1 in"
                " brackets;\n'unstable': the run blew up before the thread broke.")
        if seeds > 1:
            f.write(f" {seeds} jitter seeds per cell: median (min-max) of those that broke.")
        f.write("\n\n| speed (m/s) | " + " | ".join(models) + " |\n")
        f.write("|---|" + "---|" * len(models) + "\n")
        for v in speeds:
            vals = []
            for m in models:
                runs = [r for r in rows if r["model"] == m and r["speed_m_s"] == v]
                s = cell_text(runs, args) if runs else ""
                ref = CHAPTER.get(round(v, 3))
                if ref and m in ("giesekus", "larson"):
                    s += f" [{ref[0 if m == 'giesekus' else 1]}]"
                vals.append(s)
            f.write(f"| {v:.3f} | " + " | ".join(vals) + " |\n")


def plot(rows, path, args):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    colours = {"giesekus": "tab:blue", "larson": "tab:red", "ptt": "tab:green"}
    # Distinct markers and sizes, so that coinciding models stay visible.
    markers = {"giesekus": ("o", 9), "larson": ("x", 8), "ptt": ("+", 10)}
    for m in dict.fromkeys(r["model"] for r in rows):
        by_speed = {}
        for r in rows:
            if r["model"] == m and r["stretch_mm"]:
                by_speed.setdefault(r["speed_m_s"], []).append(float(r["stretch_mm"]))
        if by_speed:
            vs = sorted(by_speed)
            mid = [median(sorted(by_speed[v])) for v in vs]
            err = [[mid[k] - min(by_speed[v]) for k, v in enumerate(vs)],
                   [max(by_speed[v]) - mid[k] for k, v in enumerate(vs)]]
            mk, ms = markers.get(m, ("o", 6))
            ax.errorbar(vs, mid, yerr=err, fmt="-", marker=mk, ms=ms, mfc="none",
                        color=colours.get(m), capsize=3, label=f"{m} (this code)")
    vs = sorted(CHAPTER)
    ax.plot(vs, [CHAPTER[v][0] for v in vs], "s--", color="tab:blue", alpha=0.5,
            label="Giesekus (chapter)")
    ax.plot(vs, [CHAPTER[v][1] for v in vs], "s--", color="tab:red", alpha=0.5,
            label="Larson (chapter)")
    ax.set_xlabel("pulling speed (m/s)")
    ax.set_ylabel("stretch length at break (mm)")
    ax.set_title(f"Spinnability, l0 = {1e3 * args.spacing:g} mm")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "spinnability_table"))
    ap.add_argument("--spacing", type=float, default=0.0014)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--threads", type=int, default=1, help="OpenMP threads per run")
    ap.add_argument("--models", nargs="+", default=["giesekus", "larson", "ptt"])
    ap.add_argument("--speeds", nargs="+", type=float,
                    default=[0.018, 0.068, 0.100, 0.140, 0.180])
    ap.add_argument("--max-stretch", type=float, default=0.05, help="m (the scene pulls 50 mm)")
    ap.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE",
                    help="further scene overrides for every run")
    ap.add_argument("--seeds", type=int, default=1,
                    help="runs per cell, jitter seeds 0..N-1 (the scene's body needs a jitter)")
    ap.add_argument("--docs", action="store_true")
    ap.add_argument("--replot", action="store_true")
    args = ap.parse_args()
    names = ["model", "speed_m_s", "seed", "stretch_mm", "break_time_s", "wall_s", "status"]
    if args.replot:
        with open(os.path.join(args.out, "table.csv")) as f:
            rows = [dict(r, speed_m_s=float(r["speed_m_s"])) for r in csv.DictReader(f)]
        finish(rows, args)
        return
    if not os.path.exists(MPS_RUN):
        sys.exit(f"{MPS_RUN} not built (bash scripts/build.sh mps_run)")
    os.makedirs(args.out, exist_ok=True)
    jobs = [(m, v, k) for m in args.models for v in args.speeds for k in range(args.seeds)]
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(lambda job: run_one(*job, args), jobs))
    with open(os.path.join(args.out, "table.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=names)
        w.writeheader()
        w.writerows(rows)
    finish(rows, args)


def finish(rows, args):
    write_markdown(rows, os.path.join(args.out, "table.md"), args)
    plot(rows, os.path.join(args.out, "table.png"), args)
    print(open(os.path.join(args.out, "table.md")).read())
    if args.docs:
        for ext in ("csv", "md", "png"):
            shutil.copy(os.path.join(args.out, f"table.{ext}"),
                        os.path.join(ROOT, "docs", f"spinnability_table.{ext}"))
        subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "docs_tables.py")],
                       check=True)


if __name__ == "__main__":
    main()
