#!/usr/bin/python3
"""Render the result files under docs/ into the Markdown pages that show them.

Each table in a page sits between two markers; the opening one names the file and what to show:

    <!-- table: docs/bench.csv columns=scene,spacing,particles:int,us_total headers="scene|l0 (m)|particles|µs per particle-step" -->
    (the rendered table: rewritten by this script)
    <!-- /table -->

Options of a `table:` marker (values with spaces in double quotes):
  columns=COL[:FMT],...   the CSV columns, in order (default: all). FMT: a number of significant
                          digits (default 3; trailing zeros dropped), `int` (rounded, thousands
                          separated), `pct` (x 100, with a % sign), `xK` (times K, e.g. x1000 for
                          m -> mm), `pairs` ("a=1.23;b=4.5" as "a 1.2, b 4.5"), `raw` (the text
                          as written).
  headers="A|B|..."       the header cells (default: the column names).
  where=COL=V1|V2;COL2=V  keep only the rows whose COL is one of V1, V2 (and COL2 is V).
  pivot=COL rows=COL value=COL[:FMT]
                          one row per value of `rows`, one column per value of `pivot` (in the
                          file's order); a cell is the `value` of its one row, or of several rows
                          their median (min-max), with "k/n" added when only k of the n rows have
                          a value. `headers` then names the `rows` column only.
A `text:` marker (`<!-- text: docs/soak_summary.txt -->` ... `<!-- /text -->`) copies a text file
verbatim into a fenced block.

    /usr/bin/python3 scripts/docs_tables.py           # rewrite every table in README.md, docs/*.md
    /usr/bin/python3 scripts/docs_tables.py --check   # exit 1 and show the diff if one is stale
    /usr/bin/python3 scripts/docs_tables.py docs/performance.md   # one page

Paths in markers are relative to the repository root. The commands that write the result files
run this script after them (see each page); the CTest test docs_tables_fresh runs --check.
Standard library only.
"""
import argparse
import csv
import difflib
import glob
import math
import os
import re
import shlex
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BLOCK = re.compile(r"(<!-- (table|text): (.*?) -->\n)(.*?)(<!-- /\2 -->)", re.S)
OPENING = re.compile(r"<!-- (table|text):")


OPTIONS = {"table": {"columns", "headers", "where", "pivot", "rows", "value"}, "text": set()}
FORMAT = re.compile(r"(\d+|int|pct|raw|pairs|x[\d.e+-]+)?")


class MarkerError(Exception):
    pass


def parse_options(kind, spec):
    """'docs/x.csv a=1 b="c d"' -> ('docs/x.csv', {'a': '1', 'b': 'c d'})."""
    try:
        words = shlex.split(spec)
    except ValueError as e:
        raise MarkerError(f"marker '{spec}': {e}") from None
    if not words:
        raise MarkerError("a marker names no file")
    options = {}
    for word in words[1:]:
        key, sep, value = word.partition("=")
        if not sep:
            raise MarkerError(f"{words[0]}: option '{word}' is not key=value")
        if key not in OPTIONS[kind]:
            known = ", ".join(sorted(OPTIONS[kind])) or "none"
            raise MarkerError(f"{words[0]}: unknown option '{key}' (known: {known})")
        options[key] = value
    return words[0], options


def format_value(text, fmt):
    """One CSV cell as shown in the table."""
    text = text.strip()
    if text == "":
        return "–"
    if fmt == "raw":
        return text
    if fmt == "pairs":  # "gravity=0.102;viscosity=0.169" -> "gravity 0.1, viscosity 0.17"
        pairs = [p.partition("=") for p in text.split(";") if p]
        return ", ".join(f"{k} {format_value(v, '2')}" for k, _, v in pairs)
    try:
        x = float(text)
    except ValueError:
        return text
    if not math.isfinite(x):
        return text
    if fmt == "int":
        return f"{round(x):,}"
    if fmt == "pct":
        return significant(100.0 * x, 3) + " %"
    if fmt.startswith("x"):  # scaled: x1000 shows metres as mm
        return significant(x * float(fmt[1:]), 3)
    digits = int(fmt) if fmt else 3
    if not fmt and re.fullmatch(r"[+-]?\d+", text):  # an integer as written: a count, shown whole
        return f"{int(text):,}"
    return significant(x, digits)


def significant(x, digits):
    if x == 0:
        return "0"
    exponent = math.floor(math.log10(abs(x)))
    if abs(round(x, digits - 1 - exponent)) >= 10 ** (exponent + 1):  # 9.996 -> 10.0
        exponent += 1
    if exponent >= 6 or exponent < -3:
        mantissa = trim(f"{x / 10 ** exponent:.{digits - 1}f}")
        return f"{mantissa}e{exponent}"
    rounded = round(x, digits - 1 - exponent)
    if exponent >= digits - 1:
        return f"{int(rounded):,}"
    return trim(f"{rounded:.{digits - 1 - exponent}f}")


def trim(text):
    """'1.50' -> '1.5', '2.00' -> '2'."""
    return text.rstrip("0").rstrip(".") if "." in text else text


def column_specs(path, text):
    specs = []
    for item in text.split(","):
        name, _, fmt = item.partition(":")
        if not FORMAT.fullmatch(fmt.strip()):
            raise MarkerError(f"{path}: column '{name}': unknown format '{fmt}'")
        if name:
            specs.append((name.strip(), fmt.strip()))
    return specs


