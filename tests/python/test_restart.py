"""Checkpoint and restart from Python (issue 18): `run(out=...)` checkpoints when it stops;
`Simulation.resume(out)` continues from `out/checkpoint.h5` and its frames, arrays and CSV rows
equal those of a run that never stopped, bit for bit; a checkpoint of another scene is refused."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

import sph_rs
from conftest import SMALL_DAM

# 0.025 doubles exactly to 0.05: a run stopped there lands on the same time as the full run's frame.
SCENE = SMALL_DAM.replace("output_interval = 0.02", "output_interval = 0.025")
ARRAYS = ("positions", "velocities", "densities", "pressures", "masses", "ids", "kinds", "materials")


def frames(path):
    with h5py.File(path / "particles.h5") as f:
        return {
            name: ({k: g[k][()] for k in g}, dict(g.attrs))
            for name, g in sorted(f["frames"].items())
        }


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_resume_equals_an_uninterrupted_run(tmp_path):
    full, part = tmp_path / "full", tmp_path / "part"
    a = sph_rs.Simulation.from_toml_str(SCENE)
    a.run(out=full, progress=False)
    b = sph_rs.Simulation.from_toml_str(SCENE)
    b.run(until=0.05, out=part, progress=False)
    b.close_output()
    assert (part / "checkpoint.h5").is_file()
    with h5py.File(part / "checkpoint.h5") as f:
        assert f.attrs["status"] == "completed" and f.attrs["format_version"] == 1
        assert f.attrs["time"] == b.time
        assert "position" in f["particles"] and "kappa" not in f.get("scheme", {})
    c = sph_rs.Simulation.resume(part)
    assert c.time == b.time and c.steps == b.steps
    c.run(out=part, progress=False)
    assert c.steps == a.steps
    for name in ARRAYS:
        assert np.array_equal(getattr(c, name), getattr(a, name)), name
    a.close_output()
    c.close_output()
    fa, fc = frames(full), frames(part)
    assert fa.keys() == fc.keys() and len(fa) == 5
    for name in fa:
        assert fa[name][1] == fc[name][1], name
        for k, v in fa[name][0].items():
            assert np.array_equal(v, fc[name][0][k]), f"{name}/{k}"
    for f in ("diagnostics.csv", "probes.csv", "particles.xdmf"):
        assert (full / f).read_bytes() == (part / f).read_bytes(), f


def test_resume_refuses_another_scene(tmp_path):
    a = sph_rs.Simulation.from_toml_str(SCENE)
    a.run(until=0.02, out=tmp_path, progress=False)
    a.close_output()
    before = (tmp_path / "diagnostics.csv").read_bytes()
    with pytest.raises(sph_rs.SceneError, match="checkpoint.h5.*another scene"):
        sph_rs.Simulation.resume(tmp_path, overrides={"fluid[0].density": 1001.0})
    assert (tmp_path / "diagnostics.csv").read_bytes() == before
    with pytest.raises(sph_rs.SceneError, match="no checkpoint"):
        sph_rs.Simulation.resume(tmp_path / "nothing")
