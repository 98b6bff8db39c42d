"""Type stubs for the extension module ``sph_rs._sph_rs`` (public names are re-exported by ``sph_rs``)."""

import os
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any, Final, Protocol

import numpy as np
import numpy.typing as npt

__version__: Final[str]

# The raw kind codes; the package re-exports them as members of the IntEnum ``sph_rs.Kind``.
FLUID: Final[int]
"""Kind code of fluid particles (0)."""
BOUNDARY: Final[int]
"""Kind code of boundary force particles (1)."""
WALL: Final[int]
"""Kind code of wall particles (2)."""
BODY: Final[int]
"""Kind code of a rigid body's boundary force particles (3; `coupling = "boundary_force"`)."""
SOLID: Final[int]
SKIN: Final[int]
"""Kind code of a rigid body's solid particles (4; `coupling = "pressure"`, the default)."""

_Path = str | os.PathLike[str]
_Overrides = Mapping[str, Any] | Sequence[str] | None

class _HasToml(Protocol):
    def to_toml(self) -> str: ...

class SphError(Exception):
    """Base class of the errors raised by sph_rs."""

class SceneError(SphError):
    """A scene that cannot be run; the message is the CLI's ``file:line: key: message``."""

    file: str
    line: int | None
    key: str
    message: str

class InstabilityError(SphError):
    """A run that went unstable: the guard stopped it between steps."""

    step: int
    time: float
    particle: int
    quantity: str
    value: str

class OutputError(SphError):
    """Output could not be written or read."""

class Frame:
    """Particle data of one instant in id order; read-only arrays owned by the frame."""

    @property
    def dimension(self) -> int: ...
    @property
    def time(self) -> float: ...
    @property
    def step(self) -> int: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def velocities(self) -> npt.NDArray[np.float64]: ...
    @property
    def densities(self) -> npt.NDArray[np.float64]: ...
    @property
    def pressures(self) -> npt.NDArray[np.float64]: ...
    @property
    def masses(self) -> npt.NDArray[np.float64]: ...
    @property
    def ids(self) -> npt.NDArray[np.uint64]: ...
    @property
    def kinds(self) -> npt.NDArray[np.uint8]: ...
    @property
    def materials(self) -> npt.NDArray[np.uint16]: ...
    @property
    def tracers(self) -> dict[str, npt.NDArray[np.float64]]: ...
    def tracer(self, name: str) -> npt.NDArray[np.float64]: ...
    @property
    def n_particles(self) -> int: ...
    def __len__(self) -> int: ...

class OutputReader:
    """Frames of a run's output directory (particles.h5), written by the CLI or by Python."""

    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> Frame: ...
    def __iter__(self) -> Iterator[Frame]: ...
    def frame(self, i: int) -> Frame:
        """Frame ``i`` read from disk (negative: from the end)."""
    def close(self) -> None:
        """Release the file; later reads raise ValueError."""
    def __enter__(self) -> OutputReader: ...
    def __exit__(self, exc_type: object, exc: object, tb: object) -> bool: ...
    @property
    def dimension(self) -> int: ...
    @property
    def scene(self) -> str: ...
    @property
    def dir(self) -> Path: ...
    @property
    def names(self) -> list[str]: ...

class FrameIter:
    """Iterator over the frames of an OutputReader."""

    def __iter__(self) -> FrameIter: ...
    def __next__(self) -> Frame: ...

def read_output(dir: _Path) -> OutputReader:
    """Open the output directory of a run (the folder holding particles.h5)."""

def study(
    scene: _Path,
    vary: list[str],
    metric: str | None = None,
    reference: _Path | None = None,
    quantity: str | None = None,
    set: list[str] = ...,
    out: _Path | None = None,
    jobs: int = 1,
    threads: int | None = None,
) -> list[dict[str, Any]]:
    """Run ``scene`` once per combination of ``vary`` (``"KEY=V1,V2"`` strings, as ``sph study --vary``)
    and return one dict per run (settings, dx, particles, steps, wall_seconds, cpu_seconds,
    particle_steps_per_second, peak_rss_bytes, error, richardson_error, status); with ``out``, also
    write study.csv, study.md and study.png. ``threads``: worker threads of each run, on a pool
    built for this call (default: all cores; needs ``jobs=1``). Raises ValueError for bad
    arguments (``threads=0``, ``threads`` with ``jobs > 1``) before any run."""

