"""Validation of linked bodies in waves (issue 14): the articulated raft of cases/raft_2d.toml.

Runs the `sph` CLI on the raft (two hinged floating boxes with a rotational damper at the hinge, in
the piston flume) for three damper settings and writes validation/joints.md plus
validation/raft_hinge.png (hinge angle and damper power against time) and validation/raft_energy.png
(the energy budget against time). Everything here is computed from the output frames (every 0.02 s);
tests/joints.rs closes the same budget step by step. Usage:
validation/.venv/bin/python validation/joints.py [--reuse]; ~15 minutes on 2 cores.
"""
import csv
import math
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
WORK = OUT / "work" / "joints"
SPH = pathlib.Path(os.environ.get("SPH", ROOT / "target" / "release" / "sph"))
G, RHO = 9.81, 1000.0
REUSE = "--reuse" in sys.argv
# Case constants (cases/raft_2d.toml): stroke, period, depth, half length, box height, hinge x.
STROKE, PERIOD, DEPTH, HALF, HEIGHT = 0.04, 1.0, 0.25, 0.3, 0.1
DAMPINGS = [1.0, 5.0, 20.0]
# The release in still water (tests/joints.rs, raft_released_in_still_water_...): the piston at
# rest, a 1.5 m tank with adami2012 walls, no artificial viscosity, the hinge's spring (k, rest
# angle) driving the raft from rest.
K, REST = 50.0, 0.2
RELEASE = [
    "body[0].motion.amplitude=[0.0, 0.0]",
    "fill[0].box.min=[0.75, 0.0]",
    "fill[0].box.max=[2.25, 0.25]",
    "boundary[0].box.min=[0.75, 0.0]",
    "boundary[0].box.max=[2.25, 0.6]",
    'boundary[0].open=["top"]',
    "boundary[0].model=adami2012",
    "simulation.artificial_viscosity=0.0",
    f"joint[0].stiffness={K}",
    f"joint[0].rest_angle={REST}",
    "simulation.end_time=1.5",
]


def run(out, *sets):
    if REUSE and (out / "run.json").exists():
        return
    cmd = [str(SPH), "run", str(ROOT / "cases" / "raft_2d.toml"), "--out", str(out), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)


def table(path, key=None):
    """Columns of a CSV as arrays; `key` = (column, value) keeps matching rows only."""
    rows = list(csv.DictReader(open(path)))
    if key:
        rows = [r for r in rows if r[key[0]] == key[1]]
    out = {}
    for k in rows[0]:
        try:
            out[k] = np.array([float(r[k]) for r in rows])
        except ValueError:
            pass
    return out


def theory():
    """Biesel's piston wave height, k, group speed, and the wave-following hinge amplitude."""
    w = 2 * math.pi / PERIOD
    k = w * w / G
    for _ in range(50):
        k -= (G * k * math.tanh(k * DEPTH) - w * w) / (G * (math.tanh(k * DEPTH) + k * DEPTH / math.cosh(k * DEPTH) ** 2))
    kd = k * DEPTH
    h = STROKE * 2 * (math.cosh(2 * kd) - 1) / (math.sinh(2 * kd) + 2 * kd)
    cg = 0.5 * w / k * (1 + 2 * kd / math.sinh(2 * kd))
    follow = h * (1 - math.cos(k * HALF)) / HALF
    return w, k, h, cg, follow


def budget(out):
    """Energy terms against time from the frames [J per metre]: piston work (trapezoid of −F·v),
    fluid and body energy changes, damper energy (trapezoid of the damper power)."""
    d = table(out / "diagnostics.csv")
    j = table(out / "joints.csv")
    t = d["time"]
    piston = table(out / "bodies.csv", ("body", "piston"))
    power_in = -piston["fx"] * piston["vx"]
    e_bodies = np.zeros_like(t)
    for name in ("front", "rear"):
        b = table(out / "bodies.csv", ("body", name))
        m = RHO * 0.5 * HALF * HEIGHT  # 500 kg/m³ × 0.3 m × 0.1 m
        inertia = m * (HALF**2 + HEIGHT**2) / 12
        e_bodies += 0.5 * m * (b["vx"] ** 2 + b["vy"] ** 2) + 0.5 * inertia * b["omega_z"] ** 2 + m * G * b["y"]
    cum = lambda p: np.concatenate([[0.0], np.cumsum(0.5 * (p[1:] + p[:-1]) * np.diff(t))])
    return {
        "t": t,
        "angle": j["angle"],
        "power": j["damper_power"],
        "piston": cum(power_in),
        "fluid": d["total"] - d["total"][0],
        "bodies": e_bodies - e_bodies[0],
        "damper": cum(j["damper_power"]),
    }


