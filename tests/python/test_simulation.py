"""Stepping, particle arrays, setting state, diagnostics, instability and Ctrl-C."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import sph_rs
from conftest import SMALL_DAM, TANK


def test_step_advances_time(small_dam):
    assert small_dam.time == 0.0 and small_dam.steps == 0
    dt = small_dam.dt
    assert dt > 0
    small_dam.step()
    assert small_dam.steps == 1
    assert small_dam.time == pytest.approx(dt)
    small_dam.step(10)
    assert small_dam.steps == 11
    assert small_dam.time > dt
    small_dam.step(0)
    assert small_dam.steps == 11


def test_arrays_shapes_dtypes(small_dam):
    sim = small_dam
    n, d = sim.n_particles, sim.dimension
    assert d == 2 and sim.n_fluid == 50 and n > 50
    expect = {
        "positions": ((n, d), np.float64),
        "velocities": ((n, d), np.float64),
        "densities": ((n,), np.float64),
        "pressures": ((n,), np.float64),
        "masses": ((n,), np.float64),
        "ids": ((n,), np.uint64),
        "kinds": ((n,), np.uint8),
        "materials": ((n,), np.uint16),
    }
    for name, (shape, dtype) in expect.items():
        a = getattr(sim, name)
        assert a.shape == shape, name
        assert a.dtype == dtype, name
        assert not a.flags.writeable, name
    np.testing.assert_array_equal(sim.ids, np.arange(n))
    assert set(np.unique(sim.kinds)) == {sph_rs.FLUID, sph_rs.BOUNDARY}
    with pytest.raises(ValueError):
        sim.positions[0, 0] = 1.0
    f = sim.frame()
    assert f.positions is sim.positions and f.time == sim.time and len(f) == n


def test_arrays_cached_per_step_and_change(small_dam):
    sim = small_dam
    p0 = sim.positions
    assert sim.positions is p0  # no new copy per access
    fluid = sim.kinds == sph_rs.FLUID
    sim.step(20)
    p1 = sim.positions
    assert p1 is not p0
    assert not np.array_equal(p1[fluid], p0[fluid])
    np.testing.assert_array_equal(p1[~fluid], p0[~fluid])  # boundary particles stay put
    assert np.abs(sim.velocities[fluid]).max() > 0
    # The old array is a snapshot and stays valid.
    assert p0.shape == p1.shape and np.isfinite(p0).all()


def test_mass_conserved(small_dam):
    sim = small_dam
    m0 = sim.masses.sum()
    d0 = sim.diagnostics()
    sim.run(until=0.05, progress=False)
    assert sim.masses.sum() == m0
    d1 = sim.diagnostics()
    assert d1["n_fluid"] == d0["n_fluid"] == 50
    assert d1["time"] == pytest.approx(0.05)
    assert d1["kinetic"] > d0["kinetic"]


def test_set_state(small_dam):
    sim = small_dam
    fluid = sim.kinds == sph_rs.FLUID
    v = sim.velocities.copy()
    v[fluid, 0] = 0.5
    sim.velocities = v
    np.testing.assert_array_equal(sim.velocities, v)
    p = sim.positions.copy()
    p[fluid, 1] += 0.001
    sim.positions = p.tolist()  # any float64-convertible array-like
    np.testing.assert_array_equal(sim.positions, p)
    sim.step()
    assert sim.positions[fluid, 0].mean() > p[fluid, 0].mean()


def test_set_bad_arrays_raise(small_dam):
    sim = small_dam
    n = sim.n_particles
    good = sim.positions.copy()
    cases = {
        "shape": (np.zeros((n, 3)), "must have shape"),
        "rows": (np.zeros((n - 1, 2)), "must have shape"),
        "flat": (good.ravel(), "must have shape"),
        "text": ("abc", "convertible to float64"),
    }
    for what, (value, msg) in cases.items():
        with pytest.raises(ValueError, match=msg):
            sim.positions = value
    nan = good.copy()
    nan[3, 1] = np.nan
    with pytest.raises(ValueError, match="row 3 is not finite"):
        sim.positions = nan
    inf = sim.velocities.copy()
    inf[0, 0] = np.inf
    with pytest.raises(ValueError, match="not finite"):
        sim.velocities = inf
    wall = int(np.flatnonzero(sim.kinds != sph_rs.FLUID)[0])
    moved = good.copy()
    moved[wall, 0] += 0.01
    with pytest.raises(ValueError, match="not a fluid particle"):
        sim.positions = moved
    with pytest.raises(AttributeError):
        sim.masses = np.ones(n)
    # Nothing was changed by the failed assignments.
    np.testing.assert_array_equal(sim.positions, good)


def test_diagnostics_columns(small_dam, tmp_path):
    sim = small_dam
    sim.write_frame(tmp_path)
    header = (tmp_path / "diagnostics.csv").read_text().splitlines()[0].split(",")
    d = sim.diagnostics()
    assert list(d) == header
    assert d["step"] == 0 and d["n_fluid"] == 50
    assert d["total"] == pytest.approx(d["kinetic"] + d["potential"] + d["internal"])


def test_probes(small_dam):
    s = small_dam.sample_probes()
    assert list(s) == ["floor"]
    assert s["floor"]["density"] > 0 and len(s["floor"]["velocity"]) == 2


def test_copy_is_independent(small_dam):
    c = small_dam.copy()
    c.step(3)
    assert small_dam.steps == 0 and c.steps == 3


def test_unstable_raises(tmp_path):
    # c0 = 1 m/s in a 0.2 m deep tank: the density error guard (10 %) stops the run.
    sim = sph_rs.Simulation.from_toml_str(TANK, overrides={"fluid[0].sound_speed": 1.0, "simulation.end_time": 0.3})
    with pytest.raises(sph_rs.InstabilityError) as info:
        sim.run(progress=False, out=tmp_path)
    e = info.value
    assert e.quantity == "density_error"
    assert 0 <= e.time <= 0.3 and e.step >= 1 and 0 <= e.particle < sim.n_particles
    assert str(e).startswith(f"unstable at step {e.step}")
    assert "max_density_error" in str(e)
    import json

    summary = json.loads((tmp_path / "run.json").read_text())
    assert summary["status"] == "unstable" and summary["message"] == str(e)
    assert isinstance(e, sph_rs.SphError)
    # The simulation is still there to inspect.
    assert sim.steps == e.step and np.isfinite(sim.densities).all()
    # step() raises the same way.
    again = sph_rs.Simulation.from_toml_str(TANK, overrides={"fluid[0].sound_speed": 1.0})
    with pytest.raises(sph_rs.InstabilityError, match="density_error"):
        again.step(10_000)


CHILD = textwrap.dedent(
    """
    import signal, sys, sph_rs
    import tqdm.auto  # imported here, so the interrupt below lands in the stepping, not the import
    # Ctrl-C as in an interactive session: a test run started in the background (`cmd &`, nohup)
    # hands its children SIGINT ignored, and Python then installs no KeyboardInterrupt handler.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    # α = 0.02: the bare tank (no dissipation at all) grows an instability and stops the run
    # (density error 10%) at t = 8.1 s, which a slow machine reached before the interrupt.
    overrides = {"simulation.end_time": 1000.0, "simulation.artificial_viscosity": 0.02}
    sim = sph_rs.Simulation.from_toml(sys.argv[1], overrides=overrides)
    try:
        print("started", flush=True)
        sim.run(progress=True, out=sys.argv[2])
        print("FINISHED")
    except KeyboardInterrupt:
        t, n = sim.time, sim.steps
        assert 0 < t < 1000.0 and n > 0
        sim.step()
        assert sim.steps == n + 1 and sim.time > t
        sim.run(until=t + 0.01, progress=False, out=sys.argv[2])
        print("OK", n, flush=True)
    """
)


def test_ctrl_c_leaves_simulation_usable(tmp_path):
    scene = tmp_path / "scene.toml"
    scene.write_text(TANK)
    out_dir = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(scene), str(out_dir)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout
    assert proc.stdout.readline().strip() == "started"
    time.sleep(1.0)
    os.kill(proc.pid, signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise
    assert proc.returncode == 0, err
    assert out.startswith("OK"), (out, err)
    assert "KeyboardInterrupt" not in err and "Traceback" not in err, err
    reader = sph_rs.read_output(out_dir)
    assert len(reader) >= 2
    import json

    assert json.loads((out_dir / "run.json").read_text())["status"] == "completed"


def test_stepping_releases_the_gil():
    import threading

    sim = sph_rs.Simulation.from_toml_str(TANK, overrides={"simulation.end_time": 100.0})
    done = threading.Event()
    result = {}

    def work():
        sim.step(5000)  # one call of about 0.5 s
        result["steps"] = sim.steps
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    gaps, last = [], time.perf_counter()
    while not done.is_set():
        time.sleep(0.002)
        now = time.perf_counter()
        gaps.append(now - last)
        last = now
    worker.join()
    # Holding the GIL while stepping would stall this thread for the whole call.
    assert result["steps"] == 5000 and len(gaps) > 20
    assert max(gaps) < 0.3, max(gaps)
