#!/usr/bin/python3
"""Checks each row of an mps_accuracy report against the error its reference allows.

    /usr/bin/python3 scripts/check_accuracy.py out/accuracy/accuracy.csv [--report docs/accuracy.csv]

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
  vessel3d_peak_deflection, vessel3d_deflection, vessel3d_force, vessel3d_pressure
                   the 3D vessel at l0 = 1.45 mm against the chapter-size run (l0 = 1 mm) made
                   in the same invocation: the CI-sized regression of the headline scene. No
                   budget bounds these errors from first principles (they are the cost of the
                   coarse resolution, 12-94 %, docs/validation.md); with --report they must match
                   the error the published report gives for the same problem, dial and value
                   within 2 points or a tenth of that error, whichever is larger: the runs are
                   deterministic at one thread, so a larger move means the engine changed and the
                   report must be regenerated (scripts/accuracy_docs.sh).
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


REPORTED = ("vessel3d_peak_deflection", "vessel3d_deflection", "vessel3d_force",
            "vessel3d_pressure")  # bounded by the published report's error (--report)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def reported_check(row, report):
    """(lower, upper) of the error the report allows this row, or None if the report lacks it."""
    key = (row["problem"], row["dial"], row["value"])
    match = [r for r in report if (r["problem"], r["dial"], r["value"]) == key]
    if not match or match[0]["status"] != "ok":
        return None
    published = float(match[0]["error"])
    margin = max(0.02, 0.1 * published)
    return published - margin, published + margin


def main(argv):
    args = argv[1:]
    report_path = None
    if len(args) == 3 and args[1] == "--report":
        report_path = args[2]
        args = args[:1]
    if len(args) != 1:
        sys.exit(__doc__)
    try:
        rows = read_rows(args[0])
        report = read_rows(report_path) if report_path else []
    except OSError as e:
        print(f"check_accuracy: {e}", file=sys.stderr)
        return 2
    failures, checked = [], 0
    for row in rows:
        name = f"{row['problem']} {row['dial']}={row['value']}"
        if row["status"] != "ok":
            failures.append(f"{name}: status {row['status']}")
            continue
        if row["problem"] in REPORTED and report_path:
            window = reported_check(row, report)
            if window is None:
                failures.append(f"{name}: not in {report_path} (regenerate the report)")
                continue
            error = float(row["error"])
            checked += 1
            inside = window[0] <= error <= window[1]
            print(f"  {name}: error {error:.4g}, the report's {window[0]:.4g}..{window[1]:.4g}: "
                  f"{'ok' if inside else 'FAIL'}")
            if not inside:
                failures.append(f"{name}: error {error:.4g} outside the report's "
                                f"{window[0]:.4g}..{window[1]:.4g}")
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
        print(f"check_accuracy: {args[0]}: no row with a bound", file=sys.stderr)
        return 2
    for f in failures:
        print(f"check_accuracy: {f}", file=sys.stderr)
    print(f"check_accuracy: {checked} rows bounded, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
