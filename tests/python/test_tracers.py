"""Tracers in Python: ``Simulation.tracer(name)`` / ``tracers`` are id-order NumPy arrays, frames
carry them (also read back from ``particles.h5``), and ``Scene.add_tracer`` builds like TOML."""

from __future__ import annotations

import numpy as np
import pytest

import sph_rs
from conftest import REPO


def test_lock_exchange_salinity_and_rest_density():
    sim = sph_rs.Simulation.from_toml(REPO / "cases" / "lock_exchange_2d.toml", overrides={"simulation.dx": 0.02})
    s = sim.tracer("salinity")
    assert s.shape == (sim.n_particles,) and set(np.unique(s)) == {0.0, 0.065}
    assert set(sim.tracers) == {"salinity"}
    fluid = sim.kinds == 0
    brine = fluid & (s > 0)
    # m = rho0 dx^2 with rho0 = 1000 (1 + 0.77 S) (hydrostatic density on top of it)
    assert sim.masses[brine].mean() / sim.masses[fluid & (s == 0)].mean() == pytest.approx(1 + 0.77 * 0.065, rel=2e-3)
    with pytest.raises(KeyError, match="salinity"):
        sim.tracer("dye")
    f = sim.frame()
    np.testing.assert_array_equal(f.tracer("salinity"), s)


def test_scene_add_tracer_matches_toml(tmp_path):
    scene = (
        sph_rs.Scene(dimension=2, dx=0.05, end_time=0.1, periodic=[True, True], domain={"min": [0.0, 0.0], "max": [1.0, 1.0]})
        .add_fluid("water", 1000.0, sound_speed=10.0)
        .add_tracer("dye", diffusivity=1e-3)
        .add_fill(box=([0.0, 0.0], [1.0, 1.0]))
        .add_fill(box=([0.5, 0.0], [1.0, 1.0]), tracers={"dye": 1.0})
    )
    assert sph_rs.Scene.from_toml(scene.to_toml()) == scene
    sim = scene.build()
    c0 = sim.tracer("dye").copy()
    m = sim.masses
    sim.run(out=tmp_path / "out", progress=False)
    c = sim.tracer("dye")
    assert not np.array_equal(c, c0), "the step diffuses"
    assert np.sum(m * c) == pytest.approx(np.sum(m * c0), rel=1e-12)
    with sph_rs.read_output(tmp_path / "out") as r:
        np.testing.assert_array_equal(r[-1].tracers["dye"], c)
