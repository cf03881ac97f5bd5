"""Reading and checking a scenario: the schema of its tables and :func:`load_scenario`.

A scenario (a TOML file, or the same structure as a dict) declares the grid,
the initial topography, the parameters of the subsidence component, the
seams and void sources, an optional cover, the Landlab processes and the
output. The tables, their keys and the types of their values are pydantic
models here; what a value must be beyond its type (a positive thickness, an
extraction ratio in (0, 1], a simple polygon, an end after the start...) is
the business of the constructors of the objects a table makes (``Seam``,
``Panel``, ``Longwall``) and of the components' parameters
(:mod:`landlab_subsidence.components.parameters`), which :func:`load_scenario`
runs, without Landlab. Either way a mistake is a
:class:`ScenarioError` naming the file, the table and the key, raised before
the model is built.
"""

from __future__ import annotations

import copy
import json
import math
import os
import pathlib
import re
import tomllib
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Annotated
from typing import Any
from typing import ClassVar
from typing import Literal

from pydantic import AfterValidator
from pydantic import BaseModel
from pydantic import ConfigDict
from pydantic import Discriminator
from pydantic import Field
from pydantic import Tag
from pydantic import ValidationError
from pydantic import model_validator
from pydantic_core import PydanticCustomError

from landlab_subsidence._checks import MAX_NODES
from landlab_subsidence._checks import MAX_STEPS
from landlab_subsidence._checks import RasterShape
from landlab_subsidence.components.parameters import drop_parameters
from landlab_subsidence.components.parameters import subsidence_parameters
from landlab_subsidence.scenario.default import default_scenario_text
from landlab_subsidence.sources import Longwall
from landlab_subsidence.sources import Panel
from landlab_subsidence.sources import RoomAndPillar
from landlab_subsidence.sources import Seam

__all__ = [
    "MAX_DEPTH",
    "MAX_NODES",
    "MAX_STEPS",
    "Scenario",
    "ScenarioError",
    "load_scenario",
]

_DEFAULT_NAME = "default.toml (embedded)"

# MAX_NODES: a larger ``[grid] shape``, DEM, or ``[topography] spacing``
# resampling a DEM to more, is refused before anything is allocated;
# MAX_STEPS: the most time steps a scenario may take (both in _checks, which
# the BMI shares)

#: How deeply arrays and tables may nest in a scenario (a polygon's vertex,
#: ``[sources.p] polygon[0][1]``, is 4 deep).
MAX_DEPTH = 32


def default_output_name(path) -> str:
    """A scenario file's ``[output] name`` when it gives none: the file's stem,
    or ``"scenario"`` if that is no name (``..toml``'s is ``.``, which was
    refused as an output name the user never set).

    Examples
    --------
    >>> default_output_name("runs/longwall.toml"), default_output_name("..toml")
    ('longwall', 'scenario')
    """
    stem = pathlib.Path(path).stem
    return stem if stem not in ("", ".", "..") else "scenario"


class ScenarioError(ValueError):
    """A scenario is wrong; the message names the file, the table and the key.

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


# -- the schema -----------------------------------------------------------------
# strict: a number is an int or a float (not a bool or a string), and finite
class _Table(BaseModel):
    """A table: its keys are its fields; another key is named with the known ones."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)
    _what: ClassVar[str] = "key"

    @classmethod
    def _known(cls, data: dict) -> list[str] | None:
        return list(cls.model_fields)

    @model_validator(mode="before")
    @classmethod
    def _no_unknown_keys(cls, data):
        known = cls._known(data) if isinstance(data, dict) else None
        unknown = [k for k in data if k not in known] if known is not None else []
        if unknown:
            raise ValueError(
                f"unknown {cls._what} {unknown[0]!r} (known: {', '.join(known)})"
            )
        return data


_Positive = Annotated[float, Field(gt=0)]
_Count = Annotated[int, Field(ge=1)]
_Text = Annotated[str, Field(min_length=1)]
_Pair = Annotated[list[float], Field(min_length=2, max_length=2)]
_Shape = Annotated[list[Annotated[int, Field(ge=3)]], Field(min_length=2, max_length=2)]


def _no_nul(value: str) -> str:
    if "\0" in value:
        raise PydanticCustomError("nul", "must not hold a NUL character")
    return value


# a file's path: GDAL would read it only up to a NUL, another file perhaps
_File = Annotated[_Text, AfterValidator(_no_nul)]


class _Grid(_Table):
    shape: _Shape | None = None
    spacing: _Positive | None = None
    xy_of_lower_left: _Pair = [0.0, 0.0]
    closed_edges: list[Literal["right", "top", "left", "bottom"]] = []
    crs: _Text | None = None  # the grid's projected CRS (checked by scenario_crs)


# Elevations and reliefs in metres, within 10 000 km of the datum: the Earth's
# surface lies within 11 km of it, and far beyond (1e308) a float no longer
# holds a metre of subsidence, nor Landlab's flow routing an outlet
_Elevation = Annotated[float, Field(ge=-1e7, le=1e7)]


