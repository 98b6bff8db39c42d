"""The public API is documented and typed: docstrings everywhere, stubs and py.typed shipped."""

from __future__ import annotations

import inspect
from pathlib import Path

import sph_rs


def public_members(obj):
    for name, member in inspect.getmembers(obj):
        if name.startswith("_"):
            continue
        yield name, member


def test_every_public_name_has_a_docstring():
    missing = []
    assert (sph_rs.__doc__ or "").strip()
    for name in sph_rs.__all__:
        obj = getattr(sph_rs, name)
        if not (inspect.isclass(obj) or callable(obj)):
            continue
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for mname, member in public_members(obj):
                doc = inspect.getdoc(member)
                if not (doc or "").strip():
                    missing.append(f"{name}.{mname}")
    assert not missing, f"no docstring: {missing}"


def test_stubs_and_marker_are_installed():
    pkg = Path(sph_rs.__file__).parent
    assert (pkg / "py.typed").is_file()
    stub = (pkg / "_sph_rs.pyi").read_text()
    for name in ("class Simulation", "class Frame", "class OutputReader", "def read_output", "class SceneError"):
        assert name in stub


def test_exception_hierarchy():
    for e in (sph_rs.SceneError, sph_rs.InstabilityError, sph_rs.OutputError):
        assert issubclass(e, sph_rs.SphError) and e.__module__ == "sph_rs"
    assert issubclass(sph_rs.SphError, Exception)
    assert (sph_rs.FLUID, sph_rs.BOUNDARY, sph_rs.WALL) == (0, 1, 2)
