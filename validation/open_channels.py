"""Validation of open boundaries with several fluids and with water levels (issue 17), at the CI
resolution and twice as fine:

- cases/channel_two_fluids_2d.toml: water (1000 kg/m^3) through an inlet over the lower half of a
  channel, oil (800 kg/m^3) over the upper half, one dynamic viscosity, one outlet. Exact: the
  one-fluid parabola u = 6 U y (H - y)/H^2 across both, each fluid carrying half the flow, the
  interface at H/2. Measured over t in [3, 5] s at x = 2H: profile error (largest bin mean of
  u - parabola, % of 1.5 U), each fluid's net mass crossing x = 2H against rho_k U H/2, the water's
  volume depth in the slab.
- cases/open_channel_2d.toml: a free-surface channel between an inlet and an outlet with
  water_level = d = 0.5 m, U = 0.5 m/s, free-slip floor. Exact: uniform flow at depth d, speed U.
  Measured over t in [3, 14] s on x in [0.5, 2.5] m: mean depth and mean speed (worst frame), the
  free surface (highest particle per 0.1 m + dx/2) against d.

The inlet/outlet mass totals are checked in tests/open_boundaries.rs (Simulation::open_boundary_totals).
Writes validation/open_channels.md and validation/open_channels.png.
Usage: validation/.venv/bin/python validation/open_channels.py [--reuse]
"""
import os
import pathlib
import subprocess
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "validation"
WORK = OUT / "work" / "open_channels"
SPH = pathlib.Path(os.environ.get("SPH", ROOT / "target" / "release" / "sph"))
REUSE = "--reuse" in sys.argv
END = 14.0  # the open channel's end time [s]: three periods of its reflected start-up wave


def run(case, dx, out, interval, end=None):
    if REUSE and (out / "run.json").exists():
        return
    cmd = [str(SPH), "run", str(ROOT / "cases" / f"{case}.toml"), "--out", str(out), "--quiet",
           "--set", f"simulation.dx={dx}", "--set", f"simulation.output_interval={interval}"]
    if end is not None:
        cmd += ["--set", f"simulation.end_time={end}"]
    subprocess.run(cmd, check=True)


def frames(out):
    with h5py.File(out / "particles.h5", "r") as f:
        for k in sorted(f["frames"].keys()):
            g = f["frames"][k]
            yield (g.attrs["time"], {n: g[n][:] for n in ("position", "velocity", "density", "mass", "kind", "material", "id")})


def two_fluids(dx):
    out = WORK / f"two_fluids_dx{dx:.4f}"
    run("channel_two_fluids_2d", dx, out, 0.1)
    H, U, xs, width = 1.0, 1.0, 2.0, 0.5
    nb = int(round(H / dx))
    su, cnt = np.zeros(nb), np.zeros(nb)
    crossed = [0.0, 0.0]
    depths = []
    prev = None
    for t, g in frames(out):
        if t < 3.0 - 1e-9:
            prev = g
            continue
        x, v, fl, mat = g["position"], g["velocity"], g["kind"] == 0, g["material"]
        sel = fl & (np.abs(x[:, 0] - xs) < 0.5 * width)
        y, u = x[sel, 1], v[sel, 0]
        b = np.clip((y / dx).astype(int), 0, nb - 1)
        np.add.at(su, b, u - 6 * U * y * (H - y) / H**2)
        np.add.at(cnt, b, 1)
        w = sel & (mat == 0)
        depths.append((g["mass"][w] / g["density"][w]).sum() / width)
        if t > 3.0 + 1e-9:
            common, ia, ib = np.intersect1d(prev["id"], g["id"], return_indices=True)
            a, bb = prev["position"][ia, 0], x[ib, 0]
            for q in (0, 1):
                mm = (mat[ib] == q) & fl[ib]
                crossed[q] += g["mass"][ib][mm & (a < xs) & (bb >= xs)].sum() - g["mass"][ib][mm & (a >= xs) & (bb < xs)].sum()
        prev = g
    e = su / cnt
    yc = (np.arange(nb) + 0.5) * dx
    flux = [crossed[0] / 2.0 / (1000 * U * H / 2) - 1, crossed[1] / 2.0 / (800 * U * H / 2) - 1]
    return {"H/dx": round(H / dx), "profile": 100 * np.abs(e).max() / (1.5 * U), "water": 100 * flux[0], "oil": 100 * flux[1],
            "depth": (min(depths), max(depths)), "curve": (yc, e)}


