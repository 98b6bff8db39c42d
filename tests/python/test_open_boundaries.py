"""Open boundaries in Python (issue 17): ``Scene.add_inlet``/``add_outlet`` build a channel whose
particle count changes as fluid enters and leaves; the arrays follow the count, ids stay unique."""

from __future__ import annotations

import numpy as np
import pytest

import sph_rs


def channel() -> sph_rs.Scene:
    s = sph_rs.Scene(dimension=2, dx=0.1, end_time=0.5, output_interval=0.1, h_over_dx=2.0)
    s.add_fluid("water", density=1000.0, viscosity=0.1, reference_speed=1.5)
    s.add_fill(box=([0.0, 0.0], [2.4, 1.0]), velocity=[1.0, 0.0], hydrostatic=False)
    s.add_boundary(box=([-0.8, 0.0], [2.8, 1.0]), open=("left", "right"))
    s.add_inlet(normal=[1.0, 0.0], velocity=1.0, segment=[[0.0, 0.0], [0.0, 1.0]])
    s.add_outlet(normal=[1.0, 0.0], segment=[[2.0, 0.0], [2.0, 1.0]])
    return s


def test_channel_round_trips_and_counts_change() -> None:
    s = channel()
    assert sph_rs.Scene.from_toml(s.to_toml()) == s
    sim = s.build()
    n0, ids0 = sim.n_particles, sim.ids.copy()
    sim.step(300)
    ids = sim.ids
    assert len(ids) == sim.n_particles == sim.positions.shape[0] == sim.velocities.shape[0]
    assert np.all(np.diff(ids) > 0)
    assert ids.max() > ids0.max()  # particles created at the inlet took fresh ids
    assert sim.n_particles != n0 or not np.array_equal(ids, ids0)


def test_a_ramped_inlet_creates_the_mass_its_time_factor_carries_in() -> None:
    # The inlet's speed ramps from 0 to 1 m/s over 0.4 s (time_factor), then holds: by t = 0.5 s
    # the mass created is ρ H ∫ f dt = 1000 (0.2 + 0.1) = 300 kg/m, to one buffer layer
    # (ρ H dx = 100 kg/m: the buffer spawns whole lattice layers). Without the ramp it would be
    # 500 kg/m.
    s = channel()
    s.inlet[0]["time_factor"] = [[0.0, 0.0], [0.4, 1.0]]
    s.fill[0]["velocity"] = [0.0, 0.0]
    assert sph_rs.Scene.from_toml(s.to_toml()) == s
    sim = s.build()
    sim.run(until=0.5, progress=False)
    (inlet, outlet) = sim.open_boundaries
    assert inlet["name"] == "inlet[0]" and outlet["name"] == "outlet[0]"
    assert abs(inlet["mass_created"] - 300.0) <= 100.0, inlet
    assert inlet["mass_created"] == pytest.approx(10.0 * inlet["created"])  # ρ dx² = 10 kg/m each


def test_dye_enters_through_the_inlet_as_a_numpy_tracer(tmp_path) -> None:
    # `tracers` on the inlet: every particle the inlet creates carries dye 1 (the channel starts
    # at 0); with D = 0 the values stay exactly 0 or 1, and the dyed mass downstream of the inlet
    # plane is the mass the inlet created. The time series (probes) are sampled every 0.05 s while
    # frames come every 0.25 s (`sample_interval`).
    s = channel()
    s.add_tracer("dye")
    s.inlet[0]["tracers"] = {"dye": 1.0}
    s.set(output_interval=0.25, sample_interval=0.05)
    s.add_probe(position=[1.0, 0.5], name="mid")
    assert sph_rs.Scene.from_toml(s.to_toml()) == s
    sim = s.build()
    sim.run(until=0.5, out=str(tmp_path), progress=False)
    dye = sim.tracer("dye")
    assert isinstance(dye, np.ndarray) and dye.shape == (sim.n_particles,)
    fluid = sim.kinds == 0
    assert set(np.unique(dye[fluid])) <= {0.0, 1.0}
    x = sim.positions[:, 0]
    downstream = fluid & (x >= 0.0) & (dye == 1.0)
    created = sim.open_boundaries[0]["mass_created"]
    assert created > 0.0
    assert sim.masses[downstream].sum() == pytest.approx(created, rel=1e-12)
    rows = (tmp_path / "probes.csv").read_text().strip().splitlines()
    assert len(rows) - 1 == 11  # t = 0, 0.05, ..., 0.5
    assert len(sph_rs.read_output(str(tmp_path))) == 3  # t = 0, 0.25, 0.5


def test_two_fluids_enter_through_their_own_inlets() -> None:
    # Water through the lower half of the inlet plane, oil through the upper half (``fluid`` on
    # each inlet), one outlet for both: the particles each inlet creates are of its fluid (the
    # ``materials`` array: 0 water, 1 oil; masses ρ dx² = 10 and 8 kg/m), and their mass created
    # by t = 0.5 s is ρ_k U (H/2) t to one buffer layer (ρ_k (H/2) dx).
    s = sph_rs.Scene(dimension=2, dx=0.1, end_time=0.5, output_interval=0.1, h_over_dx=2.0)
    s.add_fluid("water", density=1000.0, viscosity=0.1, reference_speed=1.5)
    s.add_fluid("oil", density=800.0, viscosity=0.125)
    s.add_fill(box=([0.0, 0.0], [2.4, 0.5]), fluid="water", velocity=[1.0, 0.0], hydrostatic=False)
    s.add_fill(box=([0.0, 0.5], [2.4, 1.0]), fluid="oil", velocity=[1.0, 0.0], hydrostatic=False)
    s.add_boundary(box=([-0.8, 0.0], [2.8, 1.0]), open=("left", "right"))
    s.add_inlet(normal=[1.0, 0.0], velocity=1.0, segment=[[0.0, 0.0], [0.0, 0.5]], fluid="water")
    s.add_inlet(normal=[1.0, 0.0], velocity=1.0, segment=[[0.0, 0.5], [0.0, 1.0]], fluid="oil")
    s.add_outlet(normal=[1.0, 0.0], segment=[[2.0, 0.0], [2.0, 1.0]])
    assert sph_rs.Scene.from_toml(s.to_toml()) == s
    sim = s.build()
    ids0 = sim.ids.copy()
    sim.run(until=0.5, progress=False)
    water, oil, _ = sim.open_boundaries
    for inlet, rho in ((water, 1000.0), (oil, 800.0)):
        assert abs(inlet["mass_created"] - rho * 0.5 * 0.5) <= rho * 0.5 * 0.1, inlet
        assert inlet["mass_created"] == pytest.approx(rho * 0.01 * inlet["created"])
    f = sim.frame()
    new = np.isin(f.ids, ids0, invert=True) & (f.kinds == 0)
    assert new.sum() > 0
    assert set(np.unique(f.materials[new])) == {0, 1}
    assert np.allclose(f.masses[new], np.where(f.materials[new] == 0, 10.0, 8.0))

