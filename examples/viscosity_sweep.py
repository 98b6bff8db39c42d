"""A parameter sweep from Python: start-up Poiseuille flow (cases/poiseuille_2d.toml) for a few
viscosities, centreline velocity at t = 0.1125 s against the analytic series (Morris, Fox & Zhu
1997).

Each case is the scene with overrides (viscosity, the matching reference speed, a short end time);
nothing is written to disk. v0 = F L^2 / (8 nu) is the steady centreline velocity.

    python examples/viscosity_sweep.py
    python examples/viscosity_sweep.py --nu 5e-7 1e-6 2e-6 4e-6 --time 0.05
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

import sph_rs

REPO = Path(__file__).resolve().parents[1]


def analytic_centreline(F: float, L: float, nu: float, t: float, terms: int = 50) -> float:
    """u(L/2, t) of start-up plane Poiseuille flow (series solution)."""
    y = L / 2
    u = F / (2 * nu) * y * (L - y)
    for n in range(terms):
        k = 2 * n + 1
        u -= 4 * F * L**2 / (nu * math.pi**3 * k**3) * math.sin(k * math.pi * y / L) * math.exp(-(k**2) * math.pi**2 * nu * t / L**2)
    return u


def centreline_velocity(sim: sph_rs.Simulation, L: float, dx: float) -> float:
    """Mean x velocity of the fluid particles within dx of the channel's centreline."""
    fluid = sim.kinds == sph_rs.FLUID
    near = fluid & (np.abs(sim.positions[:, 1] - L / 2) < dx)
    return float(sim.velocities[near, 0].mean())


def main() -> None:
    """Run the sweep and print a table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", type=Path, default=REPO / "cases" / "poiseuille_2d.toml")
    ap.add_argument("--nu", type=float, nargs="+", default=[0.5e-6, 1e-6, 2e-6], help="kinematic viscosities [m^2/s]")
    ap.add_argument("--time", type=float, default=0.1125, help="sample time [s]")
    args = ap.parse_args()

    base = sph_rs.Scene.load(args.scene)
    F = base.simulation["gravity"][0]
    L = base.fill[0]["box"]["max"][1] - base.fill[0]["box"]["min"][1]
    dx = base.simulation["dx"]
    print(f"{'nu [m2/s]':>10} {'v0 [m/s]':>10} {'u_sph/v0':>9} {'u_exact/v0':>10} {'error':>7} {'steps':>6}")
    for nu in args.nu:
        v0 = F * L**2 / (8 * nu)
        sim = sph_rs.Simulation.from_toml(
            args.scene,
            overrides={
                "fluid[0].viscosity": nu,
                "fluid[0].reference_speed": v0,
                "simulation.end_time": args.time,
            },
        )
        sim.run(progress=False)
        u = centreline_velocity(sim, L, dx)
        exact = analytic_centreline(F, L, nu, args.time)
        print(f"{nu:10.2e} {v0:10.3e} {u / v0:9.4f} {exact / v0:10.4f} {(u - exact) / exact:7.2%} {sim.steps:6d}")


if __name__ == "__main__":
    main()
