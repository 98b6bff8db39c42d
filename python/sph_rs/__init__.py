"""sph_rs: weakly compressible SPH (Monaghan) from Python.

The engine is sph-core, the same as the ``sph`` command; this package converts arguments,
NumPy arrays and errors, and adds a scene builder.

- ``Simulation.from_toml(path, overrides={...})``, ``Simulation.from_toml_str(text)``,
  ``Simulation.from_scene(Scene(...))``: build a scene.
- ``sim.step(n)``, ``sim.run(until=None, progress=True, out=None)``: advance it (GIL released;
  Ctrl-C stops between steps and raises KeyboardInterrupt, leaving the simulation usable).
- ``sim.positions``, ``velocities``, ``densities``, ``pressures``, ``masses``, ``ids``,
  ``kinds``, ``materials``: read-only NumPy arrays in id order; assign ``positions`` or
  ``velocities`` to move fluid particles between steps.
- ``sim.diagnostics()``, ``sim.write_frame(dir)``, ``read_output(dir)``: diagnostics and the
  CLI's output files.
- ``Kind``: the particle kinds as an ``IntEnum`` (``Kind.FLUID`` = 0, ``BOUNDARY`` = 1, ``WALL``
  = 2, ``BODY`` = 3, ``SOLID`` = 4, ``SKIN`` = 5); ``FLUID``, ``BOUNDARY``, ... are the same members.
- ``SceneError`` (file, line, key), ``InstabilityError`` (step, time, particle, quantity),
  ``OutputError``: all subclasses of ``SphError``.

A guide: docs/python.md in the repository.
"""

from enum import IntEnum

from . import _sph_rs
from ._sph_rs import (
    Frame,
    InstabilityError,
    OutputError,
    OutputReader,
    SceneError,
    Simulation,
    SphError,
    __version__,
    read_output,
    study,
)
from .scene import Scene


class Kind(IntEnum):
    """Particle kind codes, as in the ``kinds`` arrays (uint8) and particles.h5's ``kind``."""

    FLUID = _sph_rs.FLUID
    """Fluid particles (0)."""
    BOUNDARY = _sph_rs.BOUNDARY
    """Boundary force particles of ``[[boundary]]`` walls (1)."""
    WALL = _sph_rs.WALL
    """Wall particles (2; ``model = "dynamic_particles"``)."""
    BODY = _sph_rs.BODY
    """A rigid body's boundary force particles (3; ``coupling = "boundary_force"``)."""
    SOLID = _sph_rs.SOLID
    """A rigid body's solid particles (4; ``coupling = "pressure"``, the default)."""
    SKIN = _sph_rs.SKIN
    """Skin particles between linked bodies (5; ``[[skin]]``)."""


# The module constants of earlier versions: the same members (they compare equal to the codes).
FLUID = Kind.FLUID
BOUNDARY = Kind.BOUNDARY
WALL = Kind.WALL
BODY = Kind.BODY
SOLID = Kind.SOLID
SKIN = Kind.SKIN

__all__ = [
    "BOUNDARY",
    "FLUID",
    "WALL",
    "BODY",
    "SOLID",
    "SKIN",
    "Frame",
    "InstabilityError",
    "Kind",
    "OutputError",
    "OutputReader",
    "Scene",
    "SceneError",
    "Simulation",
    "SphError",
    "__version__",
    "read_output",
    "study",
]