def open_channel(dx):
    out = WORK / f"open_channel_dx{dx:.4f}"
    run("open_channel_2d", dx, out, 0.25, END)
    d, U, x0, x1 = 0.5, 0.5, 0.5, 2.5
    series = []
    for t, g in frames(out):
        x, v, fl = g["position"], g["velocity"], g["kind"] == 0
        s = fl & (x[:, 0] > x0) & (x[:, 0] < x1)
        depth = (g["mass"][s] / g["density"][s]).sum() / (x1 - x0)
        u = (g["mass"][s] * v[s, 0]).sum() / g["mass"][s].sum()
        tops = [x[s & (np.abs(x[:, 0] - c) < 0.05), 1].max() + 0.5 * dx for c in np.arange(x0 + 0.05, x1, 0.1)]
        surface = max(abs(y - d) for y in tops)
        series.append((t, depth / d - 1, u / U - 1, surface))
    late = [r for r in series if r[0] >= 3.0 - 1e-9]
    return {"d/dx": round(d / dx), "depth": (100 * min(r[1] for r in late), 100 * max(r[1] for r in late)),
            "speed": (100 * min(r[2] for r in late), 100 * max(r[2] for r in late)),
            "surface": max(r[3] for r in late), "dx": dx, "series": series}


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    tf = [two_fluids(dx) for dx in (0.05, 0.025)]
    oc = [open_channel(dx) for dx in (0.025, 0.0125)]
    lines = ["# Open boundaries with several fluids and with water levels", "",
             "Generated by `validation/open_channels.py` (the CI resolution, then twice as fine).", "",
             "## Two fluids through their own inlets (`cases/channel_two_fluids_2d.toml`)", "",
             "Water (1000 kg/m³) through an inlet over the channel's lower half, oil (800 kg/m³) over the upper half, both at U = 1 m/s,",
             "one dynamic viscosity (μ = 100 Pa s), one outlet; exact: the one-fluid parabola across both, each fluid half the flow,",
             "the interface at H/2. Over t ∈ [3, 5] s at x = 2H (slab 0.5H wide); crossings from frames 0.1 s apart.", "",
             "| H/dx | profile error [% of 1.5U] (target 2%) | water crossing x = 2H [%] | oil crossing [%] (target 1%) | water depth [m] (H/2 = 0.5) |",
             "|---|---|---|---|---|"]
    for r in tf:
        lines.append(f"| {r['H/dx']} | {r['profile']:.2f} | {r['water']:+.2f} | {r['oil']:+.2f} | {r['depth'][0]:.4f}–{r['depth'][1]:.4f} |")
    lines += ["", "## Open channel between water levels (`cases/open_channel_2d.toml`)", "",
              "Inlet and outlet at `water_level = 0.5` m, U = 0.5 m/s (Fr 0.23), free-slip floor, no viscosity but α = 0.02;",
              "exact: uniform flow at depth d and speed U. Over t ∈ [3, 14] s (frames 0.25 s apart) on x ∈ [0.5, 2.5] m.", "",
              "| d/dx | mean depth − d [%] (target 2%) | mean speed − U [%] (target 3%) | surface, largest \\|y − d\\| (CI target 0.5 dx) |",
              "|---|---|---|---|"]
    for r in oc:
        lines.append(f"| {r['d/dx']} | {r['depth'][0]:+.2f} … {r['depth'][1]:+.2f} | {r['speed'][0]:+.2f} … {r['speed'][1]:+.2f} | {1000 * r['surface']:.1f} mm = {r['surface'] / r['dx']:.2f} dx |")
    lines += ["", "In the first second the free surface settles by about 1 cm (its particles' kernels are truncated) while",
              "both boundaries hold the level at d: that launches a surface wave which both level boundaries reflect (a",
              "fixed level reflects surface waves), so the mean speed swings by a few per cent with a period of about",
              "4.3 s and does not decay over the run (plot). At d/dx = 40 the swing is larger (less numerical damping)",
              "and **misses the 3% asked of the speed** (−3.5…+3.6%). The surface deficit does not shrink with dx: in metres",
              "the two resolutions agree, so at d/dx = 40 it exceeds the CI test's half-spacing criterion, a fixed fraction",
              "of dx. What would remove both: a start that is in balance with the SPH free surface (the level boundaries",
              "at the settled level), or a damping zone for surface waves before the outlet; neither is built.",
              "Two fluids: crossings counted from frames 0.1 s apart (each particle is 0.25% of a fluid's 2 s flux at",
              "H/dx 20); the CI test's figures (tests/open_boundaries.rs) come from the same run stepped from Rust.",
              "", "![open channels](open_channels.png)", ""]
    (OUT / "open_channels.md").write_text("\n".join(lines))
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for r in tf:
        yc, e = r["curve"]
        ax[0].plot(100 * e / 1.5, yc, label=f"H/dx = {r['H/dx']}")
    ax[0].axhline(0.5, color="k", lw=0.5, ls=":")
    ax[0].set_xlabel("mean u − parabola [% of 1.5U]")
    ax[0].set_ylabel("y [m] (water below 0.5, oil above)")
    ax[0].set_title("two fluids: profile at x = 2H")
    ax[0].legend()
    for r in oc:
        s = np.array(r["series"])
        ax[1].plot(s[:, 0], 100 * s[:, 1], label=f"depth, d/dx = {r['d/dx']}")
        ax[1].plot(s[:, 0], 100 * s[:, 2], ls="--", label=f"speed, d/dx = {r['d/dx']}")
    ax[1].axhspan(-2, 2, color="0.9")
    ax[1].axvline(3.0, color="k", lw=0.5, ls=":")
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("error [%]")
    ax[1].set_title("open channel: mean depth and speed on x ∈ [0.5, 2.5] m")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "open_channels.png", dpi=110)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
