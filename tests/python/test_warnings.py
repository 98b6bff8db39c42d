"""Density error above 1% (the weak-compressibility target) is reported as a warning: in the run
summary and run.json ("warnings", "max_density_error"), as a RuntimeWarning from Python's run(),
and as "WARNING: ..." on the CLI's stderr. A well-resolved sound speed gives none."""

from __future__ import annotations

import json
import subprocess
import warnings

import pytest

import sph_rs
from conftest import SMALL_DAM, TANK, cli

# c0 = 10 m/s for a 0.2 m column (speeds up to ~2 m/s, Mach 0.2): measured 3.7% density error.
LOW_C0 = SMALL_DAM.replace("sound_speed = 20.0", "sound_speed = 10.0")
# c0 = 200 m/s for still water 0.2 m deep: density error ~0.01% (7 g H / c0²).
HIGH_C0 = TANK.replace("sound_speed = 20.0", "sound_speed = 200.0").replace("end_time = 1.0", "end_time = 0.05")


def test_low_sound_speed_warns(tmp_path):
    sim = sph_rs.Simulation.from_toml_str(LOW_C0)
    with pytest.warns(RuntimeWarning, match="density error .* exceeds 1%"):
        s = sim.run(progress=False, out=tmp_path / "o")
    assert s["max_density_error"] > 0.01
    assert len(s["warnings"]) == 1 and "sound_speed" in s["warnings"][0]
    assert json.loads((tmp_path / "o" / "run.json").read_text())["warnings"] == s["warnings"]


def test_resolved_sound_speed_does_not_warn():
    sim = sph_rs.Simulation.from_toml_str(HIGH_C0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        s = sim.run(progress=False)
    assert s["max_density_error"] < 0.01 and s["warnings"] == []


SPH = cli()


@pytest.mark.skipif(SPH is None, reason="no sph CLI (set SPH_CLI or build target/release/sph)")
def test_cli_prints_the_warning_to_stderr(tmp_path):
    for text, expect in [(LOW_C0, True), (HIGH_C0, False)]:
        scene = tmp_path / "s.toml"
        scene.write_text(text)
        r = subprocess.run([SPH, "run", str(scene), "--out", str(tmp_path / "o"), "--quiet"], capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        assert ("WARNING: density error" in r.stderr) == expect, r.stderr
