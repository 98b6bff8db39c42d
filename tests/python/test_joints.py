"""Linked bodies from Python: sim.joints and joints.csv for the compound pendulum (bodies in air)."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

import sph_rs

ROOT = Path(__file__).resolve().parents[2]


def test_pendulum_joints_and_csv(tmp_path):
    sim = sph_rs.Simulation.from_toml(ROOT / "cases" / "compound_pendulum_2d.toml", overrides={"simulation.end_time": 0.1})
    sim.run(out=tmp_path, progress=False)
    joints = [j for j in sim.joints if j["kind"] == "joint"]
    assert [j["name"] for j in joints] == ["pivot", "knee"]
    assert joints[0]["angle"] > 0.05 and joints[0]["residual"] < 1e-12
    assert len(joints[0]["force"]) == 2
    assert joints[0]["damper_power"] == 0.0 and joints[0]["damper_torque"] == 0.0  # no damper on the pivot
    rows = list(csv.DictReader(open(tmp_path / "joints.csv")))
    assert rows[0].keys() >= {"time", "joint", "angle", "angular_velocity", "fx", "fy", "torque", "power", "damper_torque", "damper_power"}
    assert {r["joint"] for r in rows} == {"pivot", "knee"}
    assert not (tmp_path / "springs.csv").exists()


def test_scene_builder_makes_a_spring_pendulum():
    # A 1 kg (per metre) disc on a vertical spring to the world, in air: the first frame reports
    # the spring at its rest length; the scene round-trips through TOML.
    s = sph_rs.Scene(dimension=2, dx=0.02, end_time=0.05, dt=1e-3, gravity=[0.0, -9.81])
    s.add_body("bob", circle=([0.0, -0.5], 0.05), mass=1.0)
    s.add_spring("line", ["bob"], [[0.0, -0.5], [0.0, 0.0]], stiffness=100.0, damping=0.5)
    assert sph_rs.Scene.from_toml(s.to_toml()) == s
    sim = s.build()
    (spring,) = sim.joints
    assert spring["kind"] == "spring" and spring["name"] == "line"
    assert abs(spring["length"] - 0.5) < 1e-12 and abs(spring["extension"]) < 1e-12
    sim.run(progress=False)
    (spring,) = sim.joints
    assert spring["extension"] > 0.0 and spring["tension"] > 0.0  # the bob fell: the spring stretched and pulls


def test_damped_knee_reports_its_absorbed_power():
    # The compound pendulum with a rotational damper on the knee: sim.joints reports the damper's
    # torque and its absorbed power c Δω̄² (≥ 0, > 0 while the knee bends).
    sim = sph_rs.Simulation.from_toml(
        ROOT / "cases" / "compound_pendulum_2d.toml", overrides={"simulation.end_time": 0.1, "joint[1].damping": 0.5}
    )
    sim.run(progress=False)
    knee = [j for j in sim.joints if j["name"] == "knee"][0]
    assert knee["damper_power"] > 0.0
    assert abs(knee["damper_power"] - 0.5 * knee["angular_velocity"] ** 2) < 0.5 * abs(knee["damper_power"]) + 1e-12


def test_skin_from_the_builder_and_its_state():
    # Two hinged bars in air with a skin over the 0.04 m gap between them (4 skin particles at
    # dx = 0.02): sim.skin reports it, its particles are Kind.SKIN, bars + skin keep the bars' mass,
    # and the scene round-trips through TOML.
    s = sph_rs.Scene(dimension=2, dx=0.02, end_time=0.05, dt=1e-3, gravity=[0.0, 0.0])
    s.add_body("a", box=([0.0, 0.0], [0.4, 0.04]), mass=1.0)
    s.add_body("b", box=([0.44, 0.0], [0.84, 0.04]), mass=1.0, angular_velocity=2.0)
    s.joint.append({"name": "knee", "type": "hinge", "bodies": ["a", "b"], "anchor": [0.42, 0.02]})
    s.add_skin(["a", "b"], stiffness=200.0, density=500.0)
    assert sph_rs.Scene.from_toml(s.to_toml()) == s
    sim = s.build()
    skin = sim.skin
    assert skin["particles"] == 4 and skin["stiffness"] == 200.0
    assert abs(skin["mass"] - 0.8) < 1e-12
    assert abs(sum(b["mass"] for b in sim.bodies) + skin["mass"] - 2.0) < 1e-12
    assert (sim.kinds == sph_rs.Kind.SKIN).sum() == 4
    sim.run(progress=False)
    assert sim.skin["elastic_energy"] > 0.0 and sim.skin["max_stretch"] > 0.0  # the knee bent the skin
    bad = sph_rs.Scene.from_toml(s.to_toml())
    bad.skin[0]["bodies"] = ["a", "fin"]
    with pytest.raises(sph_rs.SceneError) as info:
        bad.build()
    assert "skin[0].bodies" in str(info.value) and "fin" in str(info.value)


def test_step_by_backwards_retraces_a_hinged_pair_with_a_skin():
    # In air, without projection, the knee's bending stepped 200 × dt forward then 200 × −dt
    # returns the bars and the skin to their start to round-off.
    s = sph_rs.Scene(dimension=2, dx=0.02, end_time=1.0, dt=1e-3, gravity=[0.0, -9.81], joint_projection=False)
    s.add_body("a", box=([0.0, 0.0], [0.4, 0.04]), mass=1.0)
    s.add_body("b", box=([0.44, 0.0], [0.84, 0.04]), mass=1.0, angular_velocity=2.0)
    s.joint.append({"name": "knee", "type": "hinge", "bodies": ["a", "b"], "anchor": [0.42, 0.02]})
    s.add_skin(["a", "b"], stiffness=200.0)
    sim = s.build()
    x0 = sim.positions.copy()
    sim.step_by(1e-3, 200)
    moved = abs(sim.positions - x0).max()
    sim.step_by(-1e-3, 200)
    assert moved > 0.05 and abs(sim.positions - x0).max() < 1e-12 and abs(sim.time) < 1e-12
    with pytest.raises(ValueError):
        sim.step_by(0.0)


def test_three_d_hinge_from_the_builder():
    # A bar hanging from a 3D hinge about x, started swinging at 1 rad/s: sim.joints gives the
    # force and torque as 3-vectors, the torque about the axis (0 for a free hinge) and the axis;
    # joints.csv has the 3D columns; a 3D hinge without an axis is refused by key.
    s = sph_rs.Scene(dimension=3, dx=0.02, end_time=0.2, dt=1e-3, gravity=[0.0, 0.0, -9.81])
    s.add_body("bar", box=([-0.02, -0.02, -0.5], [0.02, 0.02, 0.0]), mass=1.0, angular_velocity=[1.0, 0.0, 0.0], velocity=[0.0, 0.25, 0.0])
    s.add_joint("pivot", "hinge", ["bar"], [0.0, 0.0, 0.0], axis=[1.0, 0.0, 0.0])
    assert sph_rs.Scene.from_toml(s.to_toml()) == s
    sim = s.build()
    sim.run(progress=False)
    (j,) = sim.joints
    assert len(j["force"]) == 3 and len(j["torque_vector"]) == 3 and j["axis"] == [1.0, 0.0, 0.0]
    assert j["angle"] > 0.1 and j["residual"] < 1e-12 and abs(j["torque"]) < 1e-9
    assert abs(j["angular_velocity"] - sim.bodies[0]["angular_velocity"][0]) < 1e-12
    bad = sph_rs.Scene.from_toml(s.to_toml())
    del bad.joint[0]["axis"]
    with pytest.raises(sph_rs.SceneError) as info:
        bad.build()
    assert "joint[0]" in str(info.value) and "needs axis" in str(info.value)
