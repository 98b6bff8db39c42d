"""``threads=`` on ``Simulation.run`` and ``sph_rs.study``; particle kinds as ``sph_rs.Kind``."""

from __future__ import annotations

import enum

import numpy as np
import pytest

import sph_rs
from conftest import SMALL_DAM, TANK


def test_run_threads_builds_a_pool_for_the_call(tmp_path):
    one = sph_rs.Simulation.from_toml_str(SMALL_DAM)
    two = sph_rs.Simulation.from_toml_str(SMALL_DAM)
    s1 = one.run(until=0.02, progress=False, threads=1, out=tmp_path / "one")
    s2 = two.run(until=0.02, progress=False, threads=2)
    assert s1["threads"] == 1 and s2["threads"] == 2
    assert s1["status"] == s2["status"] == "completed" and one.steps == two.steps
    # The physics does not depend on the thread count (per-particle outputs, no reductions in order).
    np.testing.assert_allclose(one.positions, two.positions, rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="threads"):
        one.run(until=0.03, progress=False, threads=0)


def test_study_threads(tmp_path):
    scene = tmp_path / "tank.toml"
    scene.write_text(TANK.replace("end_time = 1.0", "end_time = 0.02"))
    rows = sph_rs.study(scene, ["simulation.cfl=0.2,0.3"], metric="self", threads=1)
    assert [r["status"] for r in rows] == ["completed", "completed"]
    with pytest.raises(ValueError, match="threads"):
        sph_rs.study(scene, ["simulation.cfl=0.2,0.3"], metric="self", threads=0)
    with pytest.raises(ValueError, match="jobs"):
        sph_rs.study(scene, ["simulation.cfl=0.2,0.3"], metric="self", threads=1, jobs=2)


def test_kind_is_an_int_enum_and_the_old_constants_still_work(small_dam):
    assert issubclass(sph_rs.Kind, enum.IntEnum)
    assert [(k.name, int(k)) for k in sph_rs.Kind] == [("FLUID", 0), ("BOUNDARY", 1), ("WALL", 2), ("BODY", 3), ("SOLID", 4), ("SKIN", 5)]
    assert sph_rs.FLUID is sph_rs.Kind.FLUID and sph_rs.SOLID is sph_rs.Kind.SOLID
    assert sph_rs.FLUID == 0 and sph_rs.BOUNDARY == 1 and sph_rs.WALL == 2 and sph_rs.BODY == 3 and sph_rs.SOLID == 4
    kinds = small_dam.kinds
    assert (kinds == sph_rs.FLUID).sum() == small_dam.n_fluid == (kinds == sph_rs.Kind.FLUID).sum()
    assert sph_rs.Kind(kinds[-1]) is sph_rs.Kind.BOUNDARY
    assert "Kind" in sph_rs.__all__


def test_override_errors_name_the_override():
    with pytest.raises(sph_rs.SceneError) as e:
        sph_rs.Simulation.from_toml_str(SMALL_DAM, overrides={"simulation.dx": 0.0})
    assert e.value.file.startswith("--set simulation.dx=") and e.value.line is None and e.value.key == "simulation.dx"
    with pytest.raises(sph_rs.SceneError) as e:
        sph_rs.Simulation.from_toml_str(SMALL_DAM, overrides=["no_such_section.key=1"])
    assert str(e.value).startswith("--set no_such_section.key=1: ")