class _Flat(_Table):
    kind: Literal["flat"]
    base: _Elevation = 0.0


class _Slope(_Flat):
    kind: Literal["slope"]
    relief: _Elevation


class _Hills(_Flat):
    kind: Literal["hills"]
    relief: Annotated[float, Field(ge=0, le=1e7)]
    seed: Annotated[int, Field(ge=0)] = 0


# a DEM file; crs is the model's CRS (the DEM is reprojected to it if it is in
# another, taken to be in it if it has none); spacing resamples it
class _EsriAscii(_Table):
    kind: Literal["esri_ascii"]
    file: _File
    crs: _Text | None = None
    spacing: _Positive | None = None


class _NetCDF(_EsriAscii):
    kind: Literal["netcdf"]
    name: _Text = "topographic__elevation"


class _Raster(_EsriAscii):
    kind: Literal["raster"]
    band: Annotated[int, Field(ge=1)] = 1


class _Zarr(_EsriAscii):
    kind: Literal["zarr"]
    name: _Text = "topographic__elevation"


# the ranges of these are FiniteCellSubsidence's to check
class _Subsidence(_Table):
    cell_height: float | None = None
    tan_beta: float | None = None
    subsidence_factor: float = 1.0
    time_constant: float | None = None
    surface_rule: str = "continuum"
    horizontal_coefficient: float | None = None
    slope_slip_coefficient: float | None = None
    propagation_angle: float = 90.0
    propagation_direction: float = 0.0
    # theta = 90 - k * dip of a seam whose roof is a plane, towards its dip
    propagation_seam: _Text | None = None
    propagation_k: float | None = None
    # a datum for the lattice (MediumSpec's top and band_floor)
    top: float | None = None
    band_floor: float | None = None

    @model_validator(mode="after")
    def _one_medium(self):
        if self.cell_height is None and self.tan_beta is None:
            raise ValueError("missing required key 'cell_height' (or tan_beta)")
        if self.cell_height is not None and self.tan_beta is not None:
            raise ValueError("give either cell_height or tan_beta, not both")
        if (self.propagation_seam is None) != (self.propagation_k is None):
            raise ValueError("give propagation_seam and propagation_k together")
        if self.propagation_seam is not None and self.propagation_angle != 90.0:
            raise ValueError(
                "give either propagation_angle or propagation_seam and "
                "propagation_k (theta = 90 - k dip)"
            )
        return self


class _Time(_Table):
    dt: _Positive
    steps: Annotated[int, Field(ge=1, le=MAX_STEPS)] | None = None
    end: _Positive | None = None

    @model_validator(mode="after")
    def _whole_steps(self):
        if (self.steps is None) == (self.end is None):
            raise ValueError("give either steps or end (not both)")
        if self.end is not None:
            ratio = self.end / self.dt
            if math.isfinite(ratio) and ratio > MAX_STEPS + 0.5:
                raise ValueError(
                    f"end ({self.end}) is {ratio:.3g} steps of dt ({self.dt}); a "
                    f"scenario takes at most {MAX_STEPS:.0e} steps"
                )
            steps = round(ratio) if math.isfinite(ratio) else 0
            if steps < 1 or not math.isclose(steps * self.dt, self.end, rel_tol=1e-9):
                raise ValueError(
                    f"end ({self.end}) must be a whole number of steps of dt "
                    f"({self.dt})"
                )
            self.steps, self.end = steps, None
        return self


class _Plane(_Table):
    elevation: float
    dip: float
    dip_direction: float
    x: float = 0.0
    y: float = 0.0


class _RoofFile(_Table):
    file: _File


def _roof_kind(value) -> str | None:
    if isinstance(value, _RoofFile) or (isinstance(value, dict) and "file" in value):
        return "roof file"
    if isinstance(value, (dict, _Plane)):  # a dict validating, a model dumping
        return "plane"
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return "number"
    return None


_Roof = Annotated[
    Annotated[float, Tag("number")]
    | Annotated[_Plane, Tag("plane")]
    | Annotated[_RoofFile, Tag("roof file")],
    Discriminator(
        _roof_kind,
        custom_error_type="roof",
        custom_error_message="Input should be a number, a table {elevation, dip, "
        "dip_direction} or a table {file}",
    ),
]


# the ranges of these, the thickness's, the geometry's (x, y or polygon, low <
# high, a simple polygon), end after start... are the sources' to check
class _Seam(_Table):
    roof_elevation: _Roof
    thickness: float


class _Geometry(_Table):
    type: str  # a Literal in each kind of source
    polygon: Annotated[list[_Pair], Field(min_length=3)] | None = None
    x: _Pair | None = None
    y: _Pair | None = None


