"""Scenario runs: the package's main job.

A scenario (a TOML file, or the same structure as a dict) declares the grid,
the initial topography (synthetic, or a DEM read with Landlab's readers), the
parameters of the subsidence component, the void sources with their
schedules (mining panels, longwall faces, room-and-pillar, bedrock drops
under a cover), the optional Landlab processes that act on the surface
between steps (flow routing with a depression handler, fluvial erosion,
diffusion) and the output. :func:`load_scenario` validates all of it before
anything runs, and a bad file gets a :class:`ScenarioError` that names the
file and the key. :func:`run_scenario` builds the model, steps it with a
progress bar, appends a frame to a NetCDF file at every output time (so a run
stopped half-way leaves a readable file), draws PNG maps of the final
subsidence and topography and returns the run as an :class:`xarray.Dataset`.

With no scenario it runs the embedded default, ``data/default.toml``, which
``make demo`` and ``landlab-subsidence run`` run too.
"""

from __future__ import annotations

import copy
import importlib.resources
import inspect
import json
import math
import os
import pathlib
import tomllib
from collections.abc import Callable
from dataclasses import dataclass
from dataclasses import field
from importlib.metadata import version
from typing import Any

import numpy as np
import xarray as xr
from landlab import RasterModelGrid

from landlab_subsidence.components.subsidence import FiniteCellSubsidence
from landlab_subsidence.components.tectonics import BedrockDrop
from landlab_subsidence.components.tectonics import CoverSubsidence
from landlab_subsidence.io.netcdf import NetCDFAppender
from landlab_subsidence.io.netcdf import output_frame
from landlab_subsidence.plot import write_maps
from landlab_subsidence.sources import Longwall
from landlab_subsidence.sources import Panel
from landlab_subsidence.sources import RoomAndPillar
from landlab_subsidence.sources import Schedule
from landlab_subsidence.sources import Seam
from landlab_subsidence.sources.geometry import as_polygon

__all__ = [
    "DEFAULT_SCENARIO",
    "Model",
    "Scenario",
    "ScenarioError",
    "build_model",
    "default_scenario_text",
    "load_scenario",
    "run_scenario",
    "synthetic_topography",
]

_DEFAULT_NAME = "default.toml (embedded)"


def default_scenario_text() -> str:
    """The embedded default scenario, as TOML text.

    Examples
    --------
    >>> print(default_scenario_text().splitlines()[0])
    # The embedded default scenario of landlab-subsidence (`make demo`).
    """
    path = importlib.resources.files("landlab_subsidence") / "data" / "default.toml"
    return path.read_text(encoding="utf-8")


#: The embedded default scenario as a dict (what ``data/default.toml`` holds).
DEFAULT_SCENARIO: dict[str, Any] = tomllib.loads(default_scenario_text())


class ScenarioError(ValueError):
    """A scenario is wrong; the message names the file and the key.

    A :class:`ValueError`, so code that catches those catches it too.

    Examples
    --------
    >>> try:
    ...     load_scenario({"grid": {"shape": [5, 5]}, "colour": "red"})
    ... except ScenarioError as err:
    ...     print(err)
    <scenario>: unknown table 'colour' (known: title, grid, topography, subsidence,
    time, seams, sources, cover, processes, output)
    >>> issubclass(ScenarioError, ValueError)
    True
    """


# -- validation ----------------------------------------------------------------
class _Invalid(Exception):
    """A value is wrong; the message says what it must be."""


