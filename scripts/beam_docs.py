#!/usr/bin/env python3
"""Runs the beam driver on the shipped cases and makes the tables and plots of docs/beam_cases.md.

    scripts/beam_docs.py --beam build/examples/beam [--out docs]

Writes the driver's CSV output to OUT/beam/*.csv (the shipped cases; case C again at each rotation
speed of the reference table, from a copy of the case file with another [rotation] omega),
plots to OUT/img/beam_*.png and the markdown tables to OUT/beam/tables.md. Reference values come
from data/beam_benchmarks.md.
"""
import argparse
import csv
import math
import os
import re
import subprocess
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = os.path.join(ROOT, "examples", "beam", "cases")


def number(x):
    """A CSV field as a float, or the text itself (the modal CSV's kind and dominant columns)."""
    try:
        return float(x)
    except ValueError:
        return x


def read(path):
    with open(path) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    return [dict(zip(rows[0], [number(x) for x in r])) for r in rows[1:] if r]


def run(beam, case, csv_path):
    subprocess.run([beam, case, "--csv", csv_path], check=True, stdout=subprocess.DEVNULL)
    return read(csv_path)


def reference(heading):
    """Rows (lists of cells) of the first table after `heading` in data/beam_benchmarks.md."""
    rows, found = [], False
    with open(os.path.join(ROOT, "data", "beam_benchmarks.md")) as f:
        for line in f:
            if not found:
                found = line.startswith(heading)
                continue
            if line.startswith("|"):
                if "---" not in line:
                    rows.append([c.strip() for c in line.strip().strip("|").split("|")])
            elif rows:
                break
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--beam", required=True, help="the beam driver")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs"))
    a = ap.parse_args()
    data, img = os.path.join(a.out, "beam"), os.path.join(a.out, "img")
    os.makedirs(data, exist_ok=True)
    os.makedirs(img, exist_ok=True)
    md = []

    # A. Elastica.
    rows = run(a.beam, os.path.join(CASES, "a_elastica.toml"), os.path.join(data, "a_elastica.csv"))
    tip = max(r["node"] for r in rows)
    tips = [r for r in rows if r["node"] == tip]
    ref = reference("## A.")[1:]
    md.append("| lambda | shortening | ref | deflection | ref | tip rotation | ref | largest error |")
    md.append("|---|---|---|---|---|---|---|---|")
    lam = [float(r[0]) for r in ref]
    for r, t in zip(ref, tips):
        got = [-t["ux"], t["uz"], -t["ry"]]
        want = [float(x) for x in r[1:4]]
        err = max(abs(g - w) / w for g, w in zip(got, want))
        md.append(f"| {r[0]} | {got[0]:.5f} | {r[1]} | {got[1]:.5f} | {r[2]} | {got[2]:.5f} | "
                  f"{r[3]} | {100 * err:.3f} % |")
    md.append("")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for k, (name, sign, key) in enumerate([("shortening (L - x)/L", -1, "ux"),
                                           ("deflection w/L", 1, "uz"),
                                           ("tip rotation [rad]", -1, "ry")]):
        ax[0].plot([t["load_factor"] for t in tips], [sign * t[key] for t in tips], "-",
                   label=name + " (beam)")
        ax[0].plot(lam, [float(r[k + 1]) for r in ref], "o", mfc="none", color=f"C{k}",
                   label=name + " (reference)")
    ax[0].set_xlabel("lambda = P L^2 / EI")
    ax[0].legend(fontsize=7)
    ax[0].set_title("A. Elastica, tip values")
    for f in sorted(set(r["load_factor"] for r in rows)):
        line = [r for r in rows if r["load_factor"] == f]
        ax[1].plot([r["x"] + r["ux"] for r in line], [r["z"] + r["uz"] for r in line], "-",
                   label=f"lambda = {f:g}")
    ax[1].set_aspect("equal")
    ax[1].set_xlabel("x")
    ax[1].set_ylabel("z")
    ax[1].legend(fontsize=7)
    ax[1].set_title("deformed shapes")
    fig.tight_layout()
    fig.savefig(os.path.join(img, "beam_elastica.png"), dpi=110)

    # B. Roll-up.
    rows = run(a.beam, os.path.join(CASES, "b_rollup.toml"), os.path.join(data, "b_rollup.csv"))
    tip = max(r["node"] for r in rows)
    ref = reference("## B.")
    md.append("| lambda | tip u_x | exact | tip u_y | exact | tip rotation / pi | error of u |")
    md.append("|---|---|---|---|---|---|---|")
    fig, ax = plt.subplots(figsize=(6, 5))
    for k in range(1, len(ref[0])):
        lam_k = float(ref[0][k])
        line = [r for r in rows if abs(r["load_factor"] - lam_k) < 1e-12]
        t = line[-1]
        rho = 12.0 / (lam_k * math.pi)
        ex = (rho * math.sin(12 / rho) - 12, rho * (1 - math.cos(12 / rho)))
        err = math.hypot(t["ux"] - ex[0], t["uy"] - ex[1]) / math.hypot(*ex)
        md.append(f"| {lam_k:g} | {t['ux']:.5f} | {ex[0]:.5f} | {t['uy']:.5f} | {ex[1]:.5f} | "
                  f"{t['rz'] / math.pi:.6f} | {100 * err:.3f} % |")
        ax.plot([r["x"] + r["ux"] for r in line], [r["y"] + r["uy"] for r in line], "-",
                label=f"lambda = {lam_k:g}")
    md.append("")
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.legend(fontsize=7)
    ax.set_title("B. Roll-up by a tip moment (32 elements)")
    fig.tight_layout()
    fig.savefig(os.path.join(img, "beam_rollup.png"), dpi=110)

    # C. Rotating cantilever: the case at each rotation speed of the table.
    ref = reference("## C.")
    with open(os.path.join(CASES, "c_rotating_cantilever.toml")) as f:
        text = f.read()
    md.append("| lambda | flap 1 | flap 2 | flap 3 | lag 1 | lag 2 | largest error |")
    md.append("|---|---|---|---|---|---|---|")
    fan = []
    with tempfile.TemporaryDirectory() as tmp:
        for r in ref[1:]:
            lam_k = float(r[0])
            case = os.path.join(tmp, f"c_{r[0]}.toml")
            with open(case, "w") as f:
                f.write(re.sub(r"omega = \[0\.0, 0\.0, [0-9.]+\]",
                               f"omega = [0.0, 0.0, {lam_k}]", text))
            modes = run(a.beam, case, os.path.join(data, f"c_rotating_cantilever_l{r[0]}.csv"))
            w = [m["omega_rad_s"] for m in modes]
            fan.append((lam_k, w))
            # Flap and lag from the reference values: nearest computed frequency to each.
            want = [float(x) for x in r[1:6]]
            got = [min(w, key=lambda x: abs(x - v)) for v in want]
            err = max(abs(g - v) / v for g, v in zip(got, want))
            md.append(f"| {r[0]} | " + " | ".join(f"{g:.4f} ({v:g})" for g, v in zip(got, want))
                      + f" | {100 * err:.3f} % |")
    md.append("")
    fig, ax = plt.subplots(figsize=(6, 5))
    for k in range(8):
        ax.plot([f[0] for f in fan], [f[1][k] for f in fan], "-", color="0.6", lw=0.8)
    for j, name in enumerate(["flap 1", "flap 2", "flap 3", "lag 1", "lag 2"]):
        ax.plot([float(r[0]) for r in ref[1:]], [float(r[j + 1]) for r in ref[1:]],
                "o" if j < 3 else "s", mfc="none", label=name + " (reference)")
    ax.set_xlabel("lambda = Omega sqrt(m L^4 / EI)")
    ax.set_ylabel("omega sqrt(m L^4 / EI)")
    ax.set_title("C. Rotating cantilever (64 elements; lines: all 8 modes)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(img, "beam_rotating_cantilever.png"), dpi=110)

    # D. Hinged blade.
    modes = run(a.beam, os.path.join(CASES, "d_hinged_rigid_limit.toml"),
                os.path.join(data, "d_hinged_rigid_limit.csv"))
    e = 0.1
    md.append("| mode | omega / Omega | rigid limit |")
    md.append("|---|---|---|")
    md.append(f"| lag | {modes[0]['omega_rad_s']:.6f} | sqrt(1.5 e) = {math.sqrt(1.5 * e):.6f} |")
    md.append(f"| flap | {modes[1]['omega_rad_s']:.6f} | sqrt(1 + 1.5 e) = "
              f"{math.sqrt(1 + 1.5 * e):.6f} |")
    md.append("")

    # E. Free vibration.
    hist = run(a.beam, os.path.join(CASES, "e_free_vibration.toml"),
               os.path.join(data, "e_free_vibration.csv"))
    e0 = hist[0]["kinetic_energy"] + hist[0]["strain_energy"] - hist[0]["work"]
    err = [(h["kinetic_energy"] + h["strain_energy"] - h["work"] - e0) / e0 for h in hist]
    md.append(f"Energy balance: max |KE + SE - W - E0| / E0 = {max(abs(x) for x in err):.2e} "
              f"over {len(hist) - 1} steps.")
    md.append("")
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    t = [h["t"] for h in hist]
    ax[0].plot(t, [h["uz"] for h in hist], label="tip w")
    ax[0].plot(t, [h["ux"] for h in hist], label="tip u_x")
    ax[0].set_xlabel("t [s]")
    ax[0].legend()
    ax[0].set_title("E. Free vibration from a tip-load deflection")
    ax[1].plot(t, [h["kinetic_energy"] for h in hist], label="kinetic")
    ax[1].plot(t, [h["strain_energy"] for h in hist], label="strain")
    ax2 = ax[1].twinx()
    ax2.plot(t, err, color="C3", lw=0.8, label="(KE + SE - W - E0) / E0")
    ax2.set_ylabel("relative energy error", color="C3")
    ax[1].set_xlabel("t [s]")
    ax[1].legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(img, "beam_free_vibration.png"), dpi=110)

    # F. Hingeless blade.
    rows = run(a.beam, os.path.join(CASES, "f_hingeless_blade.toml"),
               os.path.join(data, "f_hingeless_blade.csv"))
    tip = rows[-1]
    md.append(f"Tip: flap u_z = {1e3 * tip['uz']:.3f} mm, lag u_y = {1e3 * tip['uy']:.3f} mm, "
              f"radial u_x = {1e3 * tip['ux']:.4f} mm, elastic twist r_x = "
              f"{math.degrees(tip['rx']):.4f} deg.")
    md.append("")
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.plot([r["x"] for r in rows], [1e3 * r["uz"] for r in rows], label="flap u_z [mm]")
    ax.plot([r["x"] for r in rows], [1e3 * r["uy"] for r in rows], label="lag u_y [mm]")
    ax.plot([r["x"] for r in rows], [math.degrees(r["rx"]) * 10 for r in rows],
            label="elastic twist x 10 [deg]")
    ax.set_xlabel("r [m]")
    ax.legend(fontsize=8)
    ax.set_title("F. Hingeless blade in steady rotation")
    fig.tight_layout()
    fig.savefig(os.path.join(img, "beam_hingeless_blade.png"), dpi=110)

    with open(os.path.join(data, "tables.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