class _Mined(_Geometry):
    seam: _Text | None = None
    roof_elevation: _Roof | None = None
    thickness: float | None = None
    start: float = 0.0
    extraction_ratio: float = 1.0
    inflection_offset: float = 0.0

    @model_validator(mode="after")
    def _a_seam(self):
        own = self.roof_elevation is not None or self.thickness is not None
        if self.seam is not None and own:
            raise ValueError("give either seam or roof_elevation and thickness")
        for key in ("roof_elevation", "thickness") if self.seam is None else ():
            if getattr(self, key) is None:
                raise ValueError(f"missing required key {key!r} (or a seam)")
        return self


class _Panel(_Mined):
    type: Literal["panel"]
    end: float | None = None


class _RoomAndPillar(_Panel):
    type: Literal["room_and_pillar"]
    extraction_ratio: float


#: A longwall's direction of advance where its table gives none (Longwall's).
LONGWALL_DIRECTION = "east"


class _Longwall(_Mined):
    type: Literal["longwall"]
    advance_rate: float
    direction: Any = LONGWALL_DIRECTION  # an angle or a name


class _BedrockDrop(_Geometry):
    type: Literal["bedrock_drop"]
    throw: float
    start: float = 0.0
    end: float | None = None
    rate: float | None = None

    @model_validator(mode="after")
    def _an_outline(self):
        # (BedrockDrop(grid) alone drops half the grid: a scenario says where)
        if self.polygon is None and (self.x is None or self.y is None):
            raise ValueError("give a polygon, or x and y of a rectangle")
        return self


_Source = Annotated[
    _Panel | _RoomAndPillar | _Longwall | _BedrockDrop, Field(discriminator="type")
]
_KINDS = {
    "panel": _Panel,
    "room_and_pillar": _RoomAndPillar,
    "longwall": _Longwall,
    "bedrock_drop": _BedrockDrop,
}


class _Plan(_Table):
    """The keys of a source whose outlines come from a GIS file."""

    file: _File
    layer: _Text | Annotated[int, Field(ge=0)] | None = None
    name_field: _Text | None = None
    attributes: dict[str, _Text] = {}


_PLAN_KEYS = tuple(_Plan.model_fields)


class _Cover(_Table):
    soil_depth: _Positive | None = None
    bedrock_elevation: float | None = None

    @model_validator(mode="after")
    def _one(self):
        if (self.soil_depth is None) == (self.bedrock_elevation is None):
            raise ValueError("give exactly one of soil_depth and bedrock_elevation")
        return self


def _plain(value):
    if isinstance(value, (bool, str)) or (
        isinstance(value, (int, float)) and math.isfinite(value)
    ):
        return value
    raise PydanticCustomError(
        "plain", "Input should be a number, a string or true/false"
    )


class _Flow(_Table):
    flow_director: _Text = "D8"
    depression_finder: _Text | None = None
    runoff_rate: _Positive | None = None
    routing: Literal["D8", "D4"] | None = None


class _Landlab(_Table):
    """The parameters of a Landlab component: the names in its signature."""

    model_config = ConfigDict(extra="allow")
    __pydantic_extra__: dict[str, Annotated[Any, AfterValidator(_plain)]]

    @classmethod
    def _component(cls, data: dict) -> str | None:
        return "LinearDiffuser"

    @classmethod
    def _known(cls, data):
        name = cls._component(data)
        if name is None:  # not a component we run: its key says so
            return None
        # from a cache of Landlab's signatures (Landlab imported only without it)
        from landlab_subsidence.scenario.landlab_cache import landlab_parameters

        return [*cls.model_fields] + landlab_parameters(name)


_FLUVIAL = ("FastscapeEroder", "StreamPowerEroder")


class _Fluvial(_Landlab):
    component: Literal[_FLUVIAL] = "FastscapeEroder"

    @classmethod
    def _component(cls, data):
        name = data.get("component", "FastscapeEroder")
        return name if name in _FLUVIAL else None


class _Processes(_Table):
    _what: ClassVar[str] = "process"
    flow: _Flow | None = None
    fluvial: _Fluvial | None = None
    diffusion: _Landlab | None = None

    @model_validator(mode="after")
    def _flow_first(self):
        if self.fluvial is not None and self.flow is None:
            raise ValueError("fluvial erosion needs [processes.flow]")
        return self


def name_problem(name: str) -> str | None:
    """Why ``name`` is not a plain file name (a path, ``..``, a NUL...), or None.

    A run's files are ``<name>.nc``, ``<name>_<kind>.png``... inside its
    output folder: a name that is a path would put them outside it.

    Examples
    --------
    >>> name_problem("panel_2"), name_problem("../victim")
    (None, "it holds a folder separator '/'")
    >>> name_problem("/tmp/victim")
    'it is an absolute path'
    """
    if not name.strip():
        return "it is empty"
    if "\0" in name:
        return "it holds a NUL character"
    if (
        pathlib.PurePosixPath(name).is_absolute()
        or pathlib.PureWindowsPath(name).anchor
    ):
        return "it is an absolute path"
    for separator in ("/", "\\"):
        if separator in name:
            return f"it holds a folder separator {separator!r}"
    if name in (".", ".."):
        return f"it is {name!r}"
    return None