def read_rows(path, options):
    full = os.path.join(ROOT, path)
    if not os.path.isfile(full):
        raise MarkerError(f"{path}: no such file")
    with open(full, newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        names = reader.fieldnames or []
    for condition in filter(None, options.get("where", "").split(";")):
        column, sep, values = condition.partition("=")
        if not sep or column not in names:
            raise MarkerError(f"{path}: where '{condition}': no column '{column}'")
        wanted = set(values.split("|"))
        rows = [r for r in rows if r[column] in wanted]
    if not rows:
        raise MarkerError(f"{path}: no rows (where={options.get('where', '')})")
    return rows, names


def check_columns(path, names, specs):
    for name, _ in specs:
        if name not in names:
            raise MarkerError(f"{path}: no column '{name}' (columns: {', '.join(names)})")


def markdown(header, body):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cells) + " |" for cells in body]
    return "\n".join(lines) + "\n"


def plain_table(path, options):
    rows, names = read_rows(path, options)
    specs = column_specs(path, options.get("columns", ",".join(names)))
    check_columns(path, names, specs)
    header = options["headers"].split("|") if "headers" in options else [n for n, _ in specs]
    if len(header) != len(specs):
        raise MarkerError(f"{path}: {len(header)} headers for {len(specs)} columns")
    body = [[format_value(r[n], fmt) for n, fmt in specs] for r in rows]
    return markdown(header, body)


def median(values):
    values = sorted(values)
    n = len(values)
    return 0.5 * (values[(n - 1) // 2] + values[n // 2])


def pivot_cell(rows, column, fmt):
    texts = [r[column].strip() for r in rows]
    if len(rows) == 1:
        return format_value(texts[0], fmt)
    try:
        values = sorted(float(t) for t in texts if t)
    except ValueError:
        raise MarkerError(f"pivot: a value of '{column}' is not a number: {texts}") from None
    if not values:
        return "–"
    digits = int(fmt) if fmt.isdigit() else 3
    cell = (f"{significant(median(values), digits)} "
            f"({significant(values[0], digits)}-{significant(values[-1], digits)})")
    if len(values) < len(rows):
        cell += f", {len(values)}/{len(rows)}"
    return cell


def pivot_table(path, options):
    rows, names = read_rows(path, options)
    across, down = options["pivot"], options.get("rows", "")
    value, _, fmt = options.get("value", "").partition(":")
    if not fmt.isdigit() and fmt:
        raise MarkerError(f"{path}: pivot value '{value}': the format must be a number of digits")
    check_columns(path, names, [(across, ""), (down, ""), (value, "")])
    heads = list(dict.fromkeys(r[across] for r in rows))
    keys = list(dict.fromkeys(r[down] for r in rows))
    header = [options.get("headers", down)] + heads
    body = []
    for key in keys:
        cells = [format_value(key, "raw")]
        for head in heads:
            group = [r for r in rows if r[down] == key and r[across] == head]
            cells.append(pivot_cell(group, value, fmt) if group else "")
        body.append(cells)
    return markdown(header, body)


def render(kind, spec):
    path, options = parse_options(kind, spec)
    if kind == "text":
        full = os.path.join(ROOT, path)
        if not os.path.isfile(full):
            raise MarkerError(f"{path}: no such file")
        with open(full) as f:
            text = f.read()
        return "```\n" + text.rstrip("\n") + "\n```\n"
    if "pivot" in options:
        return pivot_table(path, options)
    return plain_table(path, options)


def refresh(page_text, page):
    """The page with every block regenerated."""

    def replace(match):
        opening, kind, spec, _, closing = match.groups()
        try:
            return opening + render(kind, spec) + closing
        except MarkerError as e:
            raise MarkerError(f"{page}: {e}") from None

    opened, closed = len(OPENING.findall(page_text)), len(BLOCK.findall(page_text))
    if opened != closed:
        raise MarkerError(f"{page}: {opened} opening markers but {closed} complete blocks "
                          "(each needs its <!-- /table --> or <!-- /text -->)")
    return BLOCK.sub(replace, page_text)


def pages(arguments):
    if arguments:
        return arguments
    found = [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))
    return [p for p in found if os.path.isfile(p)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true",
                    help="change nothing; exit 1 if a page's table differs from its file")
    ap.add_argument("pages", nargs="*", help="Markdown pages (default: README.md, docs/*.md)")
    args = ap.parse_args()
    stale = 0
    for page in pages(args.pages):
        with open(page) as f:
            old = f.read()
        rel = os.path.relpath(page, ROOT)
        try:
            new = refresh(old, rel)
        except MarkerError as e:
            sys.exit(f"docs_tables: {e}")
        if new == old:
            continue
        if args.check:
            stale += 1
            sys.stdout.writelines(difflib.unified_diff(
                old.splitlines(True), new.splitlines(True), rel + " (in the repository)",
                rel + " (from its result files)"))
        else:
            with open(page, "w") as f:
                f.write(new)
            print(f"docs_tables: updated {rel}")
    if stale:
        print(f"docs_tables: {stale} page(s) out of date with their result files; run "
              "/usr/bin/python3 scripts/docs_tables.py")
        sys.exit(1)


if __name__ == "__main__":
    main()
