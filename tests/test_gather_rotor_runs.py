#!/usr/bin/python3
"""Regression test of scripts/gather_rotor_runs.py (issue 18): a folder holding two sweeps over
different keys (numbers in one, words in the other, different CSV columns) is gathered into one
table, sorted, without the `'<' not supported between 'str' and 'float'` crash.

    test_gather_rotor_runs.py SCRIPT
"""
import csv
import os
import subprocess
import sys
import tempfile


def write_run(folder, name, header, rows):
    with open(os.path.join(folder, name), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def main():
    script = sys.argv[1]
    with tempfile.TemporaryDirectory() as d:
        runs = os.path.join(d, "runs")
        os.mkdir(runs)
        h = ["revolution", "ct", "converged"]
        # sweep 1: collective (numbers, not in lexical order: 10 < 8 as text)
        write_run(runs, "controls.collective_deg=10.csv", h, [[1, 0.004, 0], [2, 0.005, 1]])
        write_run(runs, "controls.collective_deg=8.csv", h, [[1, 0.003, 1]])
        # sweep 2: the wake model (words) and the advance ratio, one more column
        h2 = h + ["b1_deg"]
        write_run(runs, "wake.model=drees__operating.advance_ratio=0.2.csv", h2,
                  [[1, 0.0041, 1, 0.5]])
        write_run(runs, "wake.model=uniform__operating.advance_ratio=0.1.csv", h2,
                  [[1, 0.0042, 0, 0.1], [2, 0.0043, 0, 0.2], [3, 0.0044, 0, 0.3]])
        # a run that finished no revolution: skipped
        write_run(runs, "controls.collective_deg=12.csv", h, [])
        out = os.path.join(d, "sweep.csv")
        files = sorted(os.path.join(runs, f) for f in os.listdir(runs))
        p = subprocess.run([sys.executable, script] + files + ["--out", out],
                           capture_output=True, text=True)
        assert p.returncode == 0, f"exit {p.returncode}: {p.stderr}"
        assert "skipped" in p.stderr, p.stderr
        assert "4 runs" in p.stdout and "1 not converged" in p.stdout, p.stdout
        with open(out, newline="") as f:
            table = list(csv.DictReader(f))
        header = list(table[0].keys())
        assert header == ["controls.collective_deg", "wake.model", "operating.advance_ratio",
                          "revolution", "ct", "converged", "b1_deg", "revolutions", "file"], header
        # missing values first, then numbers by value (8 before 10), then words
        order = [(r["controls.collective_deg"], r["wake.model"]) for r in table]
        assert order == [("", "drees"), ("", "uniform"), ("8", ""), ("10", "")], order
        assert table[1]["revolutions"] == "3" and table[1]["b1_deg"] == "0.3", table[1]
        assert table[3]["ct"] == "0.005" and table[3]["b1_deg"] == "", table[3]
    print("test_gather_rotor_runs: 1 passed, 0 failed")


if __name__ == "__main__":
    main()
