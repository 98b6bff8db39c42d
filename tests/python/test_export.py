"""`sph export` read by an independent reader: meshio reads the VTU and PLY files and they hold
the same positions, densities and fields as h5py's read of particles.h5. Skipped without the CLI."""

from __future__ import annotations

import subprocess

import h5py
import numpy as np
import pytest

from conftest import SMALL_DAM, cli

meshio = pytest.importorskip("meshio")
SPH = cli()
pytestmark = pytest.mark.skipif(SPH is None, reason="no sph CLI (set SPH_CLI or build target/release/sph)")


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    assert SPH is not None
    return subprocess.run([SPH, *args], capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("export")
    (d / "dam.toml").write_text(SMALL_DAM)
    r = run_cli("run", str(d / "dam.toml"), "--out", str(d / "out"), "--quiet", "--set", "simulation.end_time=0.04")
    assert r.returncode == 0, r.stderr
    return d / "out"


def frames(run_dir):
    with h5py.File(run_dir / "particles.h5") as f:
        return [{k: v[:] for k, v in g.items()} | {"time": g.attrs["time"]} for _, g in sorted(f["frames"].items())]


@pytest.mark.parametrize("fmt", ["vtu", "ply"])
def test_meshio_reads_the_export_like_h5py(run_dir, fmt):
    r = run_cli("export", str(run_dir), "--format", fmt, "--all")
    assert r.returncode == 0, r.stderr
    ref = frames(run_dir)
    assert len(ref) == 3
    for i, fr in enumerate(ref):
        m = meshio.read(run_dir / "export" / fmt / f"frame_{i:06d}.{fmt}")
        n, d = fr["position"].shape
        assert m.points.shape == (n, 3)
        np.testing.assert_array_equal(m.points[:, :d], fr["position"])
        np.testing.assert_array_equal(m.points[:, d:], 0.0)
        for k in ("density", "pressure", "mass", "id", "kind", "material"):
            np.testing.assert_array_equal(np.ravel(m.point_data[k]), fr[k], err_msg=f"{fmt} frame {i} {k}")
        if fmt == "vtu":
            v = m.point_data["velocity"]
            assert [c.type for c in m.cells] == ["vertex"] and len(m.cells[0].data) == n
        else:
            v = np.column_stack([m.point_data[f"velocity_{a}"] for a in "xyz"])
        np.testing.assert_array_equal(v[:, :d], fr["velocity"])


def test_pvd_lists_every_frame_with_its_time(run_dir):
    r = run_cli("export", str(run_dir), "--format", "vtu", "--all")
    assert r.returncode == 0, r.stderr
    import xml.etree.ElementTree as ET

    sets = ET.parse(run_dir / "export" / "vtu" / "frames.pvd").getroot().findall("./Collection/DataSet")
    assert [s.get("file") for s in sets] == [f"frame_{i:06d}.vtu" for i in range(3)]
    np.testing.assert_allclose([float(s.get("timestep")) for s in sets], [f["time"] for f in frames(run_dir)])


def test_vtkhdf_layout_matches_particles_h5(run_dir):
    r = run_cli("export", str(run_dir), "--format", "vtkhdf", "--frame", "1")
    assert r.returncode == 0, r.stderr
    ref = frames(run_dir)[1]
    n, d = ref["position"].shape
    with h5py.File(run_dir / "export" / "vtkhdf" / "frame_000001.vtkhdf") as f:
        g = f["VTKHDF"]
        assert list(g.attrs["Version"]) == [2, 0]
        t = g.attrs["Type"]
        assert (t.decode() if isinstance(t, bytes) else str(t)) == "UnstructuredGrid"
        assert g["NumberOfPoints"][0] == g["NumberOfCells"][0] == g["NumberOfConnectivityIds"][0] == n
        np.testing.assert_array_equal(g["Points"][:, :d], ref["position"])
        np.testing.assert_array_equal(g["Offsets"][:], np.arange(n + 1))
        np.testing.assert_array_equal(g["Types"][:], 1)
        for k in ("density", "pressure", "mass", "id", "kind", "material"):
            np.testing.assert_array_equal(g["PointData"][k][:], ref[k], err_msg=k)
        assert g["FieldData"]["TimeValue"][0] == ref["time"]


def test_xdmf_is_valid_xml_with_one_grid_per_frame(run_dir):
    import xml.etree.ElementTree as ET

    root = ET.parse(run_dir / "particles.xdmf").getroot()
    grids = root.findall("./Domain/Grid/Grid")
    assert len(grids) == len(frames(run_dir)) == 3
    times = [float(g.find("Time").get("Value")) for g in grids]
    np.testing.assert_allclose(times, [f["time"] for f in frames(run_dir)])
