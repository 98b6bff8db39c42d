"""Shared scenes and helpers for the sph_rs tests: small 2D scenes (dx = 0.02 m) and short runs."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

import sph_rs

REPO = Path(__file__).resolve().parents[2]

# A water column 0.1 m x 0.2 m collapsing in a 0.4 m tank: 50 fluid particles, things move.
SMALL_DAM = """\
[simulation]
dimension = 2
dx = 0.02
end_time = 0.1
output_interval = 0.02
gravity = [0.0, -9.81]

[[fluid]]
name = "water"
density = 1000.0
sound_speed = 20.0

[[fill]]
fluid = "water"
box = { min = [0.0, 0.0], max = [0.1, 0.2] }

[[boundary]]
model = "force_particles"
box = { min = [0.0, 0.0], max = [0.4, 0.4] }
open = ["top"]

[[probe]]
name = "floor"
position = [0.05, 0.02]
"""

# Still water 0.2 m deep filling a 0.2 m wide tank: 100 fluid particles, stable for long runs.
TANK = """\
[simulation]
dimension = 2
dx = 0.02
end_time = 1.0
output_interval = 0.05
gravity = [0.0, -9.81]

[[fluid]]
name = "water"
density = 1000.0
sound_speed = 20.0

[[fill]]
box = { min = [0.0, 0.0], max = [0.2, 0.2] }

[[boundary]]
box = { min = [0.0, 0.0], max = [0.2, 0.4] }
open = ["top"]
"""


def small_dam_scene() -> sph_rs.Scene:
    """The SMALL_DAM scene made with the builder."""
    s = sph_rs.Scene(dimension=2, dx=0.02, end_time=0.1, output_interval=0.02, gravity=[0.0, -9.81])
    s.add_fluid("water", density=1000.0, sound_speed=20.0)
    s.add_fill(fluid="water", box=([0.0, 0.0], [0.1, 0.2]))
    s.add_boundary(model="force_particles", box=([0.0, 0.0], [0.4, 0.4]), open=["top"])
    s.add_probe([0.05, 0.02], name="floor")
    return s


@pytest.fixture
def small_dam() -> sph_rs.Simulation:
    """A fresh small dam-break simulation."""
    return sph_rs.Simulation.from_toml_str(SMALL_DAM, file="small_dam.toml")


def cli() -> str | None:
    """The `sph` executable: $SPH_CLI, `sph` on PATH, or the workspace's release build."""
    if os.environ.get("SPH_CLI"):
        return os.environ["SPH_CLI"]
    found = shutil.which("sph")
    if found:
        return found
    built = REPO / "target" / "release" / "sph"
    return str(built) if built.exists() else None
