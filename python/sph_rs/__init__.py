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
- ``SceneError`` (file, line, key), ``InstabilityError`` (step, time, particle, quantity),
  ``OutputError``: all subclasses of ``SphError``.
"""

from ._sph_rs import (
    BOUNDARY,
    FLUID,
    WALL,
    BODY,
    SOLID,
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

__all__ = [
    "BOUNDARY",
    "FLUID",
    "WALL",
    "BODY",
    "SOLID",
    "Frame",
    "InstabilityError",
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
