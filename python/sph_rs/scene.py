"""A scene builder: the tables and keys of a TOML scene file (docs/scenes.md), made in Python.

A `Scene` holds the same structure as the TOML file: a ``[simulation]`` table and lists of
``[[fluid]]``, ``[[fill]]``, ``[[boundary]]``, ``[[probe]]`` and ``[[body]]`` tables. ``to_toml()`` writes it as
TOML that the CLI (``sph run file.toml``) and ``Simulation.from_toml`` read unchanged; the engine
validates it when the simulation is built (unknown or bad keys raise ``SceneError``). No defaults
are filled in here: a key left out takes the engine's default, as in a file.
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ._sph_rs import _toml_key, _toml_value

if TYPE_CHECKING:
    from ._sph_rs import Simulation

__all__ = ["Scene"]

# Top-level tables, in the order they are written.
_ARRAYS = ("fluid", "tracer", "surface_tension", "fill", "boundary", "probe", "gauge", "body", "joint", "spring", "skin", "inlet", "outlet")


def _plain(v: Any) -> Any:
    """Nested lists, dicts and scalars: NumPy arrays and scalars become Python values."""
    if hasattr(v, "tolist") and hasattr(v, "dtype"):
        return v.tolist()
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def _box(v: Any) -> dict[str, Any]:
    """A box as ``{"min": [...], "max": [...]}`` from that dict or a ``(min, max)`` pair."""
    if isinstance(v, Mapping):
        return _plain(v)
    lo, hi = v
    return {"min": _plain(lo), "max": _plain(hi)}


def _ball(v: Any) -> dict[str, Any]:
    """A circle or sphere as ``{"center": [...], "radius": r}`` from that dict or a ``(center, radius)`` pair."""
    if isinstance(v, Mapping):
        return _plain(v)
    center, radius = v
    return {"center": _plain(center), "radius": _plain(radius)}


def _mesh(v: Any) -> dict[str, Any]:
    """A mesh table from a file path or a dict with ``file`` (and ``scale``, ``rotation``, ``offset``)."""
    if isinstance(v, (str, os.PathLike)):
        return {"file": os.fspath(v)}
    return _plain(v)


def _table(lines: list[str], table: Mapping[str, Any]) -> None:
    for k, v in table.items():
        if v is None:
            continue
        lines.append(f"{_toml_key(k)} = {_toml_value(v)}")


class Scene:
    """A scene made in Python, with the structure of a TOML scene file.

    ``Scene(dimension=2, dx=0.01, end_time=1.0, gravity=[0.0, -9.81], ...)`` sets the
    ``[simulation]`` table (any key of docs/scenes.md as a keyword); ``add_fluid``, ``add_tracer``, ``add_fill``,
    ``add_boundary``, ``add_probe``, ``add_body``, ``add_joint`` and ``add_spring`` append the other
    tables and return the scene, so calls chain. The tables are plain dicts and lists in
    ``simulation``, ``fluid``, ``fill``, ``boundary``, ``probe``, ``body``, ``joint`` and ``spring``,
    free to edit. ``to_toml()`` / ``save(path)`` write the TOML file;
    ``Simulation.from_scene(scene)`` (or ``scene.build()``) builds it.
    """

    def __init__(self, dimension: int, dx: float, end_time: float, **simulation: Any) -> None:
        """Set ``[simulation]``: ``dimension`` (2 or 3), ``dx`` [m], ``end_time`` [s] and any other key."""
        self.simulation: dict[str, Any] = {"dimension": dimension, "dx": dx, "end_time": end_time}
        self.simulation.update(_plain(simulation))
        self.fluid: list[dict[str, Any]] = []
        self.tracer: list[dict[str, Any]] = []
        self.fill: list[dict[str, Any]] = []
        self.boundary: list[dict[str, Any]] = []
        self.probe: list[dict[str, Any]] = []
        self.gauge: list[dict[str, Any]] = []
        self.body: list[dict[str, Any]] = []
        self.joint: list[dict[str, Any]] = []
        self.spring: list[dict[str, Any]] = []
        self.skin: list[dict[str, Any]] = []
        self.inlet: list[dict[str, Any]] = []
        self.outlet: list[dict[str, Any]] = []
        self.surface_tension: list[dict[str, Any]] = []

    def set(self, **simulation: Any) -> Scene:
        """Set or replace keys of ``[simulation]`` (a value of None removes the key)."""
        for k, v in simulation.items():
            if v is None:
                self.simulation.pop(k, None)
            else:
                self.simulation[k] = _plain(v)
        return self

    def add_fluid(self, name: str, density: float, **keys: Any) -> Scene:
        """Append a ``[[fluid]]`` material: ``name``, rest ``density`` [kg/m³], and optional keys
        ``viscosity`` [m²/s], ``sound_speed`` or ``reference_speed`` [m/s], ``gamma``,
        ``background_pressure`` [Pa]."""
        self.fluid.append({"name": name, "density": density, **_plain(keys)})
        return self

    def add_tracer(self, name: str, **keys: Any) -> Scene:
        """Append a ``[[tracer]]`` (a scalar carried by the fluid particles): ``name`` and optional
        ``diffusivity`` [m²/s] and ``density_coefficient`` (β in ρ₀ = ρ_fluid (1 + β C)). Fills
        set initial values with ``tracers={"salinity": 0.035}``."""
        self.tracer.append({"name": name, **_plain(keys)})
        return self

    def add_surface_tension(self, fluids: Sequence[str], coefficient: float) -> Scene:
        """Append a ``[[surface_tension]]`` between two fluids: ``fluids`` (two names) and
        ``coefficient`` σ [N/m] (continuum surface force, docs/scenes.md)."""
        self.surface_tension.append({"fluids": list(fluids), "coefficient": coefficient})
        return self

    def add_fill(
        self,
        *,
        fluid: str | None = None,
        box: Any = None,
        circle: Any = None,
        sphere: Any = None,
        polygon: Any = None,
        mesh: Any = None,
        **keys: Any,
    ) -> Scene:
        """Append a ``[[fill]]`` region of fluid particles at spacing dx: exactly one of ``box``
        (``(min, max)`` or a dict), ``circle`` / ``sphere`` (``(center, radius)`` or a dict),
        ``polygon`` (vertices) or ``mesh`` (a closed mesh: a file path, or a dict with ``file``,
        ``scale``, ``rotation``, ``offset``; 3D); ``fluid`` names the material (default: the first). Other keys:
        ``velocity``, ``pressure`` (numbers or expressions in x, y, z), ``hydrostatic``, ``lattice``,
        ``tracers`` (initial tracer values by name, a dict)."""
        t: dict[str, Any] = {}
        if fluid is not None:
            t["fluid"] = fluid
        if box is not None:
            t["box"] = _box(box)
        if circle is not None:
            t["circle"] = _ball(circle)
        if sphere is not None:
            t["sphere"] = _ball(sphere)
        if polygon is not None:
            t["polygon"] = _plain(polygon)
        if mesh is not None:
            t["mesh"] = _mesh(mesh)
        t.update(_plain(keys))
        self.fill.append(t)
        return self

    def add_boundary(
        self,
        *,
        model: str | None = None,
        box: Any = None,
        polyline: Any = None,
        circle: Any = None,
        mesh: Any = None,
        open: Sequence[str] | None = None,
        **keys: Any,
    ) -> Scene:
        """Append a ``[[boundary]]`` wall: exactly one of ``box`` (``(min, max)`` or a dict; inner
        faces at min/max), ``polyline`` (vertices, 2D), ``circle`` (``(center, radius)``, 2D) or
        ``mesh`` (a file path, or a dict with ``file``, ``scale``, ``rotation``, ``offset``; 3D);
        ``model`` is ``"adami2012"`` (wall particles, the default for boxes, polylines and circles),
        ``"dynamic_particles"`` or ``"force_particles"`` (the default for meshes); ``open`` lists box
        sides left open (e.g. ``["top"]``). Other keys: ``closed``, ``beta``, ``stiffness``,
        ``offset``, ``layers``, ``slip``. Relative mesh paths are read from the scene file's folder
        (the current folder for a scene built here)."""
        t: dict[str, Any] = {}
        if model is not None:
            t["model"] = model
        if box is not None:
            t["box"] = _box(box)
        if open is not None:
            t["open"] = list(open)
        if polyline is not None:
            t["polyline"] = _plain(polyline)
        if circle is not None:
            t["circle"] = _ball(circle)
        if mesh is not None:
            t["mesh"] = _mesh(mesh)
        t.update(_plain(keys))
        self.boundary.append(t)
        return self

    def add_probe(self, position: Sequence[float], name: str | None = None) -> Scene:
        """Append a ``[[probe]]``: a point [m] sampled into probes.csv (column label ``name``,
        default ``probe<N>``)."""
        t: dict[str, Any] = {}
        if name is not None:
            t["name"] = name
        t["position"] = _plain(position)
        self.probe.append(t)
        return self

    def add_body(self, name: str, **keys: Any) -> Scene:
        """Append a ``[[body]]`` rigid body: ``name`` and its keys as in docs/scenes.md, e.g. one
        shape (``circle={"center": [..], "radius": r}``, ``box={"min": [..], "max": [..]}`` or a
        ``(min, max)`` pair, ``ellipse``, ``polygon``, ``sphere``, ``mesh`` (a dict with ``file``,
        ``scale``, ``rotation``, ``offset``)), ``density`` [kg/m³] or
        ``mass``, ``fixed_until`` [s], ``motion`` (a dict, e.g. ``{"type": "sinusoid", ...}``),
        ``coupling``."""
        t: dict[str, Any] = {"name": name}
        for k, v in keys.items():
            if k == "box" and not isinstance(v, Mapping):
                t[k] = _box(v)
            elif k in ("circle", "sphere") and not isinstance(v, Mapping):
                t[k] = _ball(v)
            else:
                t[k] = _plain(v)
        self.body.append(t)
        return self

    def add_joint(self, name: str, type: str, bodies: Sequence[str], anchor: Sequence[float], **keys: Any) -> Scene:
        """Append a ``[[joint]]`` (2D or 3D): ``name``, ``type`` (``"hinge"``, ``"weld"``, ``"slider"``),
        ``bodies`` (two body names, or one for a joint to the world), ``anchor`` [m] at t = 0, and
        optional ``axis`` (sliders; in 3D also a hinge's rotation axis, required there) and
        ``gait`` (hinges; a dict, e.g. ``{"type": "sinusoid", "amplitude": 0.5, "frequency": 1.0}``)."""
        self.joint.append({"name": name, "type": type, "bodies": list(bodies), "anchor": _plain(anchor), **_plain(keys)})
        return self

    def add_gauge(self, type: str, **keys: Any) -> Scene:
        """Append a ``[[gauge]]``: ``type="force"`` with ``boundary`` (index) and optional ``region``
        (``(min, max)``) and ``name``, or ``type="elevation"`` with ``position`` (x in 2D, [x, y] in 3D)."""
        t = {"type": type, **_plain(keys)}
        if isinstance(t.get("region"), (list, tuple)):
            lo, hi = t["region"]
            t["region"] = {"min": list(lo), "max": list(hi)}
        if type == "elevation" and isinstance(t.get("position"), (int, float)):
            t["position"] = [t["position"]]
        self.gauge.append(t)
        return self

    def add_spring(self, name: str, bodies: Sequence[str], points: Sequence[Sequence[float]], stiffness: float, **keys: Any) -> Scene:
        """Append a ``[[spring]]`` (2D): ``name``, ``bodies`` (one or two names), ``points`` (the two
        end points [m] at t = 0; a world end's fixed point), ``stiffness`` [N/m], and optional
        ``damping`` [N s/m], ``rest_length`` [m], ``tension_only``."""
        self.spring.append({"name": name, "bodies": list(bodies), "points": _plain(points), "stiffness": stiffness, **_plain(keys)})
        return self

    def add_skin(self, bodies: Sequence[str], **keys: Any) -> Scene:
        """Append a ``[[skin]]`` (2D): ``bodies`` (the chain, in order; the skin fills the gap of each
        adjacent pair) and optional ``stiffness`` [N/m], ``damping`` [N s/m], ``density`` [kg/m³]."""
        self.skin.append({"bodies": list(bodies), **_plain(keys)})
        return self

    def add_inlet(self, normal: Sequence[float], velocity: Any, **keys: Any) -> Scene:
        """Append an ``[[inlet]]`` (open boundary, docs/scenes.md): ``segment`` (2D, two points) or
        ``rectangle`` (3D, three corners), ``normal`` (the flow direction, into the fluid),
        ``velocity`` (a speed along the normal, an expression in x, y, z and time t, or a vector
        [m/s]) and optional ``pressure`` [Pa] or ``"extrapolated"``, ``layers``, ``time_factor``
        (``[[t, factor], ...]``, piecewise linear, multiplying the velocity), ``tracers``
        (``{"dye": 1.0}``), ``fluid`` (the ``[[fluid]]`` name that enters; default the first),
        ``water_level`` (a free surface at the inlet: the buffer below it, hydrostatic) [m]."""
        self.inlet.append({"normal": _plain(normal), "velocity": _plain(velocity), **_plain(keys)})
        return self

    def add_outlet(self, normal: Sequence[float], **keys: Any) -> Scene:
        """Append an ``[[outlet]]``: ``segment``/``rectangle``, ``normal`` (the flow direction, out of
        the fluid) and optional ``velocity`` (default ``"extrapolated"``), ``pressure`` [Pa] (default 0)
        or ``water_level`` [m] (the downstream level: hydrostatic pressure under it), ``layers``."""
        self.outlet.append({"normal": _plain(normal), **_plain(keys)})
        return self

    def to_dict(self) -> dict[str, Any]:
        """The scene as nested dicts and lists, the structure of the TOML file (a copy)."""
        d: dict[str, Any] = {"simulation": _plain(self.simulation)}
        for name in _ARRAYS:
            items = getattr(self, name)
            if items:
                d[name] = [_plain(t) for t in items]
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Scene:
        """A scene from the nested dict structure of a TOML file (as ``tomllib.loads`` gives it)."""
        d = _plain(d)
        sim = dict(d.get("simulation", {}))
        missing = [k for k in ("dimension", "dx", "end_time") if k not in sim]
        if missing:
            raise ValueError(f"[simulation] needs {', '.join(missing)}")
        s = cls(sim.pop("dimension"), sim.pop("dx"), sim.pop("end_time"), **sim)
        for name in _ARRAYS:
            setattr(s, name, [dict(t) for t in d.get(name, [])])
        extra = [k for k in d if k != "simulation" and k not in _ARRAYS]
        if extra:
            raise ValueError(f"unknown top-level table(s): {', '.join(extra)} (expected simulation, {', '.join(_ARRAYS)})")
        return s

    @classmethod
    def from_toml(cls, text: str) -> Scene:
        """A scene from TOML text (comments are not kept)."""
        return cls.from_dict(tomllib.loads(text))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Scene:
        """A scene from a TOML file (comments are not kept)."""
        return cls.from_toml(Path(path).read_text(encoding="utf-8"))

    def to_toml(self) -> str:
        """The scene as TOML text, readable by ``sph run`` and ``Simulation.from_toml_str``."""
        lines = ["# Scene written by sph_rs.Scene.", "[simulation]"]
        _table(lines, self.simulation)
        for name in _ARRAYS:
            for t in getattr(self, name):
                lines += ["", f"[[{name}]]"]
                _table(lines, t)
        return "\n".join(lines) + "\n"

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write ``to_toml()`` to ``path`` (parent folders are created); returns the path."""
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(self.to_toml(), encoding="utf-8")
        return p

    def build(self, overrides: Mapping[str, Any] | Sequence[str] | None = None) -> Simulation:
        """Build the simulation: ``Simulation.from_scene(self, overrides)``."""
        from ._sph_rs import Simulation

        return Simulation.from_scene(self, overrides)

    def __eq__(self, other: object) -> bool:
        """Scenes are equal when their dict structures are."""
        return isinstance(other, Scene) and self.to_dict() == other.to_dict()

    def __repr__(self) -> str:
        """A one-line summary."""
        counts = ", ".join(f"{len(getattr(self, n))} {n}" for n in _ARRAYS)
        return f"Scene(dimension={self.simulation.get('dimension')}, dx={self.simulation.get('dx')}, {counts})"
