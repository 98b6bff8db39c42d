"""Full-resolution validation of surface tension (issue 13 item 3): Hysing et al. 2009 rising
bubble, test case 1 (rho 1000/100, mu 10/1, g 0.98, sigma 24.5), at dx = 1/40 (the bubble 20
particles across, h = 2 dx) to t = 3, against the MooNMD reference series
(../shared/reference/hysing_bubble_series.csv). The run is the `hysing` test of
tests/surface_tension.rs with ST_DX/ST_T/ST_CSV set (the same centroid, rise velocity and
circularity measurement as CI); this script writes validation/surface_tension.md and
validation/surface_tension_hysing_case1.png.
Usage: validation/.venv/bin/python validation/surface_tension.py [--reuse]   (~15 min on 2 cores)
"""
import csv
import os
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "validation"
WORK = OUT / "work" / "surface_tension"
REUSE = "--reuse" in sys.argv
RUNS = {"1/20": 0.05, "1/40": 0.025}


def run(dx, path):
    if REUSE and path.exists():
        return
    env = dict(os.environ, ST_DX=str(dx), ST_T="3.0", ST_CSV=str(path))
    cmd = ["cargo", "test", "--release", "--test", "surface_tension", "hysing", "--", "--nocapture"]
    subprocess.run(cmd, check=True, cwd=ROOT, env=env)


def load(path):
    rows = list(csv.DictReader(open(path)))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    data = {}
    for name, dx in RUNS.items():
        path = WORK / f"case1_dx{int(round(1 / dx))}.csv"
        run(dx, path)
        data[name] = load(path)
    ref = data["1/40"]
    targets = [
        ("centroid y_c(t = 3)", 1.0818, 0.02, lambda d: np.interp(3.0, d["t"], d["centroid_y"]), "t = 3"),
        ("peak rise velocity", 0.2417, 0.05, lambda d: d["rise_velocity"].max(), None),
        ("minimum circularity", 0.9013, 0.02, lambda d: d["circularity"].min(), None),
    ]
    lines = [
        "# Surface tension: Hysing et al. 2009 rising bubble, case 1",
        "",
        "CSF surface tension (Morris 2000; curvature by the reproducing divergence of Adami, Hu & Adams 2010),",
        "`cases/rising_bubble_case1_2d.toml` (rho 1000/100, mu 10/1, g 0.98, sigma 24.5; h = 2 dx, Wendland C2,",
        "Fourtakas density diffusion within each fluid, Monaghan & Rafiee 2013 multi-fluid terms).",
        "Reference: MooNMD level 4 (`../shared/reference/hysing_bubble_series.csv`). Circularity: the 0.5 contour",
        "of the Shepard-interpolated colour (marching squares on a dx/4 grid), 2 sqrt(pi A)/P.",
        "Produced by `validation/surface_tension.py` (runs the `hysing` test of tests/surface_tension.rs).",
        "",
        "| quantity | reference | criterion | dx = 1/20 | dx = 1/40 | pass at 1/40 |",
        "|---|---|---|---|---|---|",
    ]
    for name, target, tol, f, _ in targets:
        vals = {k: f(d) for k, d in data.items()}
        errs = {k: (v - target) / target for k, v in vals.items()}
        cells = " | ".join(f"{vals[k]:.4f} ({100 * errs[k]:+.2f}%)" for k in RUNS)
        ok = "yes" if abs(errs["1/40"]) <= tol else "no"
        lines.append(f"| {name} | {target} | within {100 * tol:.0f}% | {cells} | {ok} |")
    t_peak = ref["t"][ref["rise_velocity"].argmax()]
    t_circ = ref["t"][ref["circularity"].argmin()]
    lines += [
        "",
        f"At dx = 1/40 the peak rise velocity is at t = {t_peak:.2f} (reference 0.92) and the smallest circularity at t = {t_circ:.2f} (reference 1.90).",
        "",
        "Time series (dx = 1/40):",
        "",
        "| t | y_c | ref | v_c | ref | circularity | ref |",
        "|---|---|---|---|---|---|---|",
    ]
    for t in [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]:
        k = int(np.argmin(abs(ref["t"] - t)))
        lines.append(
            f"| {t:.1f} | {ref['centroid_y'][k]:.4f} | {ref['ref_centroid_y'][k]:.4f} | {ref['rise_velocity'][k]:.4f} | {ref['ref_rise_velocity'][k]:.4f} | {ref['circularity'][k]:.4f} | {ref['ref_circularity'][k]:.4f} |"
        )
    (OUT / "surface_tension.md").write_text("\n".join(lines) + "\n")
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for ax, key, label in zip(axes, ["centroid_y", "rise_velocity", "circularity"], ["centroid y_c", "rise velocity v_c", "circularity"]):
        ax.plot(ref["t"], ref["ref_" + key], "k-", lw=2, label="MooNMD (Hysing 2009)")
        for name, d in data.items():
            ax.plot(d["t"], d[key], "--" if name == "1/20" else "-", label=f"SPH dx = {name}")
        ax.set_xlabel("t")
        ax.set_ylabel(label)
        ax.legend(fontsize=8)
    fig.suptitle("Hysing et al. 2009 case 1 (surface tension, CSF)")
    fig.tight_layout()
    fig.savefig(OUT / "surface_tension_hysing_case1.png", dpi=110)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
