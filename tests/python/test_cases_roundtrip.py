"""Every scene in cases/ loads into ``sph_rs.Scene``, saves to TOML text, and that text builds the
same simulation as the file: same particle counts and the same state after the first steps."""

from __future__ import annotations

import numpy as np
import pytest

import sph_rs
from conftest import REPO

CASES = sorted((REPO / "cases").glob("*.toml"))
# Coarser than the cases' own resolution where they are large, to keep the test fast.
COARSE = {"buoyant_cylinder_2d": {"simulation.dx": 0.02}, "dam_break_3d": {"simulation.dx": 0.03}, "cad_tank_3d": {"simulation.dx": 0.03}}
ARRAYS = ("positions", "velocities", "densities", "pressures", "masses", "ids", "kinds", "materials")


def test_every_case_is_covered():
    assert len(CASES) >= 8 and any(p.stem == "floating_box_2d" for p in CASES)


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_case_round_trips_through_scene(path, tmp_path):
    scene = sph_rs.Scene.load(path)
    text = scene.to_toml()
    again = sph_rs.Scene.from_toml(text)
    assert again == scene, "the saved text loads back to the same scene"
    assert scene.save(tmp_path / path.name).read_text() == text
    overrides = COARSE.get(path.stem, {})
    original = sph_rs.Simulation.from_toml(path, overrides=overrides)
    rebuilt = sph_rs.Simulation.from_toml_str(text, file=str(path), overrides=overrides)
    assert rebuilt.n_particles == original.n_particles > 0
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(rebuilt, name), getattr(original, name), err_msg=f"t = 0: {name}")
    original.step(2)
    rebuilt.step(2)
    assert rebuilt.time == original.time > 0
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(rebuilt, name), getattr(original, name), err_msg=f"after 2 steps: {name}")
    assert len(rebuilt.bodies) == len(original.bodies) == len(scene.body)


def test_add_body_builds_like_the_toml_table():
    s = sph_rs.Scene.load(REPO / "cases" / "floating_box_2d.toml")
    body = s.body.pop()
    s.add_body(body.pop("name"), box=([0.4, 0.4], [0.8, 0.6]), **{k: v for k, v in body.items() if k != "box"})
    assert s == sph_rs.Scene.load(REPO / "cases" / "floating_box_2d.toml")
