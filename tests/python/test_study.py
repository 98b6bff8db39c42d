"""sph_rs.study: the `sph study` machinery from Python returns one row per combination and writes
the same three files; a bad --vary raises ValueError before any run."""

import pytest

import sph_rs

TANK = """[simulation]
dimension = 2
dx = 0.02
end_time = 0.02
gravity = [0.0, -9.81]

[[fluid]]
name = "water"
density = 1000.0

[[fill]]
box = { min = [0.0, 0.0], max = [0.2, 0.2] }

[[boundary]]
box = { min = [0.0, 0.0], max = [0.4, 0.4] }
open = ["top"]
"""


def test_study_rows_and_files(tmp_path):
    scene = tmp_path / "tank.toml"
    scene.write_text(TANK)
    rows = sph_rs.study(scene, ["simulation.dx=0.04,0.02"], metric="self", out=tmp_path / "s")
    assert len(rows) == 2
    assert rows[0]["settings"] == {"simulation.dx": "0.04"}
    assert rows[0]["particles"] < rows[1]["particles"]
    assert all(r["status"] == "completed" and r["steps"] > 0 for r in rows)
    assert rows[1]["error"] == 0.0 and rows[0]["error"] > 0.0  # the finest run is the reference
    for f in ["study.csv", "study.md", "study.png"]:
        assert (tmp_path / "s" / f).exists()


def test_bad_vary_raises(tmp_path):
    scene = tmp_path / "tank.toml"
    scene.write_text(TANK)
    for vary in ["simulation.dx", "simulation.speed=1,2", "simulation.dx=0.04,,0.02"]:
        with pytest.raises(ValueError):
            sph_rs.study(scene, [vary])
