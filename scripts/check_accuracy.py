#!/usr/bin/python3
"""Checks each row of an mps_accuracy report against the error its reference allows.

    /usr/bin/python3 scripts/check_accuracy.py out/accuracy/accuracy.csv

CTest runs it after `mps_accuracy --quick` (the test accuracy_quick_bounds). Every row must have
status ok and an error below the bound of its problem, from that reference's error budget:

  hydrostatic_2d   relative error of the mid-depth pressure (depth h = 0.25 m), averaged over the
                   second half of a 1 s run, against rho g h. MPS puts p = 0 on the centres of the
                   surface particles, l0/2 below the water's top: up to l0 / (2 h) (10 % at
                   l0 = 0.05 m, 5 % at 0.025 m); and the noise of a 0.5 s average of standard MPS
                   pressure, about 2 % at one sigma (1-1.3 % over the 1.5 s of
                   validation_hydrostatic_tank): 4 %. Bound l0 / (2 h) + 4 %.
  dam_break_2d     RMS of the front position over 0-0.3 s against the run at l0 = 6.25 mm, in m.
                   The front is the farthest particle plus l0/2: it is resolved to one particle,
                   l0 of the run (the reference's own 6.25 mm is inside that). Bound l0.
  viscoelastic_shear_wave
                   the largest deviation of the wave's amplitude from its exact ODE, over A0. At
                   40 particles per wavelength (l0 = 2.5 mm) the MPS gradient and Laplacian of the
                   sine are within about 1 % of the exact ones and the test
                   validation_viscoelastic_shear_wave allows 3 %; the operators' error is second
                   order in l0: bound 3 % x max(1, (l0 / 2.5 mm)^2).
  viscoelastic_channel
                   the steady mean velocity of the Oldroyd-B channel against the exact start-up
                   series (Waters & King 1970). The wall's error is a boundary error of order l0:
                   validation_viscoelastic_channel allows 2 % at 20 rows (l0 = 1 mm) and
                   validation_long_viscoelastic_channel 4, 2 and 1 % at l0 = 2, 1 and 0.5 mm:
                   bound 2 % x l0 / 1 mm.
  vessel_force, vessel_deflection, bubble_rise, bubble_burst, thread_break, thread_force,
  thread_neck      (not in --quick) against converged runs: listed, not bounded here.

Exit status 1 if any row fails (each failure named on stderr), 2 if the file is unreadable or has
no row this script can bound.
"""
import csv
import sys

DEPTH = 0.25  # m, the hydrostatic problem's gauge depth


def bound(row):
    """The largest error the row's reference allows, or None if not bounded here."""
    problem = row["problem"]
    l0 = float(row["spacing"])
    if problem == "hydrostatic_2d":
        return l0 / (2.0 * DEPTH) + 0.04
    if problem == "dam_break_2d":
        return l0
    if problem == "viscoelastic_shear_wave":
        return 0.03 * max(1.0, (l0 / 0.0025) ** 2)
    if problem == "viscoelastic_channel":
        return 0.02 * l0 / 0.001
    return None


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    try:
        with open(argv[1], newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"check_accuracy: {e}", file=sys.stderr)
        return 2
    failures, checked = [], 0
    for row in rows:
        name = f"{row['problem']} {row['dial']}={row['value']}"
        if row["status"] != "ok":
            failures.append(f"{name}: status {row['status']}")
            continue
        limit = bound(row)
        if limit is None:
            print(f"  {name}: error {float(row['error']):.4g} (no bound here)")
            continue
        error = float(row["error"])
        checked += 1
        verdict = "ok" if error < limit else "FAIL"
        print(f"  {name}: error {error:.4g}, bound {limit:.4g}: {verdict}")
        if error >= limit:
            failures.append(f"{name}: error {error:.4g} >= bound {limit:.4g}")
    if checked == 0:
        print(f"check_accuracy: {argv[1]}: no row with a bound", file=sys.stderr)
        return 2
    for f in failures:
        print(f"check_accuracy: {f}", file=sys.stderr)
    print(f"check_accuracy: {checked} rows bounded, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