def _show(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    try:
        return json.dumps(value)
    except TypeError:
        return repr(value)


def _is_number(value) -> bool:
    return (
        isinstance(value, (int, float))
        and not isinstance(value, bool)
        and math.isfinite(value)
    )


def _number(value):
    if not _is_number(value):
        raise _Invalid("must be a number")
    return float(value)


def _positive(value):
    if not (_is_number(value) and value > 0):
        raise _Invalid("must be a positive number")
    return float(value)


def _non_negative(value):
    if not (_is_number(value) and value >= 0):
        raise _Invalid("must be a number >= 0")
    return float(value)


def _fraction(value):
    if not (_is_number(value) and 0 < value <= 1):
        raise _Invalid("must be a number in (0, 1]")
    return float(value)


def _positive_int(value):
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise _Invalid("must be a positive integer")
    return value


def _integer(value):
    if isinstance(value, bool) or not isinstance(value, int):
        raise _Invalid("must be an integer")
    return value


def _string(value):
    if not isinstance(value, str) or not value:
        raise _Invalid("must be a non-empty string")
    return value


def _boolean(value):
    if not isinstance(value, bool):
        raise _Invalid("must be true or false")
    return value


def _choice(*options):
    def check(value):
        if value not in options:
            raise _Invalid("must be one of " + ", ".join(_show(o) for o in options))
        return value

    return check


def _shape(value):
    if not (
        isinstance(value, list)
        and len(value) == 2
        and all(
            isinstance(v, int) and not isinstance(v, bool) and v >= 3 for v in value
        )
    ):
        raise _Invalid("must be [rows, columns], two integers >= 3")
    return list(value)


def _pair(value):
    if not (
        isinstance(value, list) and len(value) == 2 and all(map(_is_number, value))
    ):
        raise _Invalid("must be two numbers")
    return [float(v) for v in value]


def _interval(value):
    pair = _pair(value) if isinstance(value, list) else None
    if pair is None or not pair[0] < pair[1]:
        raise _Invalid("must be two numbers [low, high] with low < high")
    return pair


def _polygon(value):
    if not (
        isinstance(value, list)
        and len(value) >= 3
        and all(
            isinstance(p, list) and len(p) == 2 and all(map(_is_number, p))
            for p in value
        )
    ):
        raise _Invalid("must be a list of three or more [x, y] pairs")
    try:
        as_polygon(value)
    except ValueError as err:
        raise _Invalid(f"is not a simple polygon ({err})") from None
    return [[float(x), float(y)] for x, y in value]


def _direction(value):
    names = ("east", "west", "north", "south", "+x", "-x", "+y", "-y")
    if _is_number(value) or (isinstance(value, str) and value.lower() in names):
        return value
    raise _Invalid("must be an angle in degrees or one of " + ", ".join(names))


def _edges(value):
    names = ("right", "top", "left", "bottom")
    if not (
        isinstance(value, list)
        and all(isinstance(v, str) and v in names for v in value)
    ):
        raise _Invalid("must be a list of edges among " + ", ".join(names))
    return list(value)


@dataclass
class _Key:
    check: Callable
    required: bool = False
    default: Any = None


class _Checker:
    """Checks tables against specs and raises errors that name file and key."""

    def __init__(self, name: str):
        self.name = name

    def fail(self, table: str | None, message: str):
        where = f"[{table}] " if table else ""
        raise ScenarioError(f"{self.name}: {where}{message}")

    def table(self, table: str, value, spec: dict[str, _Key]) -> dict:
        if not isinstance(value, dict):
            self.fail(None, f"[{table}] must be a table, got {_show(value)}")
        unknown = [k for k in value if k not in spec]
        if unknown:
            self.fail(
                table,
                f"unknown key {unknown[0]!r} (known keys: {', '.join(spec)})",
            )
        out = {}
        for key, rule in spec.items():
            if key not in value:
                if rule.required:
                    self.fail(table, f"missing required key {key!r}")
                if rule.default is not None:
                    out[key] = copy.deepcopy(rule.default)
                continue
            try:
                out[key] = rule.check(value[key])
            except _Invalid as err:
                self.fail(table, f"{key} {err}, got {_show(value[key])}")
        return out


_SYNTHETIC = ("flat", "slope", "hills")
_DEMS = ("esri_ascii", "netcdf")

_TOP_KEYS = (
    "title",
    "grid",
    "topography",
    "subsidence",
    "time",
    "seams",
    "sources",
    "cover",
    "processes",
    "output",
)

_GRID = {
    "shape": _Key(_shape),
    "spacing": _Key(_positive),
    "xy_of_lower_left": _Key(_pair, default=[0.0, 0.0]),
    "closed_edges": _Key(_edges, default=[]),
}

_TOPOGRAPHY = {
    "flat": {"kind": _Key(_string), "base": _Key(_number, default=0.0)},
    "slope": {
        "kind": _Key(_string),
        "base": _Key(_number, default=0.0),
        "relief": _Key(_number, required=True),
    },
    "hills": {
        "kind": _Key(_string),
        "base": _Key(_number, default=0.0),
        "relief": _Key(_non_negative, required=True),
        "seed": _Key(_integer, default=0),
    },
    "esri_ascii": {"kind": _Key(_string), "file": _Key(_string, required=True)},
    "netcdf": {
        "kind": _Key(_string),
        "file": _Key(_string, required=True),
        "name": _Key(_string, default="topographic__elevation"),
    },
}

_SUBSIDENCE = {
    "cell_height": _Key(_positive, required=True),
    "subsidence_factor": _Key(_fraction, default=1.0),
    "time_constant": _Key(_positive),
    "surface_rule": _Key(_choice("nearest", "linear"), default="nearest"),
}

_TIME = {
    "dt": _Key(_positive, required=True),
    "steps": _Key(_positive_int),
    "end": _Key(_positive),
}

_PLANE = {
    "elevation": _Key(_number, required=True),
    "dip": _Key(_non_negative, required=True),
    "dip_direction": _Key(_number, required=True),
    "x": _Key(_number, default=0.0),
    "y": _Key(_number, default=0.0),
}

_SEAM = {
    "roof_elevation": _Key(lambda v: v, required=True),
    "thickness": _Key(_positive, required=True),
}

_GEOMETRY = {"polygon": _Key(_polygon), "x": _Key(_interval), "y": _Key(_interval)}

_MINED = {
    "seam": _Key(_string),
    "roof_elevation": _Key(lambda v: v),
    "thickness": _Key(_positive),
}

_SOURCES = {
    "panel": {
        **_GEOMETRY,
        **_MINED,
        "start": _Key(_number, default=0.0),
        "end": _Key(_number),
        "extraction_ratio": _Key(_fraction, default=1.0),
    },
    "room_and_pillar": {
        **_GEOMETRY,
        **_MINED,
        "start": _Key(_number, default=0.0),
        "end": _Key(_number),
        "extraction_ratio": _Key(_fraction, required=True),
    },
    "longwall": {
        **_GEOMETRY,
        **_MINED,
        "advance_rate": _Key(_positive, required=True),
        "direction": _Key(_direction, default="east"),
        "start": _Key(_number, default=0.0),
        "extraction_ratio": _Key(_fraction, default=1.0),
    },
    "bedrock_drop": {
        **_GEOMETRY,
        "throw": _Key(_positive, required=True),
        "start": _Key(_number, default=0.0),
        "end": _Key(_number),
        "rate": _Key(_positive),
    },
}

_COVER = {"soil_depth": _Key(_positive), "bedrock_elevation": _Key(_number)}

_OUTPUT = {
    "folder": _Key(_string, default="output"),
    "name": _Key(_string),
    "every": _Key(_positive_int, default=1),
    "maps": _Key(_boolean, default=True),
}

_FLUVIAL = ("FastscapeEroder", "StreamPowerEroder")


def _landlab_component(name):
    from landlab import components

    return getattr(components, name)


def _parameters(cls, exclude=("self", "grid")) -> list[str]:
    return [
        p.name
        for p in inspect.signature(cls.__init__).parameters.values()
        if p.name not in exclude and p.kind is p.POSITIONAL_OR_KEYWORD
    ]


def _plain(value):
    if isinstance(value, (bool, str)) or _is_number(value):
        return value
    raise _Invalid("must be a number, a string or true/false")


@dataclass
class Scenario:
    """A validated scenario.

    Attributes
    ----------
    spec : dict
        The scenario, every key checked and defaults filled in.
    name : str
        Where it came from (the file's name), for messages.
    folder : pathlib.Path
        Folder that relative input paths (DEM files) are taken from.

    Examples
    --------
    :func:`load_scenario` makes one, with every default filled in:

    >>> scenario = load_scenario()
    >>> scenario.name, scenario.steps, scenario.dt
    ('default.toml (embedded)', 10, 1.0)
    >>> scenario.spec["grid"]["shape"], scenario.spec["subsidence"]["cell_height"]
    ([121, 161], 10.0)
    """

    spec: dict
    name: str
    folder: pathlib.Path

    @property
    def steps(self) -> int:
        """Number of time steps."""
        return self.spec["time"]["steps"]

    @property
    def dt(self) -> float:
        """Length of a time step."""
        return self.spec["time"]["dt"]


def load_scenario(scenario: str | os.PathLike | dict | None = None) -> Scenario:
    """Read and validate a scenario, before anything runs.

    Parameters
    ----------
    scenario : path, dict or None
        A TOML file, the same structure as a dict, or None for the embedded
        default.

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        Naming the file and the key: an unknown table or key, a value of the
        wrong type or out of range, a missing required key, a reference to a
        seam that is not declared, a time span that is not a whole number of
        steps...

    Examples
    --------
    >>> load_scenario().steps
    10
    >>> bad = {"grid": {"shape": [50, 50], "spacing": 10.0},
    ...        "topography": {"kind": "flat"},
    ...        "subsidence": {"cell_height": 5.0},
    ...        "time": {"dt": 1.0, "steps": 5},
    ...        "sources": {"panel1": {"type": "panel", "x": [100, 200],
    ...                               "y": [100, 200], "roof_elevation": -50.0,
    ...                               "thickness": -3}}}
    >>> try:
    ...     load_scenario(bad)
    ... except ScenarioError as err:
    ...     print(err)
    <scenario>: [sources.panel1] thickness must be a positive number, got -3
    """
    if scenario is None:
        raw = tomllib.loads(default_scenario_text())
        name, folder = _DEFAULT_NAME, pathlib.Path.cwd()
    elif isinstance(scenario, dict):
        raw = copy.deepcopy(scenario)
        name, folder = "<scenario>", pathlib.Path.cwd()
    else:
        path = pathlib.Path(scenario)
        name, folder = path.name, path.resolve().parent
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as err:
            raise ScenarioError(
                f"{path}: cannot read the scenario ({err.strerror})"
            ) from None
        try:
            raw = tomllib.loads(text)
        except tomllib.TOMLDecodeError as err:
            raise ScenarioError(f"{name}: not valid TOML ({err})") from None
        if isinstance(raw.get("output", {}), dict):
            raw.setdefault("output", {}).setdefault("name", path.stem)
    return Scenario(_validate(raw, _Checker(name)), name, folder)


def _validate(raw: dict, c: _Checker) -> dict:
    unknown = [k for k in raw if k not in _TOP_KEYS]
    if unknown:
        c.fail(None, f"unknown table {unknown[0]!r} (known: {', '.join(_TOP_KEYS)})")
    for key in ("topography", "subsidence", "time"):
        if key not in raw:
            c.fail(None, f"missing required table [{key}]")
    spec: dict[str, Any] = {}
    if "title" in raw:
        if not isinstance(raw["title"], str):
            c.fail(None, f"title must be a string, got {_show(raw['title'])}")
        spec["title"] = raw["title"]

    # topography first: a DEM brings its own grid
    topo = raw["topography"]
    if not isinstance(topo, dict):
        c.fail(None, f"[topography] must be a table, got {_show(topo)}")
    kind = topo.get("kind")
    if kind not in _TOPOGRAPHY:
        c.fail(
            "topography",
            "kind must be one of "
            + ", ".join(_show(k) for k in _TOPOGRAPHY)
            + f", got {_show(kind)}"
            if "kind" in topo
            else "missing required key 'kind'",
        )
    spec["topography"] = c.table("topography", topo, _TOPOGRAPHY[kind])
    grid = raw.get("grid", {})
    if kind in _DEMS:
        if isinstance(grid, dict):
            for key in ("shape", "spacing", "xy_of_lower_left"):
                if key in grid:
                    c.fail("grid", f"{key} comes from the DEM file; remove it")
        spec["grid"] = c.table("grid", grid, {"closed_edges": _GRID["closed_edges"]})
    else:
        if "grid" not in raw:
            c.fail(None, "missing required table [grid]")
        spec["grid"] = c.table("grid", grid, _GRID)
        for key in ("shape", "spacing"):
            if key not in spec["grid"]:
                c.fail("grid", f"missing required key {key!r}")

    spec["subsidence"] = c.table("subsidence", raw["subsidence"], _SUBSIDENCE)
    spec["time"] = time = c.table("time", raw["time"], _TIME)
    if ("steps" in time) == ("end" in time):
        c.fail("time", "give either steps or end (not both)")
    if "end" in time:
        steps = round(time["end"] / time["dt"])
        if steps < 1 or not math.isclose(steps * time["dt"], time["end"], rel_tol=1e-9):
            c.fail(
                "time",
                f"end ({time['end']}) must be a whole number of steps of dt "
                f"({time['dt']})",
            )
        time["steps"] = steps
        del time["end"]

    seams = raw.get("seams", {})
    if not isinstance(seams, dict):
        c.fail(None, f"[seams] must be a table of seams, got {_show(seams)}")
    spec["seams"] = {}
    for name, seam in seams.items():
        where = f"seams.{name}"
        checked = c.table(where, seam, _SEAM)
        checked["roof_elevation"] = _roof(c, where, checked["roof_elevation"])
        spec["seams"][name] = checked

    sources = raw.get("sources", {})
    if not isinstance(sources, dict):
        c.fail(None, f"[sources] must be a table of sources, got {_show(sources)}")
    spec["sources"] = {}
    for name, source in sources.items():
        where = f"sources.{name}"
        if not isinstance(source, dict):
            c.fail(None, f"[{where}] must be a table, got {_show(source)}")
        kind = source.get("type")
        if kind not in _SOURCES:
            c.fail(
                where,
                "type must be one of "
                + ", ".join(_show(k) for k in _SOURCES)
                + f", got {_show(kind)}"
                if "type" in source
                else "missing required key 'type'",
            )
        rest = {k: v for k, v in source.items() if k != "type"}
        checked = c.table(where, rest, _SOURCES[kind])
        if ("polygon" in checked) == ("x" in checked or "y" in checked):
            c.fail(where, "give either polygon or both x and y")
        if "polygon" not in checked and not ("x" in checked and "y" in checked):
            c.fail(where, "give both x and y (or a polygon)")
        if "end" in checked and "rate" in checked:
            c.fail(where, "give either end or rate, not both")
        if "end" in checked and not checked["end"] > checked["start"]:
            c.fail(
                where,
                f"end must be after start ({checked['start']}), got {checked['end']}",
            )
        if kind == "room_and_pillar" and not checked["extraction_ratio"] < 1:
            c.fail(
                where,
                "extraction_ratio must be below 1 (pillars are left), got "
                f'{_show(source["extraction_ratio"])}; use type = "panel"',
            )
        if kind != "bedrock_drop":
            inline = "roof_elevation" in checked or "thickness" in checked
            if "seam" in checked:
                if inline:
                    c.fail(where, "give either seam or roof_elevation and thickness")
                if checked["seam"] not in spec["seams"]:
                    c.fail(
                        where,
                        f"seam {checked['seam']!r} is not declared in [seams] "
                        f"(declared: {', '.join(spec['seams']) or 'none'})",
                    )
            else:
                for key in ("roof_elevation", "thickness"):
                    if key not in checked:
                        c.fail(where, f"missing required key {key!r} (or a seam)")
                checked["roof_elevation"] = _roof(c, where, checked["roof_elevation"])
        spec["sources"][name] = {"type": kind, **checked}

    kinds = {s["type"] for s in spec["sources"].values()}
    if "cover" in raw:
        cover = c.table("cover", raw["cover"], _COVER)
        if len(cover) != 1:
            c.fail("cover", "give exactly one of soil_depth and bedrock_elevation")
        spec["cover"] = cover
        mined = sorted(
            n for n, s in spec["sources"].items() if s["type"] != "bedrock_drop"
        )
        if mined:
            c.fail(
                f"sources.{mined[0]}",
                "a scenario with a [cover] drops bedrock under it; mining sources "
                "are not combined with a cover (the component does not move "
                "bedrock__elevation over a mined seam)",
            )
    elif "bedrock_drop" in kinds:
        name = sorted(
            n for n, s in spec["sources"].items() if s["type"] == "bedrock_drop"
        )
        c.fail(
            f"sources.{name[0]}",
            "a bedrock_drop needs a [cover] table (soil_depth or bedrock_elevation)",
        )

    spec["processes"] = _processes(c, raw.get("processes", {}))
    out = raw.get("output", {})
    spec["output"] = c.table("output", out, _OUTPUT)
    spec["output"].setdefault("name", "scenario")
    return spec


def _roof(c, where, value):
    if _is_number(value):
        return float(value)
    if isinstance(value, dict):
        if "file" in value:
            return c.table(f"{where}.roof_elevation", value, {"file": _Key(_string)})
        return c.table(f"{where}.roof_elevation", value, _PLANE)
    c.fail(
        where,
        "roof_elevation must be a number, a table {elevation, dip, dip_direction} "
        f"or a table {{file}}, got {_show(value)}",
    )


def _processes(c, raw):
    if not isinstance(raw, dict):
        c.fail(None, f"[processes] must be a table, got {_show(raw)}")
    known = ("flow", "fluvial", "diffusion")
    unknown = [k for k in raw if k not in known]
    if unknown:
        c.fail(
            "processes", f"unknown process {unknown[0]!r} (known: {', '.join(known)})"
        )
    out = {}
    if "flow" in raw:
        spec = {
            "flow_director": _Key(_string, default="D8"),
            "depression_finder": _Key(_string),
            "runoff_rate": _Key(_positive),
            "routing": _Key(_choice("D8", "D4")),
        }
        out["flow"] = c.table("processes.flow", raw["flow"], spec)
    if "fluvial" in raw:
        table = raw["fluvial"]
        if not isinstance(table, dict):
            c.fail(None, f"[processes.fluvial] must be a table, got {_show(table)}")
        name = table.get("component", "FastscapeEroder")
        if name not in _FLUVIAL:
            c.fail(
                "processes.fluvial",
                f"component must be one of {', '.join(map(_show, _FLUVIAL))}, got "
                f"{_show(name)}",
            )
        spec = {"component": _Key(_string)}
        for p in _parameters(_landlab_component(name)):
            spec[p] = _Key(_plain)
        out["fluvial"] = c.table("processes.fluvial", table, spec)
        out["fluvial"]["component"] = name
        if "flow" not in raw:
            c.fail("processes.fluvial", "fluvial erosion needs [processes.flow]")
    if "diffusion" in raw:
        spec = {
            p: _Key(_plain) for p in _parameters(_landlab_component("LinearDiffuser"))
        }
        out["diffusion"] = c.table("processes.diffusion", raw["diffusion"], spec)
    return out


# -- building the model ---------------------------------------------------------
def synthetic_topography(
    grid: RasterModelGrid,
    kind: str = "flat",
    base: float = 0.0,
    relief: float = 0.0,
    seed: int = 0,
) -> np.ndarray:
    """Return a synthetic land surface at the grid's nodes.

    Parameters
    ----------
    grid : RasterModelGrid
    kind : {"flat", "hills", "slope"}
        ``"hills"`` is a smooth random landscape of the given relief (peak to
        trough), ``"slope"`` a plane rising ``relief`` across the grid in x.
    base : float
        Lowest elevation.
    relief : float
        Difference between the highest and lowest elevation.
    seed : int
        Seed of the random hills.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 5), xy_spacing=2.0)
    >>> synthetic_topography(grid, "slope", base=10.0, relief=4.0)[:5]
    array([10., 11., 12., 13., 14.])
    """
    if kind == "flat":
        return np.full(grid.number_of_nodes, float(base))
    if kind == "slope":
        x = grid.x_of_node
        span = max(float(x.max() - x.min()), grid.dx)
        return base + relief * (x - x.min()) / span
    if kind == "hills":
        rng = np.random.default_rng(seed)
        x, y = grid.x_of_node, grid.y_of_node
        size = max(float(x.max() - x.min()), float(y.max() - y.min()), grid.dx)
        z = np.zeros(grid.number_of_nodes)
        for _ in range(12):
            k = rng.uniform(1.0, 4.0, 2) * 2 * np.pi / size
            z += (
                rng.uniform(0.5, 1.0)
                * np.sin(k[0] * x + rng.uniform(0, 6.3))
                * np.cos(k[1] * y + rng.uniform(0, 6.3))
            )
        z -= z.min()
        if z.max() > 0:
            z *= relief / z.max()
        return base + z
    raise ValueError(
        f"topography kind must be 'flat', 'hills' or 'slope', got {kind!r}"
    )


@dataclass
class Model:
    """A scenario built and ready to step.

    Attributes
    ----------
    grid : RasterModelGrid
    subsidence : FiniteCellSubsidence
        The subsidence component (a :class:`CoverSubsidence` when the
        scenario has a cover; it then runs the bedrock drops itself).
    schedule : Schedule
        The mining sources.
    drops : list of BedrockDrop
    processes : list of (name, callable(dt))
        The Landlab processes run after the subsidence, in order.
    scenario : Scenario
    time : float
        Model time, advanced by :meth:`step`.
    attrs : dict
        Attributes for the output: the scenario, its sources and the
        component's parameters.

    Examples
    --------
    A 50 m x 30 m panel mined over two years, stepped for three:

    >>> scenario = load_scenario({
    ...     "grid": {"shape": [10, 12], "spacing": 10.0},
    ...     "topography": {"kind": "flat", "base": 100.0},
    ...     "subsidence": {"cell_height": 10.0},
    ...     "time": {"dt": 1.0, "steps": 3},
    ...     "sources": {"p1": {"type": "panel", "x": [30.0, 80.0],
    ...                        "y": [30.0, 60.0], "roof_elevation": 50.0,
    ...                        "thickness": 2.0, "start": 0.0, "end": 2.0}},
    ... })
    >>> model = build_model(scenario)
    >>> for _ in range(scenario.steps):
    ...     model.step()
    >>> model.time, model.subsidence.volume_budget["subsided"]
    (3.0, 3000.0)
    >>> float(model.grid.at_node["topographic__elevation"].min())
    98.6781005859375
    """

    grid: RasterModelGrid
    subsidence: FiniteCellSubsidence
    schedule: Schedule
    drops: list
    processes: list
    scenario: Scenario
    time: float = 0.0
    attrs: dict = field(default_factory=dict)

    def step(self) -> None:
        """Advance the model by one time step.

        The sources queue the voids they open in the step, the subsidence
        component runs, then the Landlab processes, in order.

        Examples
        --------
        >>> scenario = load_scenario({
        ...     "grid": {"shape": [10, 12], "spacing": 10.0},
        ...     "topography": {"kind": "flat", "base": 100.0},
        ...     "subsidence": {"cell_height": 10.0},
        ...     "time": {"dt": 1.0, "steps": 3},
        ...     "sources": {"p1": {"type": "panel", "x": [30.0, 80.0],
        ...                        "y": [30.0, 60.0], "roof_elevation": 50.0,
        ...                        "thickness": 2.0, "start": 0.0, "end": 2.0}},
        ... })
        >>> model = build_model(scenario)
        >>> model.step()
        >>> model.time, model.subsidence.volume_budget["void"]
        (1.0, 1500.0)
        """
        dt = self.scenario.dt
        t0, t1 = self.time, self.time + dt
        self.schedule.add_voids(self.subsidence, t0, t1)
        self.subsidence.run_one_step(dt)
        for _, process in self.processes:
            process(dt)
        if "bedrock__elevation" in self.grid.at_node and self.processes:
            _settle_cover(self.grid)
        self.time = t1


def _settle_cover(grid):
    """After erosion and diffusion, keep ``z = bedrock + soil``.

    The processes act on the land surface only: where they took more than
    the soil, they eroded bedrock, which is lowered to the surface.
    """
    at = grid.at_node
    z, zb = at["topographic__elevation"], at["bedrock__elevation"]
    np.minimum(zb, z, out=zb)
    np.subtract(z, zb, out=at["soil__depth"])


def build_model(scenario: Scenario) -> Model:
    """Build the grid, the components and the sources of a scenario.

    Everything that can go wrong with the scenario goes wrong here, before
    the run starts: a DEM that cannot be read, a seam roof above the land
    surface under its panel, a panel off the grid, a Landlab component that
    rejects its parameters, each a :class:`ScenarioError` naming the key.

    Parameters
    ----------
    scenario : Scenario
        As :func:`load_scenario` returns it.

    Returns
    -------
    Model
        At time 0, ready to :meth:`~Model.step`.

    Raises
    ------
    ScenarioError
        Naming the file and the key.

    Examples
    --------
    >>> spec = {
    ...     "grid": {"shape": [10, 12], "spacing": 10.0},
    ...     "topography": {"kind": "flat", "base": 100.0},
    ...     "subsidence": {"cell_height": 10.0},
    ...     "time": {"dt": 1.0, "steps": 3},
    ...     "sources": {"p1": {"type": "panel", "x": [30.0, 80.0],
    ...                        "y": [30.0, 60.0], "roof_elevation": 50.0,
    ...                        "thickness": 2.0}},
    ... }
    >>> model = build_model(load_scenario(spec))
    >>> model.grid.shape, type(model.subsidence).__name__, model.time
    ((10, 12), 'FiniteCellSubsidence', 0.0)
    >>> spec["sources"]["p1"]["x"] = [500.0, 600.0]
    >>> try:
    ...     build_model(load_scenario(spec))
    ... except ScenarioError as err:
    ...     print(err)
    <scenario>: [sources.p1] the panel lies outside the grid
    """
    c = _Checker(scenario.name)
    spec = scenario.spec
    grid = _build_grid(c, scenario)
    z = grid.at_node["topographic__elevation"]
    sub_kwargs = dict(spec["subsidence"])

    drops = []
    cover = spec.get("cover")
    if cover is not None:
        if "soil_depth" in cover:
            zb = z - cover["soil_depth"]
        else:
            zb = np.full(grid.number_of_nodes, cover["bedrock_elevation"])
            above = zb > z
            if np.any(above):
                c.fail(
                    "cover",
                    f"bedrock_elevation {cover['bedrock_elevation']} lies above the "
                    f"land surface at {np.count_nonzero(above)} node(s) (lowest "
                    f"surface {z.min():.6g})",
                )
        grid.add_field("bedrock__elevation", zb, at="node", clobber=True)
        for name, source in spec["sources"].items():
            where = f"sources.{name}"
            drop = BedrockDrop(
                grid,
                **_geometry(source),
                throw=source["throw"],
                start=source["start"],
                end=source.get("end"),
                rate=source.get("rate"),
            )
            everything = drop.lowering(drop.start, math.nextafter(drop.end, math.inf))
            if not np.any(everything > 0):
                c.fail(where, "the block lies outside the grid")
            drops.append(drop)
    try:
        if cover is not None:
            sub = CoverSubsidence(grid, tectonics=drops, **sub_kwargs)
        else:
            sub = FiniteCellSubsidence(grid, **sub_kwargs)
    except (TypeError, ValueError) as err:
        c.fail("subsidence", str(err))

    seams = {
        n: _seam(c, scenario, grid, f"seams.{n}", n, s)
        for n, s in spec["seams"].items()
    }
    mining = []
    for name, source in spec["sources"].items():
        if source["type"] == "bedrock_drop":
            continue
        where = f"sources.{name}"
        if "seam" in source:
            seam = seams[source["seam"]]
        else:
            seam = _seam(c, scenario, grid, where, name, source)
        mined = _mining_source(name, source, seam)
        total = mined.total(grid)
        opened = total.thickness > 0.0
        if not np.any(opened):
            c.fail(where, "the panel lies outside the grid")
        above = opened & (total.roof_elevation > z)
        if np.any(above):
            node = int(np.flatnonzero(above)[0])
            c.fail(
                where,
                f"the seam's roof lies above the land surface at "
                f"{np.count_nonzero(above)} node(s) under the panel, first at "
                f"x={grid.x_of_node[node]:g}, y={grid.y_of_node[node]:g} "
                f"(roof {total.roof_elevation[node]:.6g} > surface {z[node]:.6g})",
            )
        mining.append(mined)

    processes = _build_processes(c, grid, spec["processes"])
    schedule = Schedule(mining)
    attrs = {
        "title": spec.get("title", "landlab_subsidence scenario run"),
        "scenario_name": scenario.name,
        "scenario": json.dumps(spec, sort_keys=True),
        "sources": json.dumps(schedule.describe() + [d.describe() for d in drops]),
        "cell_height": sub.cell_height,
        "subsidence_factor": sub.subsidence_factor,
        "time_constant": sub.time_constant,
        "surface_rule": sub.surface_rule,
        "dt": scenario.dt,
        "source": f"landlab_subsidence {_version()}",
    }
    return Model(grid, sub, schedule, drops, processes, scenario, attrs=attrs)


def _version():
    return version("landlab-subsidence")


def _build_grid(c, scenario):
    spec = scenario.spec
    topo = spec["topography"]
    kind = topo["kind"]
    if kind in _DEMS:
        grid = _read_dem(c, scenario, topo)
    else:
        g = spec["grid"]
        grid = RasterModelGrid(
            tuple(g["shape"]),
            xy_spacing=g["spacing"],
            xy_of_lower_left=tuple(g["xy_of_lower_left"]),
        )
        values = synthetic_topography(
            grid, **{k: v for k, v in topo.items() if k != "kind"}, kind=kind
        )
        grid.add_field("topographic__elevation", values, at="node")
    edges = spec["grid"].get("closed_edges", [])
    if edges:
        grid.set_closed_boundaries_at_grid_edges(
            *(edge in edges for edge in ("right", "top", "left", "bottom"))
        )
    return grid


def _read_dem(c, scenario, topo):
    path = scenario.folder / topo["file"]
    try:
        if topo["kind"] == "esri_ascii":
            from landlab.io import esri_ascii

            text = path.read_text()
            info = esri_ascii.parse(text, with_data=False)
            grid = esri_ascii.loads(text, at="node", name="topographic__elevation")
            nodata = info.get("nodata_value")
        else:
            from landlab.io.netcdf import read_netcdf

            grid = read_netcdf(str(path), name=topo["name"])
            if topo["name"] != "topographic__elevation":
                grid.add_field(
                    "topographic__elevation",
                    grid.at_node.pop(topo["name"]),
                    at="node",
                )
            nodata = -9999.0
    except Exception as err:  # a reader's own error, whatever it is
        c.fail("topography", f"cannot read {topo['kind']} file {str(path)!r}: {err}")
    z = grid.at_node["topographic__elevation"].astype(float)
    grid.at_node["topographic__elevation"] = z
    bad = ~np.isfinite(z) | ((z == nodata) if nodata is not None else False)
    if np.any(bad):
        c.fail(
            "topography",
            f"file {topo['file']!r} has {np.count_nonzero(bad)} no-data node(s); "
            "the land surface must be known everywhere (fill or crop the DEM)",
        )
    if grid.dx != grid.dy:
        c.fail("topography", f"file {topo['file']!r}: dx ({grid.dx}) != dy ({grid.dy})")
    return grid


def _seam(c, scenario, grid, where, name, spec):
    roof = spec["roof_elevation"]
    try:
        if isinstance(roof, dict) and "file" in roof:
            from landlab.io import esri_ascii

            path = scenario.folder / roof["file"]
            try:
                other = esri_ascii.loads(path.read_text(), name="roof")
            except Exception as err:
                c.fail(where, f"cannot read roof_elevation file {str(path)!r}: {err}")
            if other.shape != grid.shape:
                c.fail(
                    where,
                    f"roof_elevation file {roof['file']!r} has shape {other.shape}, "
                    f"the grid {grid.shape}",
                )
            return Seam(other.at_node["roof"].astype(float), spec["thickness"], name)
        if isinstance(roof, dict):
            return Seam.inclined(
                roof["elevation"],
                roof["dip"],
                roof["dip_direction"],
                spec["thickness"],
                x=roof["x"],
                y=roof["y"],
                name=name,
            )
        return Seam(roof, spec["thickness"], name)
    except ScenarioError:
        raise
    except (TypeError, ValueError) as err:
        c.fail(where, str(err))


def _geometry(source):
    if "polygon" in source:
        return {"polygon": source["polygon"]}
    return {"x": source["x"], "y": source["y"]}


def _mining_source(name, source, seam):
    kind = source["type"]
    common = {
        **_geometry(source),
        "extraction_ratio": source["extraction_ratio"],
        "name": name,
        "start": source["start"],
    }
    if kind == "longwall":
        return Longwall(
            seam,
            advance_rate=source["advance_rate"],
            direction=source["direction"],
            **common,
        )
    cls = Panel if kind == "panel" else RoomAndPillar
    return cls(seam, end=source.get("end"), **common)


def _build_processes(c, grid, spec):
    out = []
    try:
        if "flow" in spec:
            where = "processes.flow"
            from landlab.components import FlowAccumulator

            flow = FlowAccumulator(
                grid, surface="topographic__elevation", **spec["flow"]
            )
            out.append(("flow", lambda dt: flow.run_one_step()))
        if "fluvial" in spec:
            where = "processes.fluvial"
            kwargs = dict(spec["fluvial"])
            cls = _landlab_component(kwargs.pop("component"))
            fluvial = cls(grid, **kwargs)
            out.append(("fluvial", fluvial.run_one_step))
        if "diffusion" in spec:
            where = "processes.diffusion"
            from landlab.components import LinearDiffuser

            diffusion = LinearDiffuser(grid, **spec["diffusion"])
            out.append(("diffusion", diffusion.run_one_step))
    except Exception as err:  # a Landlab component rejecting its parameters
        c.fail(where, f"{type(err).__name__}: {err}")
    return out


# -- running --------------------------------------------------------------------
def run_scenario(
    scenario: str | os.PathLike | dict | Scenario | None = None,
    output: str | pathlib.Path | None = None,
    progress: bool = False,
    callback: Callable | None = None,
) -> xr.Dataset:
    """Run a scenario, write its NetCDF file and PNG maps, return the Dataset.

    Parameters
    ----------
    scenario : path, dict, Scenario or None
        A TOML file, the same structure as a dict, a :class:`Scenario`, or
        None for the embedded default.
    output : path, optional
        Folder to write into, instead of the scenario's own ``[output]
        folder`` (which is taken from the current directory).
    progress : bool
        Show a progress bar over the time loop.
    callback : callable, optional
        Called as ``callback(model, step)`` after every step (``step`` from
        1); an exception it raises stops the run, leaving the file with the
        frames written so far.

    Returns
    -------
    xarray.Dataset
        The frames at every output time (dims ``time``, ``y``, ``x``; the
        first frame is the initial state at time 0), the volume budget as
        ``budget__*`` variables along ``time``, and the scenario, its sources
        and the component's parameters as attributes. It is what the NetCDF
        file holds, loaded into memory.

    Examples
    --------
    A panel mined over two years under a flat surface, as a dict (a TOML
    file with the same tables does the same):

    >>> import tempfile
    >>> scenario = {
    ...     "grid": {"shape": [30, 40], "spacing": 10.0},
    ...     "topography": {"kind": "flat", "base": 100.0},
    ...     "subsidence": {"cell_height": 10.0, "subsidence_factor": 0.9},
    ...     "time": {"dt": 1.0, "steps": 4},
    ...     "sources": {"p1": {"type": "panel", "x": [100.0, 300.0],
    ...                        "y": [100.0, 200.0], "roof_elevation": 20.0,
    ...                        "thickness": 2.0, "start": 0.0, "end": 2.0}},
    ...     "output": {"name": "panel", "maps": False},
    ... }
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     ds = run_scenario(scenario, output=folder)
    >>> ds["topographic__subsidence"].dims
    ('time', 'y', 'x')
    >>> ds.time.values
    array([0., 1., 2., 3., 4.])
    >>> float(ds["budget__void"][-1])
    40000.0
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    model = build_model(scenario)
    spec = scenario.spec["output"]
    folder = pathlib.Path(output if output is not None else spec["folder"])
    path = folder / f"{spec['name']}.nc"
    every = spec["every"]
    steps = scenario.steps

    from tqdm.auto import tqdm

    with NetCDFAppender(path, model.attrs) as out:
        out.append(_frame(model))
        bar = tqdm(
            range(1, steps + 1),
            disable=not progress,
            desc=spec["name"],
            unit="step",
        )
        for step in bar:
            model.step()
            if callback is not None:
                callback(model, step)
            if step % every == 0 or step == steps:
                out.append(_frame(model))
    if spec["maps"]:
        write_maps(model.grid, folder, spec["name"])
    return xr.load_dataset(path)


def _frame(model: Model) -> xr.Dataset:
    """The output at the model's current time (see :func:`output_frame`)."""
    return output_frame(model.grid, model.time, model.subsidence.volume_budget)