def harmonic(t, x, w, t0, t1):
    m = (t > t0 + 1e-9) & (t <= t1 + 1e-9)
    x = x[m] - x[m].mean()
    amp = 2 * abs(np.mean(x * np.exp(-1j * w * t[m])))
    return amp, amp / (math.sqrt(2) * x.std())


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    w, k, h, cg, follow = theory()
    flux = 0.125 * RHO * G * h * h * cg
    results = {}
    for c in DAMPINGS:
        out = WORK / f"c{c:g}"
        run(out, f"joint[0].damping={c}")
        results[c] = budget(out)
    rows = []
    for c, b in results.items():
        t = b["t"]
        amp, share = harmonic(t, b["angle"], w, 2.0, 4.0)
        m = t > 2.0 + 1e-9
        mean_p = b["power"][m].mean()
        end = len(t) - 1
        resid = b["piston"][end] - b["fluid"][end] - b["bodies"][end] - b["damper"][end]
        rows.append((c, amp, 100 * amp / follow, 100 * share, b["angle"][m].mean(), mean_p, 100 * mean_p / flux, b["piston"][end], b["fluid"][end], b["bodies"][end], b["damper"][end], resid))

    fig, ax = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    for c, b in results.items():
        ax[0].plot(b["t"], b["angle"], label=f"c = {c:g} N m s/rad")
        ax[1].plot(b["t"], b["power"], label=f"c = {c:g} N m s/rad")
    ax[0].set_ylabel("hinge angle θ_rear − θ_front [rad]")
    ax[1].set_ylabel("damper power c Δω̄² [W/m]")
    ax[1].set_xlabel("t [s]")
    for a in ax:
        a.axvspan(2.0, 4.0, color="0.92")
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "raft_hinge.png", dpi=120)

    b = results[1.0]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(b["t"], b["piston"], "k", label="piston work on the fluid")
    ax.plot(b["t"], b["fluid"], label="Δ fluid energy (kinetic + potential + internal)")
    ax.plot(b["t"], b["bodies"], label="Δ raft energy (kinetic + potential)")
    ax.plot(b["t"], b["damper"], label="damper ∫P dt")
    ax.plot(b["t"], b["piston"] - b["fluid"] - b["bodies"] - b["damper"], "--", label="remainder: the scheme's dissipation")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("energy [J/m]")
    ax.set_title("raft_2d, c = 1 N m s/rad (from the frames)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "raft_energy.png", dpi=120)

    lines = [
        "| c [N m s/rad] | hinge angle 1st harmonic [rad] | of wave-following | rms in that harmonic | mean angle [rad] | mean damper power [W/m] | of the incident flux | piston work [J/m] | Δ fluid | Δ raft | damper ∫P dt | remainder |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r[0]:g} | {r[1]:.4f} | {r[2]:.0f}% | {r[3]:.0f}% | {r[4]:+.4f} | {r[5]:.4f} | {r[6]:.1f}% | {r[7]:.3f} | {r[8]:+.3f} | {r[9]:+.4f} | {r[10]:.4f} | {r[11]:.3f} |"
        )
    print("\n".join(lines))
    print(f"theory: H = {h:.4f} m, k = {k:.3f} 1/m, cg = {cg:.3f} m/s, flux = {flux:.3f} W/m, wave-following hinge amplitude = {follow:.4f} rad")
    (WORK / "table.md").write_text("\n".join(lines) + "\n")

    fig, ax = plt.subplots(figsize=(7, 4))
    for c, style in [(0.0, "-"), (5.0, "--")]:
        out = WORK / f"release_c{c:g}"
        run(out, *RELEASE, f"joint[0].damping={c}")
        b = budget(out)
        total = b["fluid"] + b["bodies"] + 0.5 * K * (b["angle"] - REST) ** 2 - 0.5 * K * REST**2
        ax.plot(b["t"], total, "k" + style, label=f"c = {c:g}: Δ(fluid + raft + spring energy)")
        if c > 0:
            ax.plot(b["t"], -b["damper"], "g" + style, label=f"c = {c:g}: −damper ∫P dt")
            ax.plot(b["t"], total + b["damper"], "r" + style, label=f"c = {c:g}: Δ total + damper ∫P dt (the scheme's error)")
        print(f"release c = {c:g}: ΔE = {total[-1]:+.4f} J, largest |ΔE| = {abs(total).max():.4f} J, damper {b['damper'][-1]:.4f} J (frames)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("energy [J/m]")
    ax.set_title("raft released by its hinge spring in still water (½kθ₀² = 1 J)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "raft_release_energy.png", dpi=120)


if __name__ == "__main__":
    main()
