"""Scenes: TOML, overrides and the Python builder build the same particles; bad scenes raise SceneError."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

import sph_rs
from conftest import REPO, SMALL_DAM, small_dam_scene

ARRAYS = ("positions", "velocities", "densities", "pressures", "masses", "ids", "kinds", "materials")


def assert_same_particles(a: sph_rs.Simulation, b: sph_rs.Simulation) -> None:
    assert a.n_particles == b.n_particles
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_builder_matches_toml():
    from_toml = sph_rs.Simulation.from_toml_str(SMALL_DAM)
    from_builder = sph_rs.Simulation.from_scene(small_dam_scene())
    assert_same_particles(from_toml, from_builder)
    assert from_builder.probe_names == ["floor"]
    # And the same after a few steps.
    from_toml.step(5)
    from_builder.step(5)
    assert_same_particles(from_toml, from_builder)


def test_builder_toml_roundtrip(tmp_path):
    scene = small_dam_scene()
    text = scene.to_toml()
    assert tomllib.loads(text) == scene.to_dict() == tomllib.loads(SMALL_DAM)
    assert sph_rs.Scene.from_toml(SMALL_DAM) == scene
    path = scene.save(tmp_path / "sub" / "scene.toml")
    assert sph_rs.Scene.load(path) == scene
    assert_same_particles(sph_rs.Simulation.from_toml(path), scene.build())


def test_builder_accepts_numpy_and_dicts():
    s = sph_rs.Scene(dimension=2, dx=np.float64(0.02), end_time=0.1, gravity=np.array([0.0, -9.81]))
    s.add_fluid("water", density=1000.0, sound_speed=20.0)
    s.add_fill(box={"min": np.zeros(2), "max": np.array([0.1, 0.2])})
    s.add_boundary(box=([0, 0], [0.4, 0.4]), open=("top",))
    sim = s.build()
    assert sim.n_fluid == 50
    assert s.to_dict()["simulation"]["gravity"] == [0.0, -9.81]


def test_builder_circle_and_inline_tables():
    s = sph_rs.Scene(dimension=2, dx=0.02, end_time=0.1, density_diffusion={"model": "fourtakas2019", "delta": 0.1})
    s.add_fluid("oil", density=900.0, sound_speed=10.0)
    s.add_fill(circle=([0.2, 0.2], 0.1), velocity=["-y", "x"])
    sim = s.build()
    assert sim.n_fluid > 0
    r = np.linalg.norm(sim.positions - 0.2, axis=1)
    assert r.max() <= 0.1 + 1e-12
    np.testing.assert_allclose(sim.velocities[:, 0], -sim.positions[:, 1], atol=1e-12)


def test_overrides_dict_and_list():
    a = sph_rs.Simulation.from_toml_str(SMALL_DAM, overrides={"simulation.end_time": 0.5, "fluid[0].density": 900.0})
    b = sph_rs.Simulation.from_toml_str(SMALL_DAM, overrides=["simulation.end_time=0.5", "fluid[0].density=900"])
    assert a.end_time == b.end_time == 0.5
    assert_same_particles(a, b)
    base = sph_rs.Simulation.from_toml_str(SMALL_DAM)
    np.testing.assert_allclose(a.masses[a.kinds == sph_rs.FLUID], 0.9 * base.masses[base.kinds == sph_rs.FLUID], rtol=1e-12)
    c = sph_rs.Simulation.from_toml(REPO / "cases" / "dam_break_2d.toml", overrides={"simulation.kernel": "cubic_spline"})
    assert 'kernel = "cubic_spline"' in c.scene_toml


def test_bad_value_names_key_and_line():
    bad = SMALL_DAM.replace("density = 1000.0", 'density = "heavy"')
    with pytest.raises(sph_rs.SceneError) as info:
        sph_rs.Simulation.from_toml_str(bad, file="bad.toml")
    e = info.value
    assert e.key == "fluid[0].density"
    assert e.line == 10
    assert e.file == "bad.toml"
    assert str(e).startswith("bad.toml:10: fluid[0].density: ")
    assert isinstance(e, sph_rs.SphError)


def test_unknown_key_in_file(tmp_path):
    path = tmp_path / "typo.toml"
    path.write_text(SMALL_DAM.replace("end_time = 0.1", "end_time = 0.1\nend_tme = 3"))
    with pytest.raises(sph_rs.SceneError) as info:
        sph_rs.Simulation.from_toml(path)
    e = info.value
    assert e.key == "simulation.end_tme" and e.line == 5 and e.file == str(path)
    assert "unknown field" in e.message


def test_builder_error_and_bad_overrides():
    s = small_dam_scene().set(cfl=-1.0)
    with pytest.raises(sph_rs.SceneError) as info:
        s.build()
    assert info.value.key == "simulation.cfl"
    with pytest.raises(sph_rs.SceneError) as info:
        sph_rs.Simulation.from_toml_str(SMALL_DAM, overrides={"fill[3].box": 1})
    assert info.value.key == "fill[3].box"
    with pytest.raises(ValueError):
        sph_rs.Simulation.from_toml_str(SMALL_DAM, overrides=["simulation.end_time"])
    with pytest.raises(TypeError):
        sph_rs.Simulation.from_toml_str(SMALL_DAM, overrides="simulation.end_time=1")
    with pytest.raises(sph_rs.SceneError) as info:
        sph_rs.Simulation.from_toml(REPO / "cases" / "does_not_exist.toml")
    assert "cannot read" in str(info.value)


def test_pipeline_and_gauges_are_exposed() -> None:
    sim = sph_rs.Simulation.from_toml(str(REPO / "cases" / "still_tank_2d.toml"), overrides={"simulation.dx": 0.05})
    lines = sim.pipeline()
    assert lines[0] == "scheme: wcsph"
    assert any("water ← boundary[0]" in l for l in lines)
    g = sim.sample_gauges()
    assert set(g) == {"right_wall", "floor", "mid"}
    assert g["right_wall"][0] > 0 and g["floor"][1] < 0
    assert abs(g["mid"][0] - 0.5) < 0.05
