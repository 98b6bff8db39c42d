"""Rigid bodies from Python: sim.bodies, the SOLID and BODY particle kinds, bodies.csv and the HDF5 body rows."""

from __future__ import annotations

import csv

import numpy as np
import pytest

import sph_rs
from conftest import TANK

FLOATER = TANK + """
[[body]]
name = "log"
box = { min = [0.06, 0.16], max = [0.14, 0.24] }
density = 500.0
"""


@pytest.mark.parametrize("coupling,kind", [("pressure", sph_rs.SOLID), ("boundary_force", sph_rs.BODY)])
def test_bodies_state_and_kind(coupling, kind):
    sim = sph_rs.Simulation.from_toml_str(FLOATER + f'coupling = "{coupling}"\n')
    (b,) = sim.bodies
    assert b["name"] == "log" and b["motion"] == "free"
    assert b["mass"] == pytest.approx(500.0 * 0.08 * 0.08)
    assert b["position"] == pytest.approx([0.1, 0.2, 0.0])
    assert len(b["velocity"]) == 3 and len(b["orientation"]) == 4
    kinds = sim.kinds
    assert (kinds == kind).sum() > 0
    # The body's particles move with it.
    before = sim.positions[kinds == kind].copy()
    sim.step(50)
    after = sim.positions[kinds == kind]
    moved = np.asarray(sim.bodies[0]["position"][:2]) - np.array([0.1, 0.2])
    assert np.allclose(after - before, moved, atol=1e-9 + 1e-3 * np.abs(moved).max())
    assert sim.bodies[0]["force"][1] > 0.0  # the water holds it up


def test_bodies_csv_and_frames(tmp_path):
    sim = sph_rs.Simulation.from_toml_str(FLOATER, overrides={"simulation.end_time": 0.05, "simulation.output_interval": 0.025})
    sim.run(out=tmp_path, progress=False)
    rows = list(csv.DictReader(open(tmp_path / "bodies.csv")))
    assert [r["body"] for r in rows] == ["log"] * 3
    assert float(rows[-1]["time"]) == pytest.approx(0.05)
    assert float(rows[-1]["y"]) == pytest.approx(sim.bodies[0]["position"][1], abs=1e-8)


def test_bodies_in_hdf5_frames(tmp_path):
    h5py = pytest.importorskip("h5py")
    sim = sph_rs.Simulation.from_toml_str(FLOATER, overrides={"simulation.end_time": 0.05, "simulation.output_interval": 0.025})
    sim.run(out=tmp_path, progress=False)
    del sim  # the simulation keeps its output open for later runs
    with h5py.File(tmp_path / "particles.h5", "r", locking=False) as f:
        g = f["frames"][sorted(f["frames"])[-1]]
        assert g["body_position"].shape == (1, 3) and g["body_orientation"].shape == (1, 4)
        assert g.attrs["body_names"] == "log"
