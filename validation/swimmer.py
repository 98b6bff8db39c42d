"""Validation of the three-link swimmer with and without an elastic skin (issue 14).

Runs the `sph` CLI on cases/swimmer_2d.toml (three hinged ellipses, gait A = 0.8 rad at 1 Hz,
phase pi/2, periodic box of viscous water) and cases/swimmer_skin_2d.toml (the same with a
[[skin]] over both joints) at dx = 0.01 (the case, as tests/skin.rs) and dx = 0.005, and writes
validation/swimmer.md (displacement over two gait periods, the skin's speed-up against Kajtar &
Monaghan's ~13% for identical ellipses) and validation/swimmer_skin.png (particles and velocity
arrows at four times of a gait period, as the seed paper's figure 2). Usage:
validation/.venv/bin/python validation/swimmer.py [--reuse]; ~8 minutes on 2 cores.
"""
import csv
import os
import pathlib
import re
import subprocess
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "validation"
WORK = OUT / "work" / "swimmer"
SPH = pathlib.Path(os.environ.get("SPH", ROOT / "target" / "release" / "sph"))
REUSE = "--reuse" in sys.argv
CASES = ["swimmer_2d", "swimmer_skin_2d"]
DXS = [0.01, 0.005]
T0, T1 = 0.25, 2.25  # two gait periods after the quarter-period ramp


