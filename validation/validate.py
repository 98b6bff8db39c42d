"""Full-resolution validation of the core engine against experiment and analytic solutions.

Runs the `sph` CLI on the cases in cases/ at finer resolution than CI, reads particles.h5, and writes
validation/RESULTS.md plus PNG plots. Usage: bash validation/run.sh [--quick]
"""
import json
import math
import pathlib
import subprocess
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from analytic import L, V0 as v0, u_exact

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "validation"
WORK = OUT / "work"
SPH = ROOT / "target" / "release" / "sph"
QUICK = "--quick" in sys.argv
REF = [ROOT.parent / "shared" / "reference", OUT / "reference"]


def reference(name):
    for d in REF:
        p = d / name
        if p.exists():
            rows = [l.strip().split(",") for l in p.read_text().splitlines() if l.strip() and not l.startswith("#")]
            return rows[0], rows[1:]
    raise FileNotFoundError(name)


def run(case, out, *sets):
    cmd = [str(SPH), "run", str(ROOT / "cases" / f"{case}.toml"), "--out", str(out), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)
    return json.loads((out / "run.json").read_text())


def frames(out):
    f = h5py.File(out / "particles.h5", "r")
    for name in sorted(f["frames"]):
        g = f["frames"][name]
        yield g.attrs["time"], {k: g[k][:] for k in g}


lines = ["# Validation results (full resolution)", "",
         "Produced by `bash validation/run.sh` on a 2-core x86-64 machine; every number below comes from this run.", ""]

# ---------------------------------------------------------------- dam break
A = 0.146
scale = math.sqrt(2 * 9.81 / A)
hdr, rows = reference("dam_break_front.csv")
series = {}
for r in rows:
    series.setdefault(r[0], []).append((float(r[1]), float(r[2])))
lines += ["## Dam break: surge front (Koshizuka & Oka 1996 geometry; Martin & Moyce 1952)", "",
          "Front = largest x of fluid particles within 2 dx of the floor; T = t·√(2g/a).", ""]
fig, ax = plt.subplots(figsize=(7, 5))
for src, pts in series.items():
    pts = np.array(pts)
    ax.plot(pts[:, 0], pts[:, 1], "o", label=src.replace("_", " "))
tt = np.linspace(0, 3, 50)
ax.plot(tt, 1 + 2 * tt, "k--", label="Ritter (dry bed)")
table = ["| a/dx | particles | T | Z/a | vs KO | vs MM a=2.25in |", "|---|---|---|---|---|---|"]
for n in ([40] if QUICK else [40, 80]):
    dx = A / n
    out = WORK / f"dam_break_{n}"
    info = run("dam_break_2d", out, f"simulation.dx={dx}", "simulation.end_time=0.26", f"simulation.output_interval={0.05 / scale}")
    Ts, Zs = [], []
    for t, fr in frames(out):
        x = fr["position"][fr["kind"] == 0]
        Ts.append(t * scale)
        Zs.append(x[x[:, 1] < 2 * dx, 0].max() / A)
    Ts, Zs = np.array(Ts), np.array(Zs)
    ax.plot(Ts, Zs, "-", label=f"sph a/dx = {n}")
    ko, mm = np.array(series["koshizuka_oka_1996"]), np.array(series["martin_moyce_a2.25in"])
    for T in [1.0, 1.5, 2.0, 2.5]:
        z = np.interp(T, Ts, Zs)
        table.append(f"| {n} | {info['n_fluid']} | {T} | {z:.3f} | {100 * (z / np.interp(T, ko[:, 0], ko[:, 1]) - 1):+.1f}% | {100 * (z / np.interp(T, mm[:, 0], mm[:, 1]) - 1):+.1f}% |")
ax.set_xlim(0, 3)
ax.set_ylim(1, 4.5)
ax.set_xlabel("T = t √(2g/a)")
ax.set_ylabel("Z / a")
ax.legend()
ax.set_title("Dam break surge front")
fig.savefig(OUT / "dam_break_front.png", dpi=110)
lines += table + ["", "![front](dam_break_front.png)", ""]

# ---------------------------------------------------------------- Poiseuille


lines += ["## Start-up Poiseuille flow (Morris, Fox & Zhu 1997)", "",
          "L∞ error of u over all fluid particles, as % of v0 = 2.5e-5 m/s.", "",
          "| particles across | t [s] | max error |", "|---|---|---|"]
