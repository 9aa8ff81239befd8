#!/usr/bin/python3
"""Gathers the CSV files of a sweep of `rotor` runs into one table, one row per run.

Each run writes its own CSV (`rotor CASE --set KEY=VALUE ... --csv FILE`), one row per
revolution. Name the files after their overrides, KEY=VALUE pairs joined by "__", e.g.

    runs/controls.collective_deg=8__operating.advance_ratio=0.1.csv

and this script turns each pair into a column, takes each run's last row (its final, trimmed
revolution), and adds `revolutions` (rows written) and `file`. A run that stopped early (a
divergence, a node that died) keeps its valid rows: its last row has converged = 0, so the
table says so. Sorted by the override columns (a run without a column's override first, then
numbers by value, then words), so a folder may hold sweeps over different keys; the table has
every column any run wrote (empty where a run has none).

    scripts/gather_rotor_runs.py runs/*.csv --out sweep.csv

Plots: scripts/plot_rotor_runs.py sweep sweep.csv --x KEY --y COLUMN...
"""
import argparse
import csv
import os
import sys


def overrides_of(path):
    """KEY=VALUE pairs encoded in a file name (without directory and extension)."""
    stem = os.path.splitext(os.path.basename(path))[0]
    pairs = {}
    for part in stem.split("__"):
        if "=" in part:
            key, value = part.split("=", 1)
            pairs[key] = value
    return pairs


def last_row(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows[-1] if rows else None, len(rows)


def sort_key(text):
    """Orders override values of one column: missing first, then numbers by value, then text.

    The key is a tuple whose first entry is the kind (0 missing, 1 number, 2 text), so values
    of different kinds never meet in a comparison (a column that holds numbers in one sweep and
    words in another, or that one sweep of the folder does not have)."""
    if text is None or text == "":
        return (0, 0.0, "")
    try:
        v = float(text)
    except ValueError:
        return (2, 0.0, text)
    if v != v:  # NaN sorts with the text, by its spelling
        return (2, 0.0, text)
    return (1, v, "")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("csv", nargs="+", help="the runs' CSV files")
    ap.add_argument("--out", required=True, help="the gathered table (CSV)")
    a = ap.parse_args()

    keys, runs = [], []
    for path in a.csv:
        row, n = last_row(path)
        if row is None:
            print(f"gather_rotor_runs: {path}: no revolution finished, skipped", file=sys.stderr)
            continue
        o = overrides_of(path)
        for k in o:
            if k not in keys:
                keys.append(k)
        runs.append((o, row, n, path))
    if not runs:
        sys.exit("gather_rotor_runs: no run with a finished revolution")
    # every run's CSV columns, in order of first appearance (sweeps may write different ones)
    columns = []
    for r in runs:
        for c in r[1].keys():
            if c is not None and c not in columns:  # None: fields beyond the header
                columns.append(c)
    runs.sort(key=lambda r: [sort_key(r[0].get(k)) for k in keys])
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys + columns + ["revolutions", "file"])
        for o, row, n, path in runs:
            w.writerow([o.get(k, "") for k in keys] + [row.get(c, "") for c in columns] +
                       [n, path])
    failed = sum(1 for r in runs if r[1].get("converged") != "1")
    print(f"gather_rotor_runs: {len(runs)} runs -> {a.out}"
          + (f" ({failed} not converged)" if failed else ""))


if __name__ == "__main__":
    main()
