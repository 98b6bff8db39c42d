"""Output written from Python (the CLI's format) is read back by read_output and matches memory."""

from __future__ import annotations

import json

import numpy as np
import pytest

import sph_rs
from conftest import SMALL_DAM

ARRAYS = ("positions", "velocities", "densities", "pressures", "masses", "ids", "kinds", "materials")


def test_run_writes_cli_output(small_dam, tmp_path):
    summary = small_dam.run(out=tmp_path, progress=False)
    for name in ("particles.h5", "particles.xdmf", "diagnostics.csv", "probes.csv", "run.json"):
        assert (tmp_path / name).is_file(), name
    assert summary["status"] == "completed"
    assert summary["time"] == pytest.approx(0.1)
    assert summary["steps"] == small_dam.steps > 0
    assert summary["particle_steps_per_second"] > 0
    assert summary["frames"] == 6  # t = 0, 0.02, ..., 0.1
    on_disk = json.loads((tmp_path / "run.json").read_text())
    assert on_disk == summary
    out = sph_rs.read_output(tmp_path)
    assert len(out) == 6 and out.dimension == 2
    np.testing.assert_allclose([f.time for f in out], np.arange(6) * 0.02, atol=1e-12)
    last = out[-1]
    assert last.time == small_dam.time and last.step == small_dam.steps
    for name in ARRAYS:
        a, b = getattr(last, name), getattr(small_dam, name)
        assert a.dtype == b.dtype, name
        np.testing.assert_array_equal(a, b, err_msg=name)
    diag = (tmp_path / "diagnostics.csv").read_text().splitlines()
    assert len(diag) == 1 + 6
    assert diag[-1].split(",")[0] == str(small_dam.steps)
    # The scene as run is stored and rebuilds the same initial state.
    first = out[0]
    again = sph_rs.Simulation.from_toml_str(out.scene)
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(first, name), getattr(again, name), err_msg=name)


def test_write_frame_appends(small_dam, tmp_path):
    sim = small_dam
    assert sim.write_frame(tmp_path) == 0
    snap0 = sim.positions
    sim.step(7)
    assert sim.write_frame(tmp_path) == 1
    snap1 = sim.positions
    # A run into the same directory appends at the output times.
    sim.run(until=0.04, out=tmp_path, progress=False)
    out = sph_rs.read_output(tmp_path)
    assert len(out) == 4  # t = 0, after 7 steps, 0.02, 0.04
    np.testing.assert_array_equal(out[0].positions, snap0)
    np.testing.assert_array_equal(out[1].positions, snap1)
    assert out[1].step == 7
    np.testing.assert_array_equal(out[3].positions, sim.positions)
    assert [f.step for f in out] == sorted(f.step for f in out)
    assert str(tmp_path.resolve()) in [str(p) for p in sim.outputs]
    assert sim.close_output(tmp_path) == 1 and sim.outputs == []
    # A new write after closing starts the directory afresh (readers must let go of the file).
    out.close()
    with pytest.raises(ValueError, match="closed"):
        out[0]
    sim.write_frame(tmp_path)
    assert len(sph_rs.read_output(tmp_path)) == 1


def test_reader_indexing_and_errors(small_dam, tmp_path):
    small_dam.run(until=0.04, out=tmp_path, progress=False)
    out = sph_rs.read_output(tmp_path)
    assert len(out) == 3 and out.names == ["000000", "000001", "000002"]
    assert out[-1].time == out[2].time == out.frame(2).time
    assert not out[0].positions.flags.writeable
    with pytest.raises(IndexError):
        out[3]
    with pytest.raises(IndexError):
        out[-4]
    assert len(list(out)) == 3
    with sph_rs.read_output(tmp_path) as again:
        assert again[0].step == 0
    with pytest.raises(sph_rs.OutputError, match="does not exist"):
        sph_rs.read_output(tmp_path / "nothing")


def test_output_not_writable(small_dam, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    with pytest.raises(sph_rs.OutputError):
        small_dam.write_frame(blocker / "out")
    with pytest.raises(sph_rs.OutputError):
        small_dam.run(out=blocker / "out", progress=False)
    assert small_dam.steps == 0
