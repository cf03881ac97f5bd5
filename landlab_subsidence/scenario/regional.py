"""A scenario's subsidence at its end over a regional grid, chunk by chunk on Dask.

:func:`run_regional` (``landlab-subsidence regional``) computes what a
scenario's sources do to the land surface by its end time with the chunked
engine (:func:`~landlab_subsidence.datasets.chunked.chunked_propagate`) on a
Dask cluster, so that no process holds the grid: the DEM is read by chunk
(a GeoTIFF through rioxarray, a Zarr store through xarray), each chunk's
voids are made by the sources on that chunk's nodes alone, and the result
is written band by band into ``<name>.zarr`` (resumable band by band), then
a Cloud-Optimized GeoTIFF, a map drawn from its overviews and the volume
budget.

Every void the sources open by the end time meets the land surface as it
stood before mining, and with a ``time_constant`` the void opened in each
step is weighted by the share of it Knothe's time function has brought to
the surface by the end, as
:meth:`~landlab_subsidence.components.subsidence.FiniteCellSubsidence.run_one_step`
applies it step by step. With panels opened at once in the first step this
is ``run``'s result to round-off; where voids open over several steps,
``run`` has the later ones climb under the ground the earlier ones lowered,
and the two differ by that.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import pathlib
import shutil
from collections.abc import Callable

import numpy as np
from landlab import RasterModelGrid

from landlab_subsidence.engine.timing import knothe_fraction
from landlab_subsidence.fields import FIELDS
from landlab_subsidence.progress import bar_class
from landlab_subsidence.scenario.build import _build_grid
from landlab_subsidence.scenario.build import _with_datum
from landlab_subsidence.scenario.check import _datum_keys
from landlab_subsidence.scenario.check import _medium_keys
from landlab_subsidence.scenario.outputs import _savefig
from landlab_subsidence.scenario.outputs import inside
from landlab_subsidence.scenario.outputs import temporary_path
from landlab_subsidence.scenario.run import OutputExistsError
from landlab_subsidence.scenario.run import ResumeError
from landlab_subsidence.scenario.run import check_input_digests
from landlab_subsidence.scenario.run import input_digests
from landlab_subsidence.scenario.run import output_lock
from landlab_subsidence.scenario.schema import Scenario
from landlab_subsidence.scenario.schema import fail
from landlab_subsidence.scenario.schema import load_scenario
from landlab_subsidence.scenario.schema import make_seam
from landlab_subsidence.scenario.schema import make_source
from landlab_subsidence.scenario.schema import projected_problem
from landlab_subsidence.scenario.schema import reported

__all__ = [
    "LOCAL_SCHEDULERS",
    "REGIONAL_CHUNKS",
    "RegionalRun",
    "regional_files",
    "run_regional",
]

#: Rows and columns of a chunk by default (8 MB of float64 a chunk).
REGIONAL_CHUNKS = 1000

#: Dask's local schedulers, which ``scheduler`` may name instead of a cluster.
LOCAL_SCHEDULERS = ("synchronous", "threads")

#: The variable of the Zarr store.
VARIABLE = "topographic__subsidence"


@dataclasses.dataclass(frozen=True)
class RegionalRun:
    """What :func:`run_regional` wrote, and the figures it prints.

    Attributes
    ----------
    name : str
        The scenario's ``[output] name``.
    shape : (int, int)
        Rows and columns of the grid.
    time : float
        The end time.
    peak : float
        The largest subsidence (m).
    budget : dict
        The volume budget (m3), its terms those of ``run``'s
        (:data:`~landlab_subsidence.fields.BUDGET`).
    files : list of pathlib.Path
        The Zarr store, the Cloud-Optimized GeoTIFF and the map.
    bands : int
        The bands of the write.
    bands_computed : int
        The bands this call computed (fewer when it resumed).
    halo : int
        The widest reach of the voids (nodes) the engine widened its
        blocks by (:func:`~landlab_subsidence.datasets.chunked.chunked_propagate`;
        0 if the grid was one block).
    """

    name: str
    shape: tuple[int, int]
    time: float
    peak: float
    budget: dict
    files: list
    bands: int
    bands_computed: int
    halo: int


def regional_files(scenario: Scenario, folder) -> list[pathlib.Path]:
    """The Zarr store, the Cloud-Optimized GeoTIFF and the map of a regional run.

    Examples
    --------
    >>> [p.as_posix() for p in regional_files(load_scenario(), "out")]
    ['out/default.zarr', 'out/default_regional.tif', 'out/default_regional.png']
    """
    name = scenario.spec["output"]["name"]
    return [
        inside(folder, f"{name}.zarr"),
        inside(folder, f"{name}_regional.tif"),
        inside(folder, f"{name}_regional.png"),
    ]


def run_regional(
    scenario: str | os.PathLike | dict | Scenario | None = None,
    output: str | os.PathLike | None = None,
    chunks: int = REGIONAL_CHUNKS,
    scheduler=None,
    progress: bool = False,
    resume: bool = False,
    overwrite: bool = False,
    rows_at_once: int = 2,
    columns_at_once: int | None = None,
    on_band: Callable[[tuple[int, int, int, int]], None] | None = None,
) -> RegionalRun:
    """A scenario's subsidence at its end time, on a Dask cluster, chunk by chunk.

    Parameters
    ----------
    scenario : path, dict, Scenario or None
        As for :func:`~landlab_subsidence.scenario.run.run_scenario`. Its
        topography a GeoTIFF (``kind = "raster"``) or a Zarr store (``kind
        = "zarr"``), read by chunk, or any other kind, made in memory.
    output : path, optional
        Folder to write into, instead of the scenario's ``[output] folder``.
    chunks : int
        Rows and columns of a chunk of the grid (a chunk thinner than the
        voids' reach is widened to it by the engine).
    scheduler : str, distributed.Client or None
        None (the default): a :class:`~distributed.LocalCluster` of one
        single-threaded worker process a core, closed at the end; a running
        scheduler's address (``"tcp://host:8786"``) or a client: that
        cluster; ``"synchronous"`` or ``"threads"``: Dask's local scheduler.
    progress : bool
        A progress bar over the bands.
    resume : bool
        Carry on a write that stopped, from the bands its store records as
        written, if the files the scenario reads are those it was written
        from (their sha256, as ``run --resume`` checks them), the scenario
        the same and ``chunks`` too.
    overwrite : bool
        Replace the files of an earlier regional run of this name.
    rows_at_once, columns_at_once : int
        The bands, as for :func:`~landlab_subsidence.datasets.chunked.write_zarr`.
    on_band : callable, optional
        Called with each band's ``(row0, row1, column0, column1)`` once it is
        written (rows of the store, north first).

    Returns
    -------
    RegionalRun

    Raises
    ------
    ScenarioError
        Before anything is written: the scenario is wrong, has coupled
        processes (``[processes]``: Landlab components that act on the whole
        grid in memory between steps) or a ``[cover]`` (its bedrock drops
        are run by an in-memory component), a ``slope_slip_coefficient``
        (the chunked engine keeps no slipped volume for the budget), a seam
        roof read from a file of the grid's shape, a DEM with no-data
        nodes, a DEM to be resampled (``crs`` other than its own,
        ``spacing``), or a roof above the land surface.
    ResumeError, InputChangedError
        With ``resume``, as for ``run``.
    OutputExistsError
        Without ``overwrite`` or ``resume``, if a file of the run is there.

    Examples
    --------
    Two panels mined at once in the first year, on Dask's synchronous
    scheduler (the command line starts a local cluster):

    >>> import tempfile
    >>> scenario = {
    ...     "grid": {"shape": [60, 80], "spacing": 10.0},
    ...     "topography": {"kind": "hills", "base": 100.0, "relief": 10.0},
    ...     "subsidence": {"cell_height": 10.0, "subsidence_factor": 0.9},
    ...     "time": {"dt": 1.0, "steps": 1},
    ...     "seams": {"main": {"roof_elevation": 20.0, "thickness": 2.0}},
    ...     "sources": {
    ...         "p1": {"type": "panel", "seam": "main", "x": [150.0, 350.0],
    ...                "y": [200.0, 400.0]},
    ...         "p2": {"type": "panel", "seam": "main", "x": [450.0, 650.0],
    ...                "y": [200.0, 400.0]}},
    ...     "output": {"name": "district"},
    ... }
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     done = run_regional(scenario, folder, chunks=30, scheduler="synchronous")
    ...     names = sorted(p.name for p in pathlib.Path(folder).iterdir())
    >>> done.shape, done.bands, round(done.peak, 3), done.budget["void"]
    ((60, 80), 2, 1.807, 160000.0)
    >>> names
    ['district.zarr', 'district_regional.png', 'district_regional.tif']
    """
    if resume and overwrite:
        raise ValueError("resume and overwrite exclude each other: give one")
    if int(chunks) != chunks or chunks < 2:
        raise ValueError(f"chunks must be a whole number 2 or more, got {chunks}")
    chunks = int(chunks)
    raw = scenario if isinstance(scenario, dict) else None
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    plan = _plan(scenario, chunks)
    spec = scenario.spec["output"]
    folder = pathlib.Path(output if output is not None else spec["folder"])
    files = regional_files(scenario, folder)
    with output_lock(folder, spec["name"]):
        digests = input_digests(scenario, raw)
        done = _resumed_bands(scenario, files[0], digests, chunks) if resume else None
        if not resume and not overwrite:
            there = [p for p in files if p.exists()]
            if there:
                raise OutputExistsError(
                    f"cannot write the regional run: {there[0]} exists; run with "
                    "--overwrite to replace it, --resume to carry an interrupted "
                    "one on, or give another --output"
                )
        with _scheduler(scheduler):
            return _write(
                plan, files, digests, done, progress, rows_at_once,
                columns_at_once, on_band,
            )  # fmt: skip


@dataclasses.dataclass
class _Plan:
    """A scenario's lazy inputs: the land surface, the sources by seam, the steps."""

    scenario: Scenario
    chunks: int
    surface: object  # dask array, south row first
    x: np.ndarray
    y: np.ndarray  # ascending
    spacing: float
    crs: object
    groups: list  # [(where, [sources])], one a seam
    intervals: list  # [(t0, t1, share brought to the surface by the end)]
    medium: dict
    subsidence_factor: float
    time: float


def _plan(scenario: Scenario, chunks: int) -> _Plan:
    """Check what the chunked engine cannot do, and make the lazy inputs."""
    name, spec = scenario.name, scenario.spec
    if spec["processes"]:
        table = next(iter(spec["processes"]))
        fail(
            name,
            f"processes.{table}",
            "the regional command cannot couple processes: they are in-memory "
            "Landlab components that act on the whole grid between steps, and "
            "the regional grid is never in one process; run the scenario with "
            "`landlab-subsidence run`, or remove [processes]",
        )
    if spec.get("cover") is not None:
        fail(
            name,
            "cover",
            "the regional command computes mined voids; a cover's bedrock drops "
            "are run by an in-memory component (CoverSubsidence): use "
            "`landlab-subsidence run`",
        )
    medium = _medium_keys(name, spec)
    q = medium.pop("subsidence_factor", 1.0)
    c = medium.pop("time_constant", None)
    if medium.get("slope_slip_coefficient") is not None:
        fail(
            name,
            "subsidence",
            "slope_slip_coefficient: the chunked engine keeps no slipped volume "
            "for the budget; the regional command does without slope slip",
        )
    # a datum: the medium as one spec (chunked_propagate checks it against the
    # surface, and needs no search for the lowest cell)
    datum = _datum_keys(medium)
    if datum:
        with reported(name, "subsidence"):
            medium = {"cell_height": None, **_with_datum(medium, datum)}
    surface, x, y, spacing, crs = _surface(scenario, chunks)
    seams = {}
    for seam, table in spec["seams"].items():
        seams[seam] = _seam(name, f"seams.{seam}", seam, table)
    groups = {}
    extent = (x[0] - spacing / 2, x[-1] + spacing / 2,
              y[0] - spacing / 2, y[-1] + spacing / 2)  # fmt: skip
    for source, table in spec["sources"].items():
        where = f"sources.{source}"
        if "seam" in table:
            seam, at = seams[table["seam"]], f"seams.{table['seam']}"
        else:
            seam, at = _seam(name, where, source, table), where
        with reported(name, where):
            mined = make_source(source, table, seam)
        lo, hi = mined.polygon.min(axis=0), mined.polygon.max(axis=0)
        if not (lo[0] < extent[1] and hi[0] > extent[0]
                and lo[1] < extent[3] and hi[1] > extent[2]):  # fmt: skip
            fail(name, where, "the panel lies outside the grid")
        groups.setdefault(id(seam), (at, []))[1].append(mined)
    if not groups:
        fail(name, "sources", "the scenario has no mining sources")
    # the step's ends as Model.step adds them up
    times = [0.0]
    for _ in range(scenario.steps):
        times.append(times[-1] + scenario.dt)
    if c is None:
        intervals = [(0.0, times[-1], 1.0)]
    else:
        # what run_one_step has brought to the surface of a void opened in
        # step k by the end: 1 - (1 - f)^(steps - k), f a step's fraction
        left = 1.0 - knothe_fraction(c, scenario.dt)
        n = scenario.steps
        intervals = [(times[k], times[k + 1], 1.0 - left ** (n - k)) for k in range(n)]
    return _Plan(
        scenario, chunks, surface, x, y, spacing, crs, list(groups.values()),
        intervals, medium, q, times[-1],
    )  # fmt: skip


def _seam(name, where, seam, table):
    roof = table["roof_elevation"]
    if isinstance(roof, dict) and "file" in roof:
        fail(
            name,
            where,
            "roof_elevation: a roof read from a file of the grid's shape is not "
            "read by chunk; give a number or a plane {elevation, dip, "
            "dip_direction}",
        )
    with reported(name, where):
        return make_seam(seam, table)


def _surface(scenario: Scenario, chunks: int):
    """The land surface as a dask array (south row first), its node
    coordinates, spacing and CRS: a GeoTIFF or Zarr DEM read by chunk, any
    other topography made in memory."""
    import dask.array as da

    name, topo = scenario.name, scenario.spec["topography"]
    if topo["kind"] not in ("raster", "zarr"):
        grid, crs, nodata = _build_grid(scenario)
        if nodata is not None:
            _refuse_nodata(name, topo, int(np.count_nonzero(nodata)))
        shape = grid.shape
        z = grid.at_node["topographic__elevation"].reshape(shape)
        # the south row's chunk the remainder: north first, the store's
        # chunks are whole but its last
        rows = (shape[0] % chunks or chunks,) + (chunks,) * ((shape[0] - 1) // chunks)
        x = grid.x_of_node.reshape(shape)[0].copy()
        y = grid.y_of_node.reshape(shape)[:, 0].copy()
        return da.from_array(z, chunks=(rows, chunks)), x, y, float(grid.dx), crs
    from pyproj import CRS

    from landlab_subsidence.io.raster import open_raster
    from landlab_subsidence.io.raster import open_zarr_dem

    path = scenario.folder / topo["file"]
    try:
        if topo["kind"] == "raster":
            dem = open_raster(path, topo["band"], chunks=chunks)
        else:
            dem = open_zarr_dem(path, topo["name"], chunks=chunks)
    except Exception as err:  # a reader's own error, whatever it is
        fail(
            name, "topography", f"cannot read {topo['kind']} file {str(path)!r}: {err}"
        )
    crs = None if dem.rio.crs is None else CRS.from_user_input(dem.rio.crs)
    target = topo.get("crs")
    if target is not None and crs is not None and CRS.from_user_input(target) != crs:
        fail(
            name,
            "topography",
            f"crs: file {topo['file']!r} is in {crs.to_string()}; the regional "
            "command reads the DEM by chunk as it is: reproject it first (gdalwarp "
            "-t_srs)",
        )
    if topo.get("spacing") is not None:
        fail(
            name,
            "topography",
            "spacing: the regional command reads the DEM by chunk as it is: "
            "resample it first (gdalwarp -tr)",
        )
    crs = crs if crs is not None else (None if target is None else CRS(target))
    if crs is not None and projected_problem(crs):
        fail(
            name,
            "topography",
            f"file {topo['file']!r} is in {crs.to_string()}, which "
            f"{projected_problem(crs)}; reproject it first (gdalwarp -t_srs)",
        )
    x, y = (np.asarray(dem[axis].values, dtype=float) for axis in ("x", "y"))
    if x.size < 2 or y.size < 2:
        fail(name, "topography", f"file {topo['file']!r} must be 2 x 2 cells or more")
    if x[1] < x[0]:
        dem, x = dem.isel(x=slice(None, None, -1)), x[::-1]
    if y[1] < y[0]:  # north first: the engine's rows start in the south
        dem, y = dem.isel(y=slice(None, None, -1)), y[::-1]
    steps = np.concatenate([np.diff(x), np.diff(y)])
    spacing = float(steps[0])
    if not np.allclose(steps, spacing, rtol=1e-9, atol=0.0):
        fail(
            name,
            "topography",
            f"file {topo['file']!r}: its cells are not square and even (from "
            f"{steps.min():g} to {steps.max():g} wide); resample it first "
            "(gdalwarp -tr)",
        )
    return dem.data, x, y, spacing, crs


def _refuse_nodata(name, topo, count):
    fail(
        name,
        "topography",
        f"file {topo['file']!r} has {count} no-data node(s); the regional command "
        "needs data everywhere (fill them first, e.g. gdal_fillnodata)",
    )


class _Window(RasterModelGrid):
    """The nodes of one chunk, as the sources read a grid: their coordinates.

    A :class:`~landlab.RasterModelGrid` of 10^6 nodes takes seconds to make
    (its links, patches and faces); what the sources read of a grid (the
    shape, the spacing, the nodes' coordinates: ``cell_cover``,
    ``Seam.roof_at``) this holds, and nothing else: it is no grid to run a
    component on.
    """

    def __init__(self, shape, spacing, xy_of_lower_left):  # noqa: D107
        self._window = (tuple(shape), float(spacing), tuple(xy_of_lower_left))
        self.at_node = {}

    shape = property(lambda self: self._window[0])
    dx = dy = property(lambda self: self._window[1])
    xy_of_lower_left = property(lambda self: self._window[2])
    number_of_nodes = property(lambda self: self.shape[0] * self.shape[1])

    @property
    def x_of_node(self):
        (rows, columns), dx, (x0, _) = self._window
        return np.tile(x0 + dx * np.arange(columns), rows)

    @property
    def y_of_node(self):
        (rows, columns), dx, (_, y0) = self._window
        return np.repeat(y0 + dx * np.arange(rows), columns)

    node_x = x_of_node
    node_y = y_of_node


def _voids(sources, intervals, x0, y0, spacing, block_info=None):
    """One chunk's void: the thickness brought to the surface by the end
    time, the thickness opened, and the roof, stacked."""
    _, (r0, r1), (c0, c1) = block_info[None]["array-location"]
    shape = (r1 - r0, c1 - c0)
    grid = _Window(shape, spacing, (x0 + c0 * spacing, y0 + r0 * spacing))
    brought = np.zeros(grid.number_of_nodes)
    opened = np.zeros(grid.number_of_nodes)
    for source in sources:
        for t0, t1, share in intervals:
            thickness = source.void(grid, t0, t1).thickness
            brought += share * thickness
            opened += thickness
    # the sources of a group share their seam, and its roof
    roof = np.broadcast_to(sources[0].seam.roof_at(grid), (grid.number_of_nodes,))
    return np.stack([brought, opened, roof]).reshape(3, *shape)


def _group_voids(plan, sources):
    import dask.array as da

    chunks = ((3,), *plan.surface.chunks)
    return da.map_blocks(
        _voids, sources, plan.intervals, float(plan.x[0]), float(plan.y[0]),
        plan.spacing, chunks=chunks, dtype=float, meta=np.empty((0, 0, 0)),
    )  # fmt: skip


def _write(
    plan, files, digests, done, progress, rows_at_once, columns_at_once, on_band
):
    """The checks on the cluster, the store band by band, the COG, map and budget."""
    import dask
    import dask.array as da
    import xarray as xr
    import zarr

    from landlab_subsidence.datasets.chunked import band_slices
    from landlab_subsidence.datasets.chunked import chunked_propagate
    from landlab_subsidence.datasets.chunked import write_zarr

    scenario, name = plan.scenario, plan.scenario.name
    z = plan.surface
    voids = [(where, _group_voids(plan, sources)) for where, sources in plan.groups]
    checks = dask.compute(
        da.isnan(z).sum(),
        [(v[0].sum(), v[1].sum(), ((v[1] > 0) & (v[2] > z)).sum()) for _, v in voids],
    )
    if checks[0]:
        _refuse_nodata(name, scenario.spec["topography"], int(checks[0]))
    for (where, _), (_, _, above) in zip(voids, checks[1], strict=True):
        if above:
            fail(
                name,
                where,
                f"the roof lies above the land surface of [topography] at "
                f"{int(above)} node(s) under the panels",
            )
    # the checked inputs are good: an earlier run's files go (a resumed
    # one's store stays)
    for path in files if done is None else files[1:]:
        _remove(path)
    area = plan.spacing**2
    brought = sum(float(b) for b, _, _ in checks[1]) * area
    opened = sum(float(o) for _, o, _ in checks[1]) * area

    subsidence, halo = None, 0
    for _, v in voids:
        # the engine on the thickness brought up by the end; the subsidence
        # factor scales what reaches the surface
        moved = chunked_propagate(z, v[0], v[2], spacing=plan.spacing, **plan.medium)
        part = moved["subsidence"].data
        halo = max(halo, int(moved.attrs["halo"]))
        subsidence = part if subsidence is None else subsidence + part
    # north first, as the DEM (and GIS) have it
    subsidence = (plan.subsidence_factor * subsidence)[::-1].rechunk(plan.chunks)
    ds = _dataset(plan, subsidence, digests)

    path = files[0]
    bands = band_slices(ds[VARIABLE].data.chunks, rows_at_once, columns_at_once)
    fresh = done is None
    done = [] if fresh else [b for b in done if b in bands]
    computed = []

    def record(band):
        computed.append(band)
        group = zarr.open_group(str(path), mode="r+")
        group.attrs["regional_bands"] = json.dumps(sorted(set(done) | set(computed)))
        bar.update()
        if on_band is not None:
            on_band(band)

    with bar_class()(
        total=len(bands), initial=len(done), disable=not progress, desc=name,
        unit="band",
    ) as bar:  # fmt: skip
        write_zarr(
            ds, path, rows_at_once, columns_at_once,
            done=None if fresh else done,
            on_band=record, mode="w", consolidated=False,
        )  # fmt: skip
    group = zarr.open_group(str(path), mode="r+")
    group.attrs["regional_status"] = "finished"

    stored = xr.open_zarr(path, consolidated=False)[VARIABLE]
    peak, total = dask.compute(stored.max(), stored.sum())
    subsided = float(total) * area
    q = plan.subsidence_factor
    budget = {
        "void": opened,
        "slipped": 0.0,
        "absorbed": (1.0 - q) * opened,
        "subsided": subsided,
        "outside": q * brought - subsided,
        "nodata": 0.0,
        "pending": q * (opened - brought),
    }
    _write_cog(path, files[1], plan.crs)
    _draw_map(files[2], files[1], scenario, plan.time)
    return RegionalRun(
        scenario.spec["output"]["name"], tuple(z.shape), plan.time, float(peak),
        budget, files, len(bands), len(computed), halo,
    )  # fmt: skip


def _dataset(plan, subsidence, digests):
    """The store's Dataset: the subsidence north first, CF coordinates and
    grid mapping, the scenario and the inputs' digests to resume by."""
    import rioxarray  # noqa: F401 (the .rio accessor)
    import xarray as xr

    attrs = {k: v for k, v in FIELDS[VARIABLE].items() if k == "units"}
    attrs["long_name"] = "subsidence of the land surface at the end time"
    ds = xr.Dataset(
        {VARIABLE: (("y", "x"), subsidence, attrs)},
        coords={
            "x": (
                "x",
                plan.x,
                {"units": "m", "standard_name": "projection_x_coordinate"},
            ),
            "y": (
                "y",
                plan.y[::-1].copy(),
                {"units": "m", "standard_name": "projection_y_coordinate"},
            ),
        },  # fmt: skip
        attrs={
            "Conventions": "CF-1.8",
            "title": plan.scenario.spec.get("title", "landlab_subsidence regional run"),
            "time": plan.time,
            "scenario": json.dumps(plan.scenario.spec, sort_keys=True),
            "input_sha256": json.dumps(digests, sort_keys=True),
            "regional_chunks": plan.chunks,
            "regional_status": "unfinished",
            "regional_bands": "[]",
        },
    )
    if plan.crs is not None:
        ds = ds.rio.write_crs(plan.crs)
    return ds


def _resumed_bands(scenario, path, digests, chunks):
    """The bands an interrupted regional run wrote into ``path``, checked."""
    import zarr

    try:
        attrs = dict(zarr.open_group(str(path), mode="r").attrs)
    except Exception:  # noqa: BLE001 - no store, or no Zarr store
        raise ResumeError(
            f"cannot resume: {path} does not exist or is no Zarr store (run "
            "without --resume)"
        ) from None
    check_input_digests(scenario, path, attrs, digests, changed_only=True)
    if attrs.get("scenario") != json.dumps(scenario.spec, sort_keys=True):
        raise ResumeError(
            f"cannot resume: {path} was written by another scenario (or another "
            "version of it); run with --overwrite to start again"
        )
    check_input_digests(scenario, path, attrs, digests)
    if attrs.get("regional_chunks") != chunks:
        raise ResumeError(
            f"cannot resume: {path} was written with --chunks "
            f"{attrs.get('regional_chunks')}, not {chunks}"
        )
    return [tuple(band) for band in json.loads(attrs.get("regional_bands", "[]"))]


def _remove(path: pathlib.Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    elif path.exists() or path.is_symlink():
        path.unlink()


@contextlib.contextmanager
def _scheduler(scheduler):
    """Dask computes on ``scheduler`` (see :func:`run_regional`) meanwhile."""
    import dask

    if isinstance(scheduler, str) and scheduler in LOCAL_SCHEDULERS:
        with dask.config.set(scheduler=scheduler):
            yield
        return
    from landlab_subsidence.datasets.cluster import client_for

    client, owned = client_for(scheduler)
    try:
        with dask.config.set(scheduler=client):
            yield
    finally:
        if owned is not False:
            client.close()
            if owned is not None:
                owned.close()


def _write_cog(store, path, crs) -> None:
    """The store's subsidence as a Cloud-Optimized GeoTIFF (tiled, overviews).

    Written tile by tile into a tiled GeoTIFF beside it (rioxarray's
    windowed write, reading the store a window at a time), then copied by
    GDAL's COG driver, which makes the overviews from it: GDAL's COG driver
    only copies a dataset, and rasterio would hold the whole raster in
    memory to give it one.
    """
    import rasterio.shutil
    import rioxarray  # noqa: F401 (the .rio accessor)
    import xarray as xr

    tiled = temporary_path(path.with_suffix(".tiles.tif"))
    final = temporary_path(path)
    try:
        with xr.open_zarr(
            store, chunks=None, decode_coords="all", consolidated=False
        ) as ds:
            band = ds[VARIABLE]
            if crs is not None:
                band = band.rio.write_crs(crs)
            band.rio.to_raster(
                tiled, driver="GTiff", tiled=True, blockxsize=512, blockysize=512,
                windowed=True,
            )  # fmt: skip
        with rasterio.open(tiled) as source:
            side = max(source.width, source.height)
        # GDAL's overviews halve the raster until it fits a tile (of 512):
        # a smaller one gets overviews too, down to 16 across
        small = (
            {} if side > 512 else {"OVERVIEW_COUNT": max(1, int(math.log2(side / 16)))}
        )
        rasterio.shutil.copy(
            tiled, final, driver="COG", BLOCKSIZE=512, **small, COMPRESS="DEFLATE",
            PREDICTOR="FLOATING_POINT", OVERVIEWS="AUTO", RESAMPLING="AVERAGE",
        )  # fmt: skip
        os.replace(final, path)
    finally:
        for left in (tiled, final):
            with contextlib.suppress(FileNotFoundError):
                left.unlink()


#: The largest side of the map's raster (pixels): the overview nearest it.
MAP_PIXELS = 1024


def _draw_map(path, cog, scenario, time) -> None:
    """The map of the subsidence, read from the COG's overview nearest
    :data:`MAP_PIXELS` across (the full raster if it is smaller)."""
    import matplotlib.pyplot as plt
    import rasterio

    with rasterio.open(cog) as source:
        factors = source.overviews(1)
        level = None
        for k, factor in enumerate(factors):
            if max(source.width, source.height) / factor <= MAP_PIXELS:
                level = k
                break
        else:
            level = len(factors) - 1 if factors else None
    with rasterio.open(cog, overview_level=level) as source:
        values = source.read(1, masked=True)
        left, bottom, right, top = source.bounds
    fig, ax = plt.subplots(figsize=(7, 5))
    try:
        image = ax.imshow(values, extent=(left, right, bottom, top), cmap="viridis")
        fig.colorbar(image, ax=ax, label="subsidence (m)")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        title = scenario.spec.get("title")
        when = f"after {time:g} yr"
        ax.set_title(f"Subsidence, {title}, {when}" if title else f"Subsidence, {when}")
        _savefig(fig, path, dpi=100, bbox_inches="tight")
    finally:
        plt.close(fig)