fig, ax = plt.subplots(figsize=(7, 5))
for n in ([40] if QUICK else [40, 80]):
    out = WORK / f"poiseuille_{n}"
    run("poiseuille_2d", out, f"simulation.dx={L / n}", "simulation.end_time=0.225", "simulation.output_interval=0.0225", "boundary[0].layers=6" if n > 40 else "boundary[0].layers=5")
    for t, fr in frames(out):
        if not any(abs(t - s) < 1e-9 for s in (0.0225, 0.045, 0.1125, 0.225)):
            continue
        fl = fr["kind"] == 0
        y, u = fr["position"][fl, 1], fr["velocity"][fl, 0]
        err = np.abs(u - u_exact(y, t)).max() / v0
        lines.append(f"| {n} | {t:.4f} | {100 * err:.2f}% |")
        if n == 40:
            o = np.argsort(y)
            ax.plot(u[o] / v0, y[o] / L, ".", ms=2)
            yy = np.linspace(0, L, 200)
            ax.plot(u_exact(yy, t) / v0, yy / L, "k-", lw=0.8)
ax.set_xlabel("u / v0")
ax.set_ylabel("y / L")
ax.set_title("Poiseuille start-up: SPH (dots, 40 across) vs series (lines)\nt = 0.0225, 0.045, 0.1125, 0.225 s")
fig.savefig(OUT / "poiseuille_profiles.png", dpi=110)
lines += ["", "![profiles](poiseuille_profiles.png)", ""]

# ---------------------------------------------------------------- Taylor-Green
lines += ["## Taylor-Green vortex, Re = 100", "", "Kinetic-energy decay rate fitted over 0 ≤ t ≤ 1 (exact −16π²/Re = −1.5791).", "",
          "| particles | decay rate | error |", "|---|---|---|"]
fig, ax = plt.subplots(figsize=(7, 5))
exact_rate = -16 * math.pi ** 2 / 100
for n in ([50] if QUICK else [50, 100]):
    out = WORK / f"taylor_green_{n}"
    run("taylor_green_2d", out, f"simulation.dx={1.0 / n}", "simulation.end_time=1.0", "simulation.output_interval=0.05")
    d = np.genfromtxt(out / "diagnostics.csv", delimiter=",", names=True)
    rate = np.polyfit(d["time"], np.log(d["kinetic"]), 1)[0]
    lines.append(f"| {n}² | {rate:.4f} | {100 * (rate / exact_rate - 1):+.1f}% |")
    ax.semilogy(d["time"], d["kinetic"] / d["kinetic"][0], label=f"sph {n}²")
tt = np.linspace(0, 1, 50)
ax.semilogy(tt, np.exp(exact_rate * tt), "k--", label="exact")
ax.set_xlabel("t")
ax.set_ylabel("KE / KE(0)")
ax.legend()
ax.set_title("Taylor-Green kinetic energy decay, Re = 100")
fig.savefig(OUT / "taylor_green_decay.png", dpi=110)
lines += ["", "![decay](taylor_green_decay.png)", ""]

# ---------------------------------------------------------------- hydrostatic
lines += ["## Hydrostatic tank (H = 1 m)", "", "| dx | t [s] | p(0)/ρgH (fit) | slope/ρg | rms |v|/√(gH) | max |v|/√(gH) |", "|---|---|---|---|---|---|"]
out = WORK / "hydrostatic"
run("hydrostatic_2d", out)
fig, ax = plt.subplots(figsize=(5, 6))
for t, fr in frames(out):
    if t < 1.999:
        continue
    fl = fr["kind"] == 0
    x, p, v = fr["position"][fl], fr["pressure"][fl], fr["velocity"][fl]
    m = (np.abs(x[:, 0] - 0.5) < 0.3) & (x[:, 1] > 0.1) & (x[:, 1] < 0.8)
    a = np.polyfit(x[m, 1], p[m], 1)
    s = np.linalg.norm(v, axis=1)
    if abs(t - 2.0) < 1e-6 or abs(t - 3.0) < 1e-6:
        lines.append(f"| 0.02 | {t:.1f} | {a[1] / 9810:.4f} | {-a[0] / 9810:.4f} | {100 * np.sqrt((s ** 2).mean()) / math.sqrt(9.81):.3f}% | {100 * s.max() / math.sqrt(9.81):.3f}% |")
    if abs(t - 3.0) < 1e-6:
        ax.plot(p / 1000, x[:, 1], ".", ms=2, label="sph, t = 3 s")
yy = np.linspace(0, 1, 10)
ax.plot(9.81 * (1 - yy), yy, "k-", label="ρ g (H - y)")
ax.set_xlabel("p [kPa]")
ax.set_ylabel("y [m]")
ax.legend()
ax.set_title("Hydrostatic pressure")
fig.savefig(OUT / "hydrostatic_pressure.png", dpi=110)
lines += ["", "![pressure](hydrostatic_pressure.png)", ""]

# keep the schemes comparison that validation/schemes.py writes between its markers
old = (OUT / "RESULTS.md").read_text() if (OUT / "RESULTS.md").exists() else ""
if "<!-- schemes -->" in old:
    lines += [old[old.index("<!-- schemes -->"):old.index("<!-- /schemes -->") + len("<!-- /schemes -->")], ""]
(OUT / "RESULTS.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
