"""Dam break from Python: run cases/dam_break_2d.toml, track the surge front and plot it against
Martin & Moyce (1952) and Koshizuka & Oka (1996).

The front Z is the largest x of the fluid particles within 2 dx of the floor; it is plotted as Z/a
against T = t sqrt(2 g / a), with a the initial column width. The reference data are read from
../shared/reference/dam_break_front.csv (next to the repository); without that file only the
simulation is plotted.

    python examples/dam_break.py                    # to t = 0.3 s (T = 3.5: the surge reaches the far wall), ~30 s
    python examples/dam_break.py --end-time 0.6     # the scene's full end time
"""

from __future__ import annotations

import argparse
import csv
import math
from collections import defaultdict
from pathlib import Path

import numpy as np

import sph_rs

REPO = Path(__file__).resolve().parents[1]
REFERENCE = REPO.parent / "shared" / "reference" / "dam_break_front.csv"


def surge_front(frame: sph_rs.Frame, dx: float, floor: float) -> float:
    """Largest x of the fluid particles within 2 dx of the floor."""
    fluid = frame.kinds == sph_rs.FLUID
    near = fluid & (frame.positions[:, 1] < floor + 2.0 * dx)
    return float(frame.positions[near, 0].max()) if near.any() else math.nan


def read_reference(path: Path) -> dict[str, tuple[list[float], list[float]]]:
    """Reference series by source: (T, Z/a); empty when the file is missing."""
    series: dict[str, tuple[list[float], list[float]]] = defaultdict(lambda: ([], []))
    if not path.is_file():
        print(f"note: {path} not found; plotting the simulation only")
        return {}
    with path.open() as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        for r in rows:
            series[r["source"]][0].append(float(r["T"]))
            series[r["source"]][1].append(float(r["Z_over_a"]))
    return dict(series)


def main() -> None:
    """Run the case, write the output and the plot, print the front."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", type=Path, default=REPO / "cases" / "dam_break_2d.toml")
    ap.add_argument("--end-time", type=float, default=0.3, help="simulated time [s] (default 0.3; 0 for the scene's)")
    ap.add_argument("--out", type=Path, default=REPO / "out" / "dam_break_py", help="output directory")
    ap.add_argument("--png", type=Path, default=None, help="plot file (default: OUT/surge_front.png)")
    ap.add_argument("--no-progress", action="store_true")
    args = ap.parse_args()

    overrides = {"simulation.end_time": args.end_time} if args.end_time else {}
    sim = sph_rs.Simulation.from_toml(args.scene, overrides=overrides)
    scene = sph_rs.Scene.from_toml(sim.scene_toml)
    dx = scene.simulation["dx"]
    g = abs(scene.simulation["gravity"][1])
    column = scene.fill[0]["box"]
    a = column["max"][0] - column["min"][0]
    floor = scene.boundary[0]["box"]["min"][1]
    print(f"{sim.n_fluid} fluid particles, column a = {a} m, to t = {sim.end_time} s -> {args.out}")

    try:
        summary = sim.run(out=args.out, progress=not args.no_progress)
        print(f"{summary['steps']} steps, {summary['particle_steps_per_second'] / 1e6:.2f} M particle-steps/s")
    except sph_rs.InstabilityError as e:
        # The frames written up to the failure are kept: plot those.
        print(f"the run stopped: {e}")

    T, Z = [], []
    with sph_rs.read_output(args.out) as frames:
        for f in frames:
            T.append(f.time * math.sqrt(2.0 * g / a))
            Z.append(surge_front(f, dx, floor) / a)
    T_arr, Z_arr = np.array(T), np.array(Z)
    for t_ref in (1.0, 2.0, 3.0):
        if T_arr[-1] >= t_ref:
            print(f"T = {t_ref}: Z/a = {np.interp(t_ref, T_arr, Z_arr):.3f}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.5))
    # The surge reaches the far wall (x = 4a) at T ~ 3.3; after that the "front" is the wall.
    wall = (scene.boundary[0]["box"]["max"][0] - column["min"][0]) / a
    hit = np.argmax(Z_arr >= wall - 2 * dx / a) if (Z_arr >= wall - 2 * dx / a).any() else len(Z_arr)
    ax.plot(T_arr[: hit + 1], Z_arr[: hit + 1], "-", color="C0", label=f"sph_rs (dx = a/{a / dx:.0f})")
    markers = iter("osd^v")
    for source, (t, z) in read_reference(REFERENCE).items():
        ax.plot(t, z, next(markers, "x"), mfc="none", label=source.replace("_", " "))
    ax.set_xlabel(r"$T = t\,\sqrt{2g/a}$")
    ax.set_ylabel(r"$Z/a$")
    ax.set_xlim(0, max(3.5, min(T_arr[-1], 10.0)))
    ax.set_ylim(1, max(4.5, wall + 0.2))
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("Dam break: surge front")
    png = args.png or args.out / "surge_front.png"
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print(f"plot: {png}")


if __name__ == "__main__":
    main()
