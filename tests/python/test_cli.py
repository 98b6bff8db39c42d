"""Parity with the `sph` CLI: a scene made in Python runs there unchanged, the CLI's output reads
back in Python, and error messages match. Skipped when no CLI is found (set $SPH_CLI)."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import sph_rs
from conftest import TANK, cli, small_dam_scene

SPH = cli()
pytestmark = pytest.mark.skipif(SPH is None, reason="no sph CLI (set SPH_CLI or build target/release/sph)")


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    assert SPH is not None
    return subprocess.run([SPH, *args], capture_output=True, text=True, timeout=120)


def test_python_scene_runs_in_cli(tmp_path):
    scene = small_dam_scene().set(end_time=0.04)
    path = scene.save(tmp_path / "scene.toml")
    r = run_cli("run", str(path), "--out", str(tmp_path / "cli"), "--quiet")
    assert r.returncode == 0, r.stderr
    from_cli = sph_rs.read_output(tmp_path / "cli")
    sim = sph_rs.Simulation.from_scene(scene)
    sim.run(out=tmp_path / "py", progress=False)
    from_py = sph_rs.read_output(tmp_path / "py")
    assert len(from_cli) == len(from_py) == 3
    for a, b in zip(from_cli, from_py):
        assert a.time == b.time and a.step == b.step
        np.testing.assert_array_equal(a.ids, b.ids)
        np.testing.assert_allclose(a.positions, b.positions, rtol=0, atol=1e-9)
        np.testing.assert_allclose(a.densities, b.densities, rtol=1e-9)
    cli_run = json.loads((tmp_path / "cli" / "run.json").read_text())
    py_run = json.loads((tmp_path / "py" / "run.json").read_text())
    assert set(cli_run) == set(py_run)
    assert cli_run["steps"] == py_run["steps"] and cli_run["frames"] == py_run["frames"]
    assert (tmp_path / "cli" / "diagnostics.csv").read_text().splitlines()[0] == (
        tmp_path / "py" / "diagnostics.csv"
    ).read_text().splitlines()[0]


def test_same_error_messages(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(TANK.replace("density = 1000.0", 'density = "heavy"'))
    r = run_cli("run", str(bad), "--out", str(tmp_path / "o"), "--quiet")
    assert r.returncode == 2
    with pytest.raises(sph_rs.SceneError) as info:
        sph_rs.Simulation.from_toml(bad)
    assert f"error: {info.value}" in r.stderr

    unstable = tmp_path / "unstable.toml"
    unstable.write_text(TANK.replace("sound_speed = 20.0", "sound_speed = 1.0"))
    r = run_cli("run", str(unstable), "--out", str(tmp_path / "u"), "--quiet")
    assert r.returncode == 3
    with pytest.raises(sph_rs.InstabilityError) as info2:
        sph_rs.Simulation.from_toml(unstable).run(progress=False)
    assert f"error: {info2.value}" in r.stderr
