"""Linked bodies from Python: sim.joints and joints.csv for the compound pendulum (bodies in air)."""

from __future__ import annotations

import csv
from pathlib import Path

import sph_rs

ROOT = Path(__file__).resolve().parents[2]


def test_pendulum_joints_and_csv(tmp_path):
    sim = sph_rs.Simulation.from_toml(ROOT / "cases" / "compound_pendulum_2d.toml", overrides={"simulation.end_time": 0.1})
    sim.run(out=tmp_path, progress=False)
    joints = [j for j in sim.joints if j["kind"] == "joint"]
    assert [j["name"] for j in joints] == ["pivot", "knee"]
    assert joints[0]["angle"] > 0.05 and joints[0]["residual"] < 1e-12
    assert len(joints[0]["force"]) == 2
    rows = list(csv.DictReader(open(tmp_path / "joints.csv")))
    assert rows[0].keys() >= {"time", "joint", "angle", "angular_velocity", "fx", "fy", "torque", "power"}
    assert {r["joint"] for r in rows} == {"pivot", "knee"}
    assert not (tmp_path / "springs.csv").exists()