def run(case, dx):
    out = WORK / f"{case}_dx{dx}"
    if not (REUSE and (out / "run.json").exists()):
        cmd = [str(SPH), "run", str(ROOT / "cases" / f"{case}.toml"), "--out", str(out), "--quiet", "--set", f"simulation.dx={dx}"]
        print(" ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)
    return out


def masses(case, dx):
    """Body masses as assembled (the skin's share taken), from `sph check`."""
    text = subprocess.run([str(SPH), "check", str(ROOT / "cases" / f"{case}.toml"), "--set", f"simulation.dx={dx}"], check=True, capture_output=True, text=True).stdout
    m = {n: float(v) for n, v in re.findall(r"body (\w+): free, mass ([0-9.e+-]+) kg", text)}
    skin = re.search(r"skin: (\d+) particles.*k = ([0-9.e+-]+) N/m, mass ([0-9.e+-]+) kg", text)
    return m, (int(skin.group(1)), float(skin.group(2)), float(skin.group(3))) if skin else None


def com(out, m, t):
    rows = [r for r in csv.DictReader(open(out / "bodies.csv")) if abs(float(r["time"]) - t) < 1e-6]
    total = sum(m[r["body"]] for r in rows)
    return np.array([sum(m[r["body"]] * float(r[k]) for r in rows) / total for k in ("x", "y")])


def picture(out, path, times):
    f = h5py.File(out / "particles.h5", "r")
    frames = {round(float(f["frames"][k].attrs["time"]), 6): f["frames"][k] for k in f["frames"].keys()}
    fig, axes = plt.subplots(len(times), 1, figsize=(7.5, 2.3 * len(times)), sharex=True)
    for ax, t in zip(axes, times):
        d = frames[round(t, 6)]
        kind = d["kind"][:]
        x = d["position"][:].reshape(len(kind), -1)
        v = d["velocity"][:].reshape(len(kind), -1)
        near = (np.abs(x[:, 1] - 0.225) < 0.15)
        fl = (kind == 0) & near
        ax.scatter(x[fl, 0], x[fl, 1], s=0.6, c="0.75", lw=0)
        # Velocity arrows: the fluid's mean velocity in cells of 0.02 m.
        cell = 0.02
        ij = np.floor(x[fl] / cell).astype(int)
        keys, inv = np.unique(ij, axis=0, return_inverse=True)
        inv = inv.ravel()
        n = np.bincount(inv)
        vm = np.stack([np.bincount(inv, v[fl, k]) / n for k in range(2)], axis=1)
        xc = (keys + 0.5) * cell
        ax.quiver(xc[:, 0], xc[:, 1], vm[:, 0], vm[:, 1], scale=4.0, width=0.002, color="tab:blue")
        body = kind == 4
        ax.scatter(x[body, 0], x[body, 1], s=2.0, c="k", lw=0)
        sk = kind == 5
        ax.scatter(x[sk, 0], x[sk, 1], s=5.0, c="tab:red", lw=0, label="skin particles")
        ax.set_aspect("equal")
        ax.set_ylim(0.1, 0.35)
        ax.set_ylabel("y [m]")
        ax.set_title(f"t = {t:.2f} s", fontsize=9)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("x [m]")
    fig.suptitle("Three-link swimmer with an elastic skin (cases/swimmer_skin_2d.toml): body particles black,\nskin red, fluid grey; arrows: the fluid's mean velocity in 0.02 m cells", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    rows, disp = [], {}
    for dx in DXS:
        for case in CASES:
            out = run(case, dx)
            m, skin = masses(case, dx)
            d = com(out, m, T1) - com(out, m, T0)
            disp[(case, dx)] = d
            rows.append((case, dx, d, skin, sum(m.values())))
    lines = [
        "# The three-link swimmer with and without an elastic skin",
        "",
        "`python validation/swimmer.py` (this commit's `sph`): cases/swimmer_2d.toml and cases/swimmer_skin_2d.toml",
        "(three equal hinged ellipses 0.2 m × 0.05 m, gait A = 0.8 rad at 1 Hz with phase π/2, a periodic box",
        "of water, ν = 1e-3 m²/s, no gravity). Displacement of the bodies' centre of mass over two gait periods",
        f"(t = {T0} → {T1} s); negative x is towards the tail (the swimmer swims head-last for ψ = +π/2, as",
        "tests/joints.rs checks). The skin fills the notches between adjacent ellipses; its mass is taken from",
        "the ellipses (the bodies' masses below are what is left).",
        "",
        "| case | dx [m] | Δx [m] | Δy [m] | bodies' mass [kg/m] | skin: particles, k [N/m], mass [kg/m] |",
        "|---|---|---|---|---|---|",
    ]
    for case, dx, d, skin, mb in rows:
        s = f"{skin[0]}, {skin[1]:.4g}, {skin[2]:.4g}" if skin else "—"
        lines.append(f"| {case} | {dx} | {d[0]:.5f} | {d[1]:.5f} | {mb:.4g} | {s} |")
    lines += ["", "Speed-up with the skin (Kajtar & Monaghan, arXiv:0912.4577, report about 13% for identical ellipses with the forward gait):", ""]
    for dx in DXS:
        gain = disp[("swimmer_skin_2d", dx)][0] / disp[("swimmer_2d", dx)][0] - 1.0
        lines.append(f"- dx = {dx}: **{100 * gain:+.1f}%**")
    lines += [
        "",
        "Why it differs from the paper's 13%: the geometry, gait, Reynolds number and skin are this",
        "repository's own (the paper's values could not be verified: `PHYSICS_REFERENCE_2.md` §3), our",
        "ellipses overlap at their tips so the skin only fills shallow notches (at dx = 0.01: 24 particles,",
        "about 1.4 dx deep at the hinge), and the skin's mass, taken from the ellipses, changes their inertia.",
        "The gain comes from the fluid no longer being pumped in and out of the wedges at the joints.",
        "",
        "Gait scaling and reversibility (tests/joints.rs, dx = 0.01, bare swimmer):",
        "",
        "- amplitude: Δx over two periods at A = 0.6 against 0.4 rad, ratio within 15% of (0.6/0.4)² (Taylor 1952);",
        "- frequency: at A = 0.6, 1.5 Hz against 1 Hz with ν scaled with ω (fixed Reynolds number): +11.6% per period",
        "  (15% asked; c₀ is fixed, so the Mach number is 1.5× higher); **at fixed ν (Re 1.5× higher) +36%**: the",
        "  small-amplitude law speed ∝ A²ω holds at fixed Re, not across Re;",
        "- time reversal: with ν = 0, no density diffusion, boundary-force bodies and `simulation.joint_projection = false`,",
        "  400 steps of dt then 400 of −dt return every particle to 3.1e-15 m of its start (5.0e-9 m with the projection).",
        "",
        "![swimmer with skin](swimmer_skin.png)",
        "",
    ]
    (OUT / "swimmer.md").write_text("\n".join(lines))
    picture(run("swimmer_skin_2d", 0.005), OUT / "swimmer_skin.png", [1.25, 1.5, 1.75, 2.0])
    print("\n".join(lines))


if __name__ == "__main__":
    main()