def _plain_name(value: str) -> str:
    problem = name_problem(value)
    if problem is not None:
        raise PydanticCustomError(
            "plain_name",
            "must be a name, not a path ({problem})",
            {"problem": problem},
        )
    return value


class _Output(_Table):
    folder: Annotated[_Text, AfterValidator(_no_nul)] = "output"
    name: Annotated[_Text, AfterValidator(_plain_name)] = "scenario"
    every: _Count = 1
    maps: bool = True
    gis: bool = True
    contours: Annotated[list[_Positive], Field(min_length=1)] | None = None


class _Scenario(_Table):
    _what: ClassVar[str] = "table"
    title: str | None = None
    grid: _Grid | None = None
    topography: Annotated[
        _Flat | _Slope | _Hills | _EsriAscii | _NetCDF | _Raster | _Zarr,
        Field(discriminator="kind"),
    ]
    subsidence: _Subsidence
    time: _Time
    seams: dict[str, _Seam] = {}
    sources: dict[str, _Source] = {}
    cover: _Cover | None = None
    processes: _Processes = _Processes()
    output: _Output = _Output()


# -- the messages ------------------------------------------------------------------
def _show(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    try:
        return json.dumps(value)
    except (TypeError, ValueError):
        return repr(value)


def _describe(error: dict, raw: dict) -> str:
    """``[table] key: what is wrong, got value`` for an error pydantic found."""
    kind, ctx, value = error["type"], error.get("ctx", {}), error.get("input")
    loc = error["loc"]
    # the parts of loc that are keys of the data (not the tags of a union; a
    # missing key is in loc only)
    parts, data = [], raw
    for k, part in enumerate(loc):
        if isinstance(data, dict) and part in data:
            data = data[part]
        elif isinstance(data, list) and isinstance(part, int):
            data = data[part]
        elif not (kind == "missing" and k == len(loc) - 1):
            continue
        parts.append(part)
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        return f"[{_dotted(parts)}] must be a table, got {_show(value)}"
    if kind in ("value_error", "union_tag_invalid", "union_tag_not_found"):
        n = len(parts)  # a rule of the table at loc
    else:  # the key is the last name in loc, with the indices after it
        n = max((k for k, p in enumerate(parts) if isinstance(p, str)), default=0)
    table, key = _dotted(parts[:n]), _dotted(parts[n:])
    where = f"[{table}] " if table else ""
    if kind == "missing":
        if not table:
            return f"missing required table [{key}]"
        return f"{where}missing required key {key!r}"
    if kind.startswith("union_tag"):
        key = ctx["discriminator"].strip("'")
        if kind == "union_tag_not_found":
            return f"{where}missing required key {key!r}"
        message = f"Input should be one of {ctx['expected_tags']}"
        return f"{where}{key}: {message}, got {_show(data.get(key))}"
    message = str(ctx["error"]) if kind == "value_error" else error["msg"]
    if not key:
        return f"{where}{message}"
    return f"{where}{key}: {message}, got {_show(value)}"


def _dotted(parts) -> str:
    out = ""
    for part in parts:
        out += f"[{part}]" if isinstance(part, int) else f".{part}" if out else part
    return out


@contextmanager
def reported(name: str, table: str):
    """Report a constructor's TypeError or ValueError as a :class:`ScenarioError`.

    The message is the constructor's, less the object it starts with
    (``panel 'p1'``: the table names it), after the file's and the table's
    names.

    Examples
    --------
    >>> from landlab_subsidence.sources import Seam
    >>> try:
    ...     with reported("my.toml", "seams.main"):
    ...         Seam(-50.0, -2.0, name="main")
    ... except ScenarioError as err:
    ...     print(err)
    my.toml: [seams.main] thickness must be positive, got -2.0
    """
    try:
        yield
    except ScenarioError:
        raise
    except (TypeError, ValueError) as err:
        message = re.sub(r"^\w+ '[^']*':? ", "", one_line(str(err)))
        raise ScenarioError(f"{name}: [{table}] {message}") from None


def one_line(message: str) -> str:
    """``message`` on one line: a reader's (Landlab's, xarray's) may hold
    line breaks, and an error of the package is one line.

    Examples
    --------
    >>> one_line("not valid:\\n['a', 'b']\\n")
    "not valid: ['a', 'b']"
    """
    return " ".join(message.split())


def fail(name: str, table: str | None, message: str):
    """Raise a :class:`ScenarioError`: ``<name>: [<table>] <message>``.

    Examples
    --------
    >>> fail("my.toml", "grid", "too big")
    Traceback (most recent call last):
    ...
    landlab_subsidence.scenario.schema.ScenarioError: my.toml: [grid] too big
    """
    # from None: called while handling a reader's error, the message is
    # the whole story (no chained traceback from inside numpy or GDAL)
    message = one_line(message)
    raise ScenarioError(
        f"{name}: [{table}] {message}" if table else f"{name}: {message}"
    ) from None


# -- the objects the tables make ----------------------------------------------------
def make_seam(name: str, table: dict, file_roof=0.0) -> Seam:
    """The :class:`Seam` of a seam's table (or of a source's own roof and thickness).

    ``file_roof`` is the roof read from the table's file, if it names one (a
    placeholder while the scenario is checked).

    Examples
    --------
    >>> seam = make_seam("main", {"roof_elevation": -80.0, "thickness": 2.0})
    >>> seam.describe()
    {'name': 'main', 'roof_elevation': -80.0, 'thickness': 2.0}
    """
    roof = table["roof_elevation"]
    if isinstance(roof, dict) and "file" not in roof:
        return Seam.inclined(**roof, thickness=table["thickness"], name=name)
    roof = file_roof if isinstance(roof, dict) else roof
    return Seam(roof, table["thickness"], name)


def _geometry(table: dict) -> dict:
    return {k: table[k] for k in ("polygon", "x", "y") if k in table}


def make_source(name: str, table: dict, seam: Seam):
    """The mining source (Panel, RoomAndPillar or Longwall) of a source's table.

    Examples
    --------
    >>> table = {"type": "panel", "x": [0.0, 50.0], "y": [0.0, 20.0],
    ...          "start": 0.0, "end": 2.0, "extraction_ratio": 1.0}
    >>> panel = make_source("p1", table, Seam(-50.0, 2.0))
    >>> panel.name, panel.area, panel.end
    ('p1', 1000.0, 2.0)
    """
    kind = table["type"]
    common = dict(
        _geometry(table),
        extraction_ratio=table["extraction_ratio"],
        name=name,
        start=table["start"],
        inflection_offset=table.get("inflection_offset", 0.0),
    )
    if kind == "longwall":
        return Longwall(
            seam,
            advance_rate=table["advance_rate"],
            # the schema's default, also for a table that was never checked
            direction=table.get("direction", LONGWALL_DIRECTION),
            **common,
        )
    cls = Panel if kind == "panel" else RoomAndPillar
    return cls(seam, end=table.get("end"), **common)


def make_drop(grid, table: dict):
    """The :class:`~landlab_subsidence.components.BedrockDrop` of a
    ``bedrock_drop`` source's table.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> _ = grid.add_zeros("bedrock__elevation", at="node")
    >>> make_drop(grid, {"x": [10.0, 50.0], "y": [-5.0, 25.0], "throw": 2.0,
    ...                  "start": 0.0}).throw
    2.0
    """
    from landlab_subsidence.components.tectonics import BedrockDrop

    return BedrockDrop(grid, **drop_keys(table))


def drop_keys(table: dict) -> dict:
    """The ``BedrockDrop`` (and
    :func:`~landlab_subsidence.components.parameters.drop_parameters`) keys of a
    ``bedrock_drop`` source's table.

    Examples
    --------
    >>> drop_keys({"type": "bedrock_drop", "x": [0.0, 5.0], "y": [0.0, 5.0],
    ...            "throw": 2.0, "start": 0.0})
    {'x': [0.0, 5.0], 'y': [0.0, 5.0], 'throw': 2.0, 'start': 0.0, 'end': None, \
'rate': None}
    """
    return {
        **_geometry(table),
        "throw": table["throw"],
        "start": table["start"],
        "end": table.get("end"),
        "rate": table.get("rate"),
    }


# -- reading and checking ------------------------------------------------------------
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


def load_scenario(
    scenario: str | os.PathLike | dict | None = None,
    *,
    name: str | None = None,
    folder: str | os.PathLike | None = None,
) -> Scenario:
    """Read and validate a scenario, before anything runs.

    Parameters
    ----------
    scenario : path, dict or None
        A TOML file, the same structure as a dict, or None for the embedded
        default.
    name : str, optional
        For a dict: the name its messages give (``<scenario>`` by default),
        say the file it was read from.
    folder : path, optional
        For a dict: the folder its relative paths (DEMs, plans) are taken
        from (the current directory by default).

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        Naming the file, the table and the key: an unknown table or key, a
        value of the wrong type or out of range, a missing required key, a
        reference to a seam that is not declared, a time span that is not a
        whole number of steps, a grid of more than :data:`MAX_NODES` (10^8)
        nodes or more than :data:`MAX_STEPS` (10^7) steps (refused before
        anything is allocated), a file that is not UTF-8, arrays or tables
        nested more than :data:`MAX_DEPTH` deep, a NUL in a file's path...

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
    <scenario>: [sources.panel1] thickness must be positive, got -3.0
    >>> bad["sources"]["panel1"].update(thickness=3.0, x="wide")
    >>> try:
    ...     load_scenario(bad)
    ... except ScenarioError as err:
    ...     print(err)
    <scenario>: [sources.panel1] x: Input should be a valid list, got "wide"
    """
    if scenario is None:
        raw = tomllib.loads(default_scenario_text())
        raw["output"].setdefault("name", "default")
        name, folder = _DEFAULT_NAME, pathlib.Path.cwd()
    elif isinstance(scenario, dict):
        name = "<scenario>" if name is None else str(name)
        folder = pathlib.Path.cwd() if folder is None else pathlib.Path(folder)
        _check_depth(name, scenario)
        raw = copy.deepcopy(scenario)
    else:
        path = pathlib.Path(scenario)
        name, folder = path.name, path.resolve().parent
        from landlab_subsidence._checks import regular_file

        try:
            regular_file(path, "the scenario")  # a FIFO blocks, /dev/zero never ends
        except ValueError as err:
            raise ScenarioError(f"{name}: {err}") from None
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as err:
            raise ScenarioError(
                f"{path}: cannot read the scenario ({err.strerror})"
            ) from None
        except UnicodeDecodeError as err:
            line = path.read_bytes()[: err.start].count(b"\n") + 1
            raise ScenarioError(
                f"{name}: not UTF-8 text (byte 0x{err.object[err.start]:02x} on "
                f"line {line}); TOML files are UTF-8: save it as UTF-8"
            ) from None
        try:
            raw = tomllib.loads(text)
        except tomllib.TOMLDecodeError as err:
            raise ScenarioError(f"{name}: not valid TOML ({err})") from None
        except RecursionError:
            raise ScenarioError(
                f"{name}: not valid TOML (arrays or tables nested too deeply; a "
                f"scenario nests at most {MAX_DEPTH} deep)"
            ) from None
        _check_depth(name, raw)
        if isinstance(raw.get("output", {}), dict):
            raw.setdefault("output", {}).setdefault("name", default_output_name(path))
    _expand_plans(name, raw, folder)
    try:
        model = _Scenario.model_validate(raw)
    except ValidationError as err:
        fail(name, None, _describe(err.errors()[0], raw))
    spec = model.model_dump(exclude_none=True)
    _check_across_tables(name, model, spec)
    _check_constructors(name, spec)
    return Scenario(spec, name, folder)


def _check_depth(name: str, raw) -> None:
    """Refuse arrays or tables nested more than :data:`MAX_DEPTH` deep (a
    list holding itself among them), naming the key; without recursion of
    its own, before pydantic or ``copy.deepcopy`` recurse into them.

    Examples
    --------
    >>> deep = []
    >>> for _ in range(40):
    ...     deep = [deep]
    >>> _check_depth("my.toml", {"title": "x", "output": {"name": deep}})
    Traceback (most recent call last):
    ...
    landlab_subsidence.scenario.schema.ScenarioError: my.toml: [output] name: \
arrays or tables nested more than 32 deep
    """
    stack = [((), raw, 0)]
    while stack:
        where, value, depth = stack.pop()
        if not isinstance(value, dict | list | tuple):
            continue
        if depth > MAX_DEPTH:
            names = [p for p in where if isinstance(p, str)]
            table = ".".join(names[:-1]) or None
            key = names[-1] if names else "the scenario"
            fail(
                name,
                table,
                f"{key}: arrays or tables nested more than {MAX_DEPTH} deep",
            )
        items = value.items() if isinstance(value, dict) else enumerate(value)
        for k, v in items:
            if isinstance(v, dict | list | tuple):
                stack.append(((*where, k), v, depth + 1))


def _check_nodes(name: str, table: str, key: str, shape, what: str) -> None:
    """Refuse a grid of more than :data:`MAX_NODES` nodes, before it is made."""
    rows, columns = (int(n) for n in shape)
    if rows * columns > MAX_NODES:
        fail(
            name,
            table,
            f"{key}: {what} would have {rows:.9g} x {columns:.9g} = "
            f"{rows * columns:.3g} "
            f"nodes; a scenario's grid takes at most {MAX_NODES:.0e}",
        )


def _check_across_tables(name: str, model: _Scenario, spec: dict) -> None:
    """The rules that join tables; fills in the grid of a DEM."""
    if model.topography.kind in DEM_KINDS:
        given = model.grid.model_fields_set if model.grid is not None else ()
        for key in ("shape", "spacing", "xy_of_lower_left"):
            if key in given:
                fail(name, "grid", f"{key} comes from the DEM file; remove it")
        grid = spec.get("grid", {})
        spec["grid"] = {k: grid[k] for k in ("closed_edges", "crs") if k in grid} | {
            "closed_edges": grid.get("closed_edges", [])
        }
        if "crs" in spec["topography"]:
            spec["topography"]["crs"] = _projected_crs(name, spec["topography"]["crs"])
    elif model.grid is None:
        fail(name, None, "missing required table [grid]")
    else:
        for key in ("shape", "spacing"):
            if key not in spec["grid"]:
                fail(name, "grid", f"missing required key {key!r}")
        _check_nodes(name, "grid", "shape", spec["grid"]["shape"], "the grid")
    # [grid] crs (the DEM's own [topography] crs is checked above)
    scenario_crs(spec, name)
    seams, sources = spec["seams"], spec["sources"]
    for source, table in sources.items():
        if "seam" in table and table["seam"] not in seams:
            fail(
                name,
                f"sources.{source}",
                f"seam {table['seam']!r} is not declared in [seams] "
                f"(declared: {', '.join(seams) or 'none'})",
            )
    mined = sorted(n for n, s in sources.items() if s["type"] != "bedrock_drop")
    drops = sorted(n for n, s in sources.items() if s["type"] == "bedrock_drop")
    if "cover" in spec and mined:
        fail(
            name,
            f"sources.{mined[0]}",
            "a scenario with a [cover] drops bedrock under it; mining sources are "
            "not combined with a cover (the component does not move "
            "bedrock__elevation over a mined seam)",
        )
    if "cover" not in spec and drops:
        fail(
            name,
            f"sources.{drops[0]}",
            "a bedrock_drop needs a [cover] table (soil_depth or bedrock_elevation)",
        )


#: The kinds of topography read from a file.
DEM_KINDS = ("esri_ascii", "netcdf", "raster", "zarr")


def _projected_crs(name: str, text: str) -> str:
    """The ``[topography] crs`` a scenario names, checked (:func:`_checked_crs`)."""
    _checked_crs(name, "topography", text)
    return text


def _checked_crs(name: str, table: str, value):
    """The CRS ``[table] crs`` names, or a ScenarioError naming it: it must be
    text, a CRS pyproj knows, and projected in metres (:func:`projected_problem`).
    """
    from pyproj import CRS
    from pyproj.exceptions import CRSError

    if not isinstance(value, str) or not value:
        fail(
            name,
            table,
            f'crs: Input should be a CRS as text (e.g. "EPSG:32633"), got '
            f"{_show(value)}",
        )
    try:
        crs = CRS.from_user_input(value)
    except CRSError as err:
        fail(name, table, f"crs: not a CRS pyproj knows ({err}), got {_show(value)}")
    problem = projected_problem(crs)
    if problem:
        fail(name, table, f"crs: {crs.name} {problem}, got {_show(value)}")
    return crs


def projected_problem(crs) -> str | None:
    """Why a CRS cannot be the model's (None if it can): it must be projected,
    in metres (the lattice's plates, the damage categories' thresholds).

    Examples
    --------
    >>> projected_problem("EPSG:32613") is None
    True
    >>> projected_problem("EPSG:4326")
    'is geographic (degrees); the model needs a projected CRS in metres'
    """
    from pyproj import CRS

    crs = CRS.from_user_input(crs)
    if not crs.is_projected:
        kind = "geographic (degrees)" if crs.is_geographic else "not projected"
        return f"is {kind}; the model needs a projected CRS in metres"
    units = {axis.unit_name for axis in crs.axis_info}
    if units - {"metre", "meter"}:
        return (
            f"is in {', '.join(sorted(units))}; the model needs a projected CRS in "
            "metres"
        )
    return None


def _check_constructors(name: str, spec: dict) -> None:
    """Run the checks of the objects' constructors, without Landlab: the
    component's parameters, the seams, the sources (a drop's on a 3 x 3
    probe raster's nodes)."""
    with reported(name, "subsidence"):
        # (a seam's dip becomes the angle of propagation when the model is
        # built; a datum is the medium's, checked against the DEM)
        keys = {
            k: v
            for k, v in spec["subsidence"].items()
            if k not in ("propagation_seam", "propagation_k", "top", "band_floor")
        }
        subsidence_parameters(**keys)
    seams = {}
    for seam, table in spec["seams"].items():
        with reported(name, f"seams.{seam}"):
            seams[seam] = make_seam(seam, table)
    for source, table in spec["sources"].items():
        with reported(name, f"sources.{source}"):
            if table["type"] == "bedrock_drop":
                drop_parameters(_PROBE, **drop_keys(table))
            else:
                seam = seams.get(table.get("seam")) or make_seam(source, table)
                make_source(source, table, seam)


#: The nodes a drop's parameters are checked on (a scenario's drop has an
#: outline of its own: only the default block is the grid's).
_PROBE = RasterShape((3, 3))


# -- coordinates and plans from GIS files ------------------------------------------
def scenario_crs(raw: dict, name: str = "<scenario>"):
    """The projected CRS of the scenario's grid, or None if it names none.

    It is ``[topography] crs`` if the topography table has one, else
    ``[grid] crs``. Plans drawn in another CRS are reprojected to it, or,
    where the scenario names none, to the CRS its DEM file declares.

    Parameters
    ----------
    raw : dict
        The scenario's tables (as read, or checked).
    name : str
        The scenario's name, for messages.

    Returns
    -------
    pyproj.CRS or None

    Raises
    ------
    ScenarioError
        Naming the table, if the CRS is not text, not one pyproj knows, or
        not projected in metres (the grid's coordinates are lengths).

    Examples
    --------
    >>> scenario_crs({"grid": {"crs": "EPSG:32633"}}).name
    'WGS 84 / UTM zone 33N'
    >>> scenario_crs({"grid": {"shape": [5, 5]}}) is None
    True
    >>> scenario_crs({"grid": {"crs": "EPSG:4326"}}, "my.toml")
    Traceback (most recent call last):
    ...
    landlab_subsidence.scenario.schema.ScenarioError: my.toml: [grid] crs: WGS 84 \
is geographic (degrees); the model needs a projected CRS in metres, got \
"EPSG:4326"
    """
    for table in ("topography", "grid"):
        values = raw.get(table)
        if isinstance(values, dict) and values.get("crs") is not None:
            return _checked_crs(name, table, values["crs"])
    return None


def _declared_dem_crs(raw: dict, folder: pathlib.Path):
    """The CRS the scenario's DEM file declares (None if it is no DEM, has no
    CRS or cannot be read: reading it for the grid reports that)."""
    topo = raw.get("topography")
    if not isinstance(topo, dict) or topo.get("kind") not in DEM_KINDS:
        return None
    file, variable = topo.get("file"), topo.get("name", "topographic__elevation")
    if not isinstance(file, str) or not isinstance(variable, str):
        return None
    from landlab_subsidence.io.raster import dem_crs

    try:
        return dem_crs(topo["kind"], folder / file, variable)
    except Exception:  # a reader's own error: the grid's reading names it
        return None


def _expand_plans(name: str, raw: dict, folder: pathlib.Path) -> None:
    """Replace each source with a ``file`` by one source per polygon of the file.

    The source's other keys are the same for every polygon; those its
    ``attributes`` table names come from each feature's columns. The
    sources made are named ``<source>[<label>]``, the label being the
    feature's value of ``name_field`` or its place in the file (from 0), and
    ``:<part>`` after it for the parts of a multipolygon.
    """
    sources = raw.get("sources")
    if not isinstance(sources, dict) or not any(
        isinstance(t, dict) and "file" in t for t in sources.values()
    ):
        return
    from landlab_subsidence.io.plans import read_plan

    crs = scenario_crs(raw, name)
    if crs is None:
        crs = _declared_dem_crs(raw, folder)
    expanded = {}
    for key, table in sources.items():
        if not (isinstance(table, dict) and "file" in table):
            expanded[key] = table
            continue
        expanded.update(_plan_sources(name, key, table, folder, crs, read_plan))
    raw["sources"] = expanded


def _plan_sources(name, key, table, folder, crs, read_plan) -> dict:
    where = f"sources.{key}"
    given = {k: table[k] for k in _PLAN_KEYS if k in table}
    try:
        plan = _Plan.model_validate(given)
    except ValidationError as err:
        error = err.errors()[0]
        error = dict(error, loc=("sources", key, *error["loc"]))
        fail(name, None, _describe(error, {"sources": {key: given}}))
    for geometry in ("polygon", "x", "y"):
        if geometry in table:
            fail(name, where, f"give file or {geometry}, not both")
    kind = table.get("type")
    model = _KINDS.get(kind) if isinstance(kind, str) else None
    if model is not None:
        allowed = [
            k for k in model.model_fields if k not in ("type", "polygon", "x", "y")
        ]
        for source_key in plan.attributes:
            if source_key not in allowed:
                fail(
                    name,
                    where,
                    f"attributes: {source_key!r} is not a key of a {kind} "
                    f"(known: {', '.join(allowed)})",
                )
            if source_key in table:
                fail(
                    name,
                    where,
                    f"give {source_key} or attributes.{source_key}, not both",
                )
    try:
        features, columns = read_plan(folder / plan.file, plan.layer, crs)
    except ValueError as err:
        fail(name, where, f"file {plan.file!r}: {err}")
    wanted = dict(plan.attributes)
    if plan.name_field is not None:
        wanted["name_field"] = plan.name_field
    for source_key, column in wanted.items():
        if column not in columns:
            what = (
                "name_field"
                if source_key == "name_field"
                else f"attributes.{source_key}"
            )
            fail(
                name,
                where,
                f"{what}: file {plan.file!r} has no column {column!r} (its columns: "
                f"{', '.join(columns) or 'none'})",
            )
    if not features:
        fail(name, where, f"file {plan.file!r} has no features")
    common = {k: v for k, v in table.items() if k not in _PLAN_KEYS}
    out = {}
    for feature in features:
        label = str(feature.index)
        if plan.name_field is not None:
            label = str(feature.attributes[plan.name_field])
        for part, outline in enumerate(feature.outlines):
            source = (
                f"{key}[{label}]"
                if len(feature.outlines) == 1
                else (f"{key}[{label}:{part}]")
            )
            if source in out:
                fail(
                    name,
                    where,
                    f"name_field: two features of {plan.file!r} are named {label!r}",
                )
            values = dict(common, polygon=outline.tolist())
            for source_key, column in plan.attributes.items():
                value = feature.attributes[column]
                if value is None:
                    fail(
                        name,
                        where,
                        f"attributes.{source_key}: feature {label} of {plan.file!r} "
                        f"has no value in column {column!r}",
                    )
                values[source_key] = value
            out[source] = values
    return out