class Simulation:
    """A scene built and ready to step (the engine of ``sph run``, driven from Python)."""

    @staticmethod
    def from_toml(path: _Path, overrides: _Overrides = None) -> Simulation:
        """Build from a scene file; raises SceneError for a scene that cannot be run."""
    @staticmethod
    def from_toml_str(text: str, overrides: _Overrides = None, file: str = "<string>") -> Simulation:
        """Build from scene TOML text."""
    @staticmethod
    def from_scene(scene: _HasToml, overrides: _Overrides = None, file: str = "<scene>") -> Simulation:
        """Build from a ``sph_rs.Scene`` (or any object with ``to_toml()``)."""
    @staticmethod
    def resume(out: _Path, scene: _Path | None = None, overrides: _Overrides = None) -> Simulation:
        """Continue the run in output directory ``out`` from ``out/checkpoint.h5`` (its own scene, or
        ``scene``); ``out`` is open for appending. SceneError for another scene or format."""
    def step_by(self, dt: float, n: int = 1) -> None:
        """Take n steps of exactly dt seconds; dt may be negative (a time-reversibility check)."""
    def step(self, n: int = 1) -> None:
        """Take ``n`` time steps with the GIL released."""
    def run(
        self, until: float | None = None, progress: bool = True, out: _Path | None = None, threads: int | None = None
    ) -> dict[str, Any]:
        """Run to ``until`` (default: the scene's end time); returns the run.json summary.
        ``threads``: worker threads for this call, on a pool built for it (default: all cores;
        the summary's ``threads`` reports it); ``threads=0`` raises ValueError."""
    def write_frame(self, out_dir: _Path) -> int:
        """Append the current state as a frame to ``out_dir``; returns its index."""
    def close_output(self, out_dir: _Path | None = None) -> int:
        """Close one (or every) open output directory."""
    @property
    def outputs(self) -> list[Path]: ...
    def diagnostics(self) -> dict[str, float | int]:
        """Diagnostics with the columns of diagnostics.csv."""
        ...
    @property
    def bodies(self) -> list[dict[str, Any]]:
        """Rigid bodies: name, motion, mass, position, velocity, angle, orientation,
        angular_velocity, force, torque (3-component lists; z = 0 in 2D)."""
    def sample_gauges(self) -> dict[str, list[float]]:
        """Gauges: name → force on the wall [N, per metre in 2D] per axis, or [elevation in m]."""
        ...
    def pipeline(self) -> list[str]:
        """The assembled pipeline (scheme, particle sets, stages with their terms), as `sph check` prints it."""
        ...
    @property
    def joints(self) -> list[dict[str, Any]]:
        """Joints then springs: kind ("joint"), name, angle [rad], angular_velocity [rad/s],
        force [N, (x, y) on the second body], torque [N m], power [W], residual, damper_torque
        [N m], damper_power [W] (a hinge's spring–damper; 0 without one); kind ("spring"),
        name, length, extension [m], rate [m/s], tension [N], dissipated_power [W]. Empty without
        [[joint]]/[[spring]]."""
    @property
    def open_boundaries(self) -> list[dict[str, Any]]:
        """What crossed each open boundary since the start: dicts with name ("inlet[0]", ...),
        created, removed (particles), mass_created, mass_removed [kg, per metre in 2D]; empty in a
        closed scene."""
    @property
    def skin(self) -> dict[str, Any] | None:
        """The skin ([[skin]]): particles, links, anchors (counts), mass [kg], stiffness [N/m],
        kinetic_energy, elastic_energy [J], max_stretch (largest relative stretch of a skin
        spring); None without a skin."""
    def sample_probes(self) -> dict[str, dict[str, Any]]:
        """Samples at the scene's probes."""
    def frame(self) -> Frame:
        """The current state as a Frame."""
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @positions.setter
    def positions(self, value: npt.ArrayLike) -> None: ...
    @property
    def velocities(self) -> npt.NDArray[np.float64]: ...
    @velocities.setter
    def velocities(self, value: npt.ArrayLike) -> None: ...
    @property
    def densities(self) -> npt.NDArray[np.float64]: ...
    @property
    def pressures(self) -> npt.NDArray[np.float64]: ...
    @property
    def masses(self) -> npt.NDArray[np.float64]: ...
    @property
    def ids(self) -> npt.NDArray[np.uint64]: ...
    @property
    def kinds(self) -> npt.NDArray[np.uint8]: ...
    @property
    def materials(self) -> npt.NDArray[np.uint16]: ...
    @property
    def tracers(self) -> dict[str, npt.NDArray[np.float64]]: ...
    def tracer(self, name: str) -> npt.NDArray[np.float64]: ...
    @property
    def time(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def n_particles(self) -> int: ...
    @property
    def n_fluid(self) -> int: ...
    @property
    def dimension(self) -> int: ...
    @property
    def end_time(self) -> float: ...
    @property
    def output_interval(self) -> float: ...
    @property
    def scene_toml(self) -> str: ...
    @property
    def probe_names(self) -> list[str]: ...
    def copy(self) -> Simulation:
        """An independent copy of the state (no open outputs)."""
    def __copy__(self) -> Simulation: ...
    def __deepcopy__(self, memo: Any) -> Simulation: ...

def _toml_value(value: Any) -> str: ...
def _toml_key(key: str) -> str: ...
