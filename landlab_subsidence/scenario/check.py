"""Checking the model a scenario describes, without Landlab or the engine.

:func:`check_model` finds everything that can only be checked on the grid,
before anything runs: a DEM that cannot be read or is too big (from its
header), elevations beyond :data:`MAX_ELEVATION`, a seam roof above the land
surface under its panel, a panel off the grid, a void deeper than
``MAX_PLATES`` plates, a relief beyond ``MAX_RELIEF_PLATES``, parameters the
components reject..., each a
:class:`~landlab_subsidence.scenario.schema.ScenarioError` naming the file,
the table and the key. It works on the grid's nodes
(``landlab_subsidence._checks.RasterShape``), reads DEMs with numpy,
xarray and rioxarray, and runs the sources and the components' own checks
(:mod:`landlab_subsidence.components.parameters`): ``landlab-subsidence
check`` runs it (:func:`~landlab_subsidence.scenario.validate.check_scenario`),
:func:`~landlab_subsidence.scenario.build_model` builds the Landlab model on
what it returns, so the two cannot disagree.
"""

from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass
from dataclasses import field

import numpy as np

from landlab_subsidence._checks import MAX_PLATES
from landlab_subsidence._checks import MAX_RELIEF_PLATES
from landlab_subsidence._checks import RasterShape
from landlab_subsidence._checks import datum_holds
from landlab_subsidence._checks import datum_parameters
from landlab_subsidence._checks import plates_below
from landlab_subsidence.components.parameters import drop_parameters
from landlab_subsidence.components.parameters import nodata_nodes
from landlab_subsidence.components.parameters import subsidence_parameters
from landlab_subsidence.scenario.schema import DEM_KINDS
from landlab_subsidence.scenario.schema import Scenario
from landlab_subsidence.scenario.schema import _check_nodes
from landlab_subsidence.scenario.schema import drop_keys
from landlab_subsidence.scenario.schema import fail
from landlab_subsidence.scenario.schema import make_seam
from landlab_subsidence.scenario.schema import make_source
from landlab_subsidence.scenario.schema import projected_problem
from landlab_subsidence.scenario.schema import reported
from landlab_subsidence.sources.geometry import cell_cover

__all__ = [
    "Checked",
    "Ground",
    "check_model",
    "synthetic_topography",
]


@dataclass
class Ground:
    """The grid of a scenario, checked: its nodes and land surface.

    Attributes
    ----------
    nodes : RasterShape
        The grid's nodes.
    z : ndarray of float
        The land surface at node; at the no-data nodes, ``fill``.
    crs : pyproj.CRS or None
        A DEM's (or the scenario's ``[topography] crs``); None for a
        synthetic grid.
    nodata : ndarray of bool or None
        A DEM's no-data nodes; None if there are none.
    fill : float or None
        The elevation at the no-data nodes (:data:`NODATA_VALUE`, or lower
        than every elevation if the DEM holds that value); None without them.
    """

    nodes: RasterShape
    z: np.ndarray
    crs: object = None
    nodata: np.ndarray | None = None
    fill: float | None = None


@dataclass
class Checked:
    """What :func:`check_model` found the scenario to be, for the model's build.

    Attributes
    ----------
    ground : Ground
    medium : dict
        The subsidence component's keys (a seam's dip made the angle of
        propagation).
    datum : dict
        ``[subsidence]``'s ``top`` and ``band_floor``, where given: the
        medium's datum (``engine.MediumSpec``).
    bedrock : ndarray or None
        ``bedrock__elevation`` at node, with a ``[cover]``.
    drops : dict
        The bedrock drops' tables, by source name.
    seams : dict
        By seam name, its :class:`~landlab_subsidence.sources.Seam`.
    roof_gaps : dict
        By seam name, the nodes where its roof_elevation file has no data,
        for the seams that have such nodes.
    mining : list
        The mining sources, in the scenario's order.
    """

    ground: Ground
    medium: dict
    datum: dict = field(default_factory=dict)
    bedrock: np.ndarray | None = None
    drops: dict = field(default_factory=dict)
    seams: dict = field(default_factory=dict)
    roof_gaps: dict = field(default_factory=dict)
    mining: list = field(default_factory=list)


def check_model(scenario: Scenario) -> Checked:
    """Check what can only be checked on the grid, without building the model.

    Parameters
    ----------
    scenario : Scenario
        As :func:`~landlab_subsidence.scenario.load_scenario` returns it.

    Returns
    -------
    Checked
        What :func:`~landlab_subsidence.scenario.build_model` builds the
        model of.

    Raises
    ------
    ScenarioError
        Naming the file, the table and the key (see
        :func:`~landlab_subsidence.scenario.build_model`).

    Examples
    --------
    >>> from landlab_subsidence.scenario import ScenarioError, load_scenario
    >>> spec = {
    ...     "grid": {"shape": [10, 12], "spacing": 10.0},
    ...     "topography": {"kind": "flat", "base": 100.0},
    ...     "subsidence": {"cell_height": 10.0},
    ...     "time": {"dt": 1.0, "steps": 3},
    ...     "sources": {"p1": {"type": "panel", "x": [500.0, 600.0],
    ...                        "y": [30.0, 60.0], "roof_elevation": 50.0,
    ...                        "thickness": 2.0}},
    ... }
    >>> try:
    ...     check_model(load_scenario(spec))
    ... except ScenarioError as err:
    ...     print(err)
    <scenario>: [sources.p1] the panel lies outside the grid
    >>> spec["sources"]["p1"]["x"] = [30.0, 80.0]
    >>> checked = check_model(load_scenario(spec))
    >>> checked.ground.nodes.shape, [source.name for source in checked.mining]
    ((10, 12), ['p1'])
    """
    name, spec = scenario.name, scenario.spec
    ground = _ground(scenario)
    nodes, z = ground.nodes, ground.z
    medium = _medium_keys(name, spec)
    datum = _datum_keys(medium)
    with reported(name, "subsidence"):
        # the component's own checks (of the angle a seam's dip makes, too)
        subsidence_parameters(nodata_value=ground.fill, **medium)
    top = max(float(z.max()), datum.get("top", -math.inf))
    cell_height, tan_beta = medium.get("cell_height") or 1.0, medium.get("tan_beta")

    def plates(elevation):
        # the plates of the medium anchored at the highest node
        return plates_below(top - elevation, cell_height, nodes.dx, tan_beta)

    plates_named = (
        f"cell_height {medium['cell_height']:g}"
        if medium.get("cell_height") is not None
        else f"tan_beta {medium['tan_beta']:g}"
    )
    if ground.nodata is not None and spec.get("cover") is not None:
        fail(
            name,
            "cover",
            f"the DEM has {np.count_nonzero(ground.nodata)} no-data node(s); a "
            "cover needs a DEM with data everywhere (fill or crop it)",
        )

    def too_deep(where, deepest):
        from landlab_subsidence._checks import in_range

        with reported(name, where):
            depth = top - float(deepest)
            in_range(depth, "the depth below the top of the land surface",
                     key="depth")  # fmt: skip
        below = plates(float(deepest))
        if not below <= MAX_PLATES:
            fail(
                name,
                where,
                f"the void lies {below:.3g} plates ({plates_named}) below the "
                f"land surface of [topography]; the lattice takes at most "
                f"{MAX_PLATES:.0e}",
            )

    checked = Checked(ground, medium, datum=datum)
    cover = spec.get("cover")
    if cover is not None:
        if "soil_depth" in cover:
            zb = z - cover["soil_depth"]
        else:
            zb = np.full(nodes.number_of_nodes, cover["bedrock_elevation"])
            above = zb > z
            if np.any(above):
                fail(
                    name,
                    "cover",
                    f"bedrock_elevation {cover['bedrock_elevation']} lies above the "
                    f"land surface at {np.count_nonzero(above)} node(s) (lowest "
                    f"surface {z.min():.6g})",
                )
        too_deep("cover", zb.min())
        checked.bedrock = zb
        for source, table in spec["sources"].items():
            where = f"sources.{source}"
            with reported(name, where):
                block = drop_parameters(nodes, **drop_keys(table))["polygon"]
            # (a block drops its whole throw where it covers a node's cell)
            if not np.any(cell_cover(nodes, block) > 0):
                fail(name, where, "the block lies outside the grid")
            checked.drops[source] = table
    # the land surface the lattice meets, continued at the no-data nodes (the
    # component's rule): a seam's roof must lie below it
    _, nearest = nodata_nodes(z, nodes.shape, ground.fill)
    z = z if nearest is None else z[nearest]
    if datum:
        # engine.MediumSpec's checks, in its words
        with reported(name, "subsidence"):
            rule = medium.get("surface_rule", "continuum")
            datum_parameters(datum.get("top"), datum.get("band_floor"), rule)
            datum_holds(datum.get("top"), datum.get("band_floor"), float(z.min()),
                        float(z.max()))  # fmt: skip
    relief = plates(float(z.min())) - plates(float(z.max()))
    if "band_floor" in datum:
        relief = plates(datum["band_floor"]) - plates(top)
    if not relief <= MAX_RELIEF_PLATES:
        # the relief band's work grows with the square of its plates: a step
        # over 10^5 of them takes minutes even on a grid of a few hundred nodes
        fail(
            name,
            "topography",
            f"the land surface's relief ({z.max() - z.min():.6g} m) spans "
            f"{relief:.3g} plates ({plates_named}); the lattice's relief band "
            f"takes at most {MAX_RELIEF_PLATES:.0e} (a lower relief or taller "
            "plates)",
        )

    gaps = {}
    for n, s in spec["seams"].items():
        checked.seams[n], gaps[n] = _seam(scenario, nodes, f"seams.{n}", n, s)
    for source, table in spec["sources"].items():
        if table["type"] == "bedrock_drop":
            continue
        where = f"sources.{source}"
        if "seam" in table:
            seam, gap = checked.seams[table["seam"]], gaps[table["seam"]]
        else:
            seam, gap = _seam(scenario, nodes, where, source, table)
        with reported(name, where):
            mined = make_source(source, table, seam)
            total = mined.total(nodes)
        seam_of = f"[seams.{table['seam']}]" if "seam" in table else "the seam"
        opened = total.thickness > 0.0
        if not np.any(opened):
            fail(name, where, "the panel lies outside the grid")
        if gap is not None and np.any(opened & gap):
            node = int(np.flatnonzero(opened & gap)[0])
            fail(
                name,
                where,
                f"the panel opens a void at {np.count_nonzero(opened & gap)} node(s) "
                f"where the roof_elevation file of {seam_of} has no data, first at "
                f"x={nodes.x_of_node[node]:g}, y={nodes.y_of_node[node]:g}",
            )
        above = opened & (total.roof_elevation > z)
        if np.any(above):
            node = int(np.flatnonzero(above)[0])
            fail(
                name,
                where,
                f"the roof of {seam_of} lies above the land surface of [topography] at "
                f"{np.count_nonzero(above)} node(s) under the panel, first at "
                f"x={nodes.x_of_node[node]:g}, y={nodes.y_of_node[node]:g} "
                f"(roof {total.roof_elevation[node]:.6g} > surface {z[node]:.6g})",
            )
        too_deep(where, total.roof_elevation[opened].min())
        checked.mining.append(mined)
    checked.roof_gaps = {n: g for n, g in gaps.items() if g is not None}
    if "diffusion" in spec["processes"]:
        _check_substeps(name, nodes, spec["processes"]["diffusion"], scenario.dt)
    return checked


def _ground(scenario) -> Ground:
    """The grid's nodes and land surface, checked (a DEM read, its no-data
    nodes filled)."""
    name, spec = scenario.name, scenario.spec
    topo = spec["topography"]
    if topo["kind"] in DEM_KINDS:
        nodes, z, crs = _read_dem(scenario, topo)
        nodata = ~np.isfinite(z)
        if nodata.all():
            fail(name, "topography", f"file {topo['file']!r} has no data at all")
        far = ~nodata & (np.abs(z) > MAX_ELEVATION)
        if far.any():
            node = int(np.flatnonzero(far)[0])
            fail(
                name,
                "topography",
                f"file {topo['file']!r} holds elevations beyond +-{MAX_ELEVATION:.0e} "
                f"m at {np.count_nonzero(far)} node(s), first {z[node]:.6g} at "
                f"x={nodes.x_of_node[node]:g}, y={nodes.y_of_node[node]:g}; if that "
                "is a no-data value, tag it as the file's no-data value (e.g. "
                "gdal_edit -a_nodata)",
            )
        if not nodata.any():
            return Ground(nodes, z, crs)
        # Landlab's way: a no-data value (at nodes the build closes)
        fill = NODATA_VALUE
        if np.any(z[~nodata] == fill):
            fill = float(np.min(z[~nodata])) - 1e4
        z[nodata] = fill
        return Ground(nodes, z, crs, nodata, fill)
    g = spec["grid"]
    nodes = RasterShape(g["shape"], g["spacing"], g["xy_of_lower_left"])
    # the first and last nodes (not every node's coordinates: a big grid's)
    with np.errstate(over="ignore", invalid="ignore"):
        span = np.multiply(nodes.xy_spacing, np.subtract(nodes.shape[::-1], 1))
        corners = np.add(nodes.xy_of_lower_left, [[0.0, 0.0], span])
    if not np.all(np.isfinite(corners)):
        fail(
            name,
            "grid",
            "the nodes' coordinates are not finite (spacing or "
            "xy_of_lower_left too large)",
        )
    with np.errstate(over="ignore", invalid="ignore"):
        values = synthetic_topography(nodes, **topo)
    if not np.all(np.isfinite(values)):
        fail(
            name,
            "topography",
            "the land surface is not finite everywhere (base, relief or the "
            "grid's extent too large)",
        )
    return Ground(nodes, values)


def synthetic_topography(
    grid,
    kind: str = "flat",
    base: float = 0.0,
    relief: float = 0.0,
    seed: int = 0,
) -> np.ndarray:
    """Return a synthetic land surface at the grid's nodes.

    Parameters
    ----------
    grid : RasterModelGrid or RasterShape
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


def _datum_keys(keys: dict) -> dict:
    """``[subsidence]``'s datum (``top``, ``band_floor``, where given), taken
    out of the component's ``keys``: it is the medium's (``engine.MediumSpec``)."""
    datum = {key: keys.pop(key, None) for key in ("top", "band_floor")}
    return {key: value for key, value in datum.items() if value is not None}


def _medium_keys(name: str, spec: dict) -> dict:
    """The component's keys of ``[subsidence]``: a seam's dip and ``k`` made
    the angle of propagation, ``theta = 90 - k dip``, towards the dip."""
    keys = dict(spec["subsidence"])
    seam = keys.pop("propagation_seam", None)
    k = keys.pop("propagation_k", None)
    if seam is None:
        return keys
    table = spec["seams"].get(seam)
    if table is None:
        fail(name, "subsidence", f"propagation_seam: no seam {seam!r} in [seams]")
    roof = table["roof_elevation"]
    if not (isinstance(roof, dict) and "dip" in roof):
        fail(
            name,
            "subsidence",
            f"propagation_seam: seam {seam!r} has no dip (its roof_elevation is "
            "not a plane {elevation, dip, dip_direction})",
        )
    if not 0.0 < k <= 1.0:
        fail(name, "subsidence", f"propagation_k must be in (0, 1], got {k}")
    keys["propagation_angle"] = 90.0 - k * float(roof["dip"])
    keys["propagation_direction"] = float(roof["dip_direction"])
    return keys


#: The elevation the grid holds at a DEM's no-data nodes (Landlab's usual).
NODATA_VALUE = -9999.0

#: A DEM's elevations lie within this of the datum (m), as ``[topography]
#: base`` and ``relief`` do: a value beyond it (an untagged no-data value such
#: as -3.4e38) is refused, not taken for land.
MAX_ELEVATION = 1e7


#: An ESRI ASCII header's keys: those it must have (one of each pair).
_ESRI_REQUIRED = ("ncols", "nrows", ("xllcorner", "xllcenter"),
                  ("yllcorner", "yllcenter"), ("cellsize", "dx"))  # fmt: skip
_ESRI_KEYS = {
    "ncols", "nrows", "xllcorner", "xllcenter", "yllcorner", "yllcenter",
    "cellsize", "dx", "dy", "nodata_value",
}  # fmt: skip


def esri_header(path) -> dict:
    """The header of an ESRI ASCII file, each value checked, the offending
    line quoted in the error (Landlab's reader names a value, or a key it
    found missing, or reshapes the values wrongly).

    Only the header is read, a line of at most 4096 characters at a time (a
    file with no line breaks is not read whole).

    Raises
    ------
    ValueError
        ``line <n> '<line>': <what is wrong>``: a key given twice, a value
        that is not a number, a count of rows or columns that is not a
        positive integer, a cell size that is not positive and finite, a
        corner that is not finite; or a key the header lacks, quoting the
        line where it ended.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "dem.asc"
    >>> _ = path.write_text("ncols 3\\nnrows 2\\nxllcorner 0\\nyllcorner 0\\n"
    ...                     "cellsize -10\\n1 2 3\\n4 5 6\\n")
    >>> esri_header(path)
    Traceback (most recent call last):
    ...
    ValueError: line 5 'cellsize -10': the cell size must be positive and finite
    """
    header, lines = {}, {}
    with open(path, encoding="ascii", errors="replace") as stream:
        for n in range(1, len(_ESRI_KEYS) + 2):
            raw = stream.readline(4096)
            line = raw.strip()
            words = line.split()
            if not words or words[0].lower() not in _ESRI_KEYS:
                break
            quoted = f"line {n} {line[:80]!r}"
            key = words[0].lower()
            if key in header:
                raise ValueError(f"{quoted}: {key} again (first on line {lines[key]})")
            if len(words) != 2:
                raise ValueError(f"{quoted}: a header line is a key and one value")
            try:
                value = float(words[1])
            except ValueError:
                what = f"{words[1][:40]!r} is not a number"
                raise ValueError(f"{quoted}: {what}") from None
            if key in ("ncols", "nrows") and not (
                value.is_integer() and 1 <= value <= MAX_HEADER_COUNT
            ):
                raise ValueError(f"{quoted}: {key} must be a positive whole number")
            if key in ("cellsize", "dx", "dy") and not 0 < value < math.inf:
                raise ValueError(f"{quoted}: the cell size must be positive and finite")
            if key != "nodata_value" and not math.isfinite(value):
                raise ValueError(f"{quoted}: {key} must be finite")
            header[key], lines[key] = value, n
        else:
            line, n = "", n + 1
    for required in _ESRI_REQUIRED:
        names = (required,) if isinstance(required, str) else required
        if not any(name in header for name in names):
            ended = f"line {n} {line[:80]!r}" if line else f"line {n} (the end)"
            raise ValueError(
                f"its header has no {' or '.join(names)} line (the header ends "
                f"at {ended})"
            )
    header["ncols"], header["nrows"] = int(header["ncols"]), int(header["nrows"])
    return header


#: The most rows or columns an ESRI ASCII header may give (it is only
#: checked against MAX_NODES once both are read).
MAX_HEADER_COUNT = 10**12


def read_esri_ascii(path) -> tuple[dict, RasterShape, np.ndarray]:
    """An ESRI ASCII raster's header, its nodes and the values at them.

    The nodes are the cells' centres, as Landlab's reader puts them (half a
    cell inside an ``xllcorner``), the values south row first; read with
    numpy, without Landlab.

    Raises
    ------
    ValueError
        For a header :func:`esri_header` refuses, or values that are not as
        many as the header gives, or not numbers.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "dem.asc"
    >>> _ = path.write_text("ncols 3\\nnrows 2\\nxllcorner 0\\nyllcorner 0\\n"
    ...                     "cellsize 10\\n1 2 3\\n4 5 6\\n")
    >>> header, nodes, values = read_esri_ascii(path)
    >>> nodes.shape, nodes.xy_of_lower_left, values
    ((2, 3), (5.0, 5.0), array([4., 5., 6., 1., 2., 3.]))
    """
    header = esri_header(path)
    words = pathlib.Path(path).read_text().split()
    rows, columns = header["nrows"], header["ncols"]
    count = len(words) - 2 * len(header)
    if count != rows * columns:
        raise ValueError(
            f"it holds {count} value(s) after its header, which gives "
            f"nrows {rows} x ncols {columns} = {rows * columns}"
        )
    values = np.array(words[2 * len(header) :], dtype=float)
    dx = header.get("cellsize", header.get("dx"))
    dy = header.get("cellsize", header.get("dy", dx))
    corner = (
        header["xllcenter"] if "xllcenter" in header else header["xllcorner"] + dx / 2,
        header["yllcenter"] if "yllcenter" in header else header["yllcorner"] + dy / 2,
    )
    # the file's first row is its northern one; Landlab's nodes start south
    values = values.reshape(rows, columns)[::-1].reshape(-1)
    return header, RasterShape((rows, columns), (dx, dy), corner), values


def _netcdf_dem(path, variable) -> tuple[RasterShape, np.ndarray]:
    """The nodes of a NetCDF DEM (at its ``x`` and ``y``) and its values at them,
    south row first (read with xarray, as Landlab's reader reads it)."""
    import xarray as xr

    with xr.open_dataset(path) as ds:
        x = np.asarray(ds["x"].values, dtype=float)
        y = np.asarray(ds["y"].values, dtype=float)
        # as stored: nodata_as_nan refuses what is not real numbers
        values = np.asarray(ds[variable].values)
    if x.ndim == 2:  # Landlab's coordinates at node
        x, y = x[0], y[:, 0]
    values = values.reshape(values.shape[-2:])
    if x.size > 1 and x[1] < x[0]:
        x, values = x[::-1], values[:, ::-1]
    if y.size > 1 and y[1] < y[0]:  # north-down rows: Landlab's start in the south
        y, values = y[::-1], values[::-1]
    spacing = (float(x[1] - x[0]), float(y[1] - y[0]))
    nodes = RasterShape(values.shape, spacing, (float(x[0]), float(y[0])))
    return nodes, values.reshape(-1).copy()


def _dem_shape(kind, path, variable):
    """The ``(rows, columns)`` of a DEM file, read from its header only."""
    if kind == "raster":
        import rasterio

        with rasterio.open(path) as source:
            return source.height, source.width
    if kind == "esri_ascii":
        header = esri_header(path)
        return header["nrows"], header["ncols"]
    if kind == "zarr":
        from landlab_subsidence.io.raster import open_zarr_dem

        return open_zarr_dem(path, variable).shape
    import xarray as xr

    with xr.open_dataset(path) as ds:
        if variable not in ds.variables:
            raise ValueError(
                f"it has no variable {variable!r} (it has: "
                f"{', '.join(map(str, ds.data_vars)) or 'none'})"
            )
        da = ds[variable]
        # Landlab's own files have a time of one frame first: (nt, nj, ni)
        if da.ndim < 2 or any(n != 1 for n in da.shape[:-2]):
            hint = (
                "; it looks like a run's output: take one frame, e.g. "
                "ds.isel(time=-1), and save that"
                if "time" in da.dims
                else ""
            )
            sizes = ", ".join(f"{d}: {n}" for d, n in da.sizes.items())
            raise ValueError(
                f"variable {variable!r} has dims ({sizes}); a DEM is one field "
                f"of two dims (y, x){hint}"
            )
        # (Landlab's reader said "index 0 is out of bounds" of a 1 x 1 DEM,
        # and nothing at all of uneven coordinates)
        for dim in da.dims[-2:]:
            if dim in ds.coords and ds[dim].size > 1:
                steps = np.diff(np.asarray(ds[dim].values, dtype=float))
                if not np.allclose(steps, steps[0], rtol=1e-9, atol=0.0):
                    raise ValueError(
                        f"its {dim} coordinates are not evenly spaced (steps from "
                        f"{steps.min():g} to {steps.max():g}); a DEM's cells are "
                        "regular"
                    )
        return da.shape[-2:]


def _read_dem(scenario, topo):
    """The nodes of a DEM file, the land surface at them and its CRS.

    The land surface is NaN at the no-data nodes here (:func:`_ground` fills
    them, the build closes them). A raster's rows are flipped to Landlab's
    south-up order; the DEM is resampled (bilinear, square cells) where its
    CRS is not the scenario's ``crs`` or ``spacing`` asks for other cells.
    """
    from landlab_subsidence.io.raster import dem_crs
    from landlab_subsidence.io.raster import raster_to_shape
    from landlab_subsidence.io.raster import read_raster

    name, kind = scenario.name, topo["kind"]
    path = scenario.folder / topo["file"]
    raster = None
    if kind == "zarr":
        # a Zarr store is a folder (its arrays' files inside)
        if not path.is_dir():
            fail(name, "topography", f"zarr store {str(path)!r} is not a folder")
    else:
        _regular(name, "topography", path, f"{kind} file")
    try:
        shape = _dem_shape(kind, path, topo.get("name"))
    except Exception as err:  # a reader's own error, whatever it is
        reason = str(err) or type(err).__name__  # some say nothing
        fail(name, "topography", f"cannot read {kind} file {str(path)!r}: {reason}")
    if min(shape) < 2:
        fail(
            name,
            "topography",
            f"file {topo['file']!r} is {shape[0]} x {shape[1]} cells; a DEM needs "
            "at least 2 x 2",
        )
    _check_nodes(name, "topography", "file", shape, f"file {topo['file']!r}")
    try:
        if kind == "raster":
            raster = read_raster(path, topo["band"])
            crs = raster.rio.crs
        elif kind == "zarr":
            from landlab_subsidence.io.raster import open_zarr_dem

            raster = open_zarr_dem(path, topo["name"]).load()
            crs = raster.rio.crs
        elif kind == "esri_ascii":
            header, grid, z = read_esri_ascii(path)
            nodata = header.get("nodata_value")
            # ESRI ASCII has no CRS of its own, but GIS software writes a .prj
            crs = dem_crs(kind, path)
        else:
            grid, z = _netcdf_dem(path, topo["name"])
            nodata = -9999.0  # (Landlab's reader's, as it has always been here)
            # CF's no-data: a _FillValue or missing_value (NaN once decoded)
            tagged = _netcdf_tagged(path, topo["name"])
            crs = dem_crs(kind, path, topo["name"])
    except Exception as err:  # a reader's own error, whatever it is
        if kind == "raster" and str(err).startswith("band "):
            fail(name, "topography", f"band: {err} in {topo['file']!r}")
        reason = str(err) or type(err).__name__  # some say nothing
        fail(name, "topography", f"cannot read {kind} file {str(path)!r}: {reason}")
    if raster is None:
        from landlab_subsidence.io.raster import nodata_as_nan

        if kind == "netcdf" and tagged:
            # its NaN is its tag (CF's decoded _FillValue), -9999 Landlab's
            z, nodata = np.where(z == nodata, np.nan, z), np.nan
        with reported(name, "topography"):
            z = nodata_as_nan(z, nodata, f"the DEM {topo['file']!r}")
    target = topo.get("crs")
    if crs is not None and target is None:
        problem = projected_problem(crs)
        if problem:
            fail(
                name,
                "topography",
                f"file {topo['file']!r} is in {crs.to_string()}, which {problem}; "
                'give crs = "EPSG:..." (a projected CRS) to reproject it to',
            )
    from pyproj import CRS

    target = CRS.from_user_input(target) if target is not None else None
    spacing = topo.get("spacing")
    if crs is None:
        crs = target  # a DEM without a CRS is in the scenario's
    resample = (target is not None and target != crs) or spacing is not None
    if resample:
        from landlab_subsidence.io.raster import grid_to_raster
        from landlab_subsidence.io.raster import reproject

        if raster is None:
            raster = grid_to_raster(grid, z, crs=crs)
        elif crs is not None:
            raster = raster.rio.write_crs(crs)
        if crs is None and spacing is not None:
            fail(
                name,
                "topography",
                f"spacing: file {topo['file']!r} has no CRS to resample in; give "
                "crs too",
            )
        from landlab_subsidence.io.raster import reprojected_shape

        with reported(name, "topography"):
            shape = reprojected_shape(raster, target or crs, spacing)
        what = f"file {topo['file']!r} resampled" + (
            f" to spacing {spacing:g}" if spacing is not None else ""
        )
        _check_nodes(name, "topography", "spacing", shape, what)
        with reported(name, "topography"):
            raster = reproject(raster, target or crs, spacing)
        crs = target or crs
    if raster is not None:
        try:
            grid, z = raster_to_shape(raster)
        except ValueError as err:
            fail(name, "topography", f"file {topo['file']!r}: {err}")
    corners = (grid.x_of_node[[0, -1]], grid.y_of_node[[0, -1]])
    if not (
        0.0 < grid.dx < math.inf
        and 0.0 < grid.dy < math.inf
        and np.all(np.isfinite(corners))
    ):
        # a header's cellsize of inf or a corner of nan reads as a grid
        fail(
            name,
            "topography",
            f"file {topo['file']!r}: cells of {grid.dx:g} x {grid.dy:g} from "
            f"({grid.x_of_node[0]:g}, {grid.y_of_node[0]:g}); its cell size and "
            "corner must be finite, the cell size positive",
        )
    if grid.dx != grid.dy:
        fail(
            name,
            "topography",
            f"file {topo['file']!r}: dx ({grid.dx}) != dy ({grid.dy}); give a "
            "spacing to resample it to",
        )
    return grid, z, crs


def _regular(name, table, path, what, limit=None):
    """Refuse, naming ``table``, an input that is not a regular file."""
    from landlab_subsidence._checks import regular_file

    try:
        return regular_file(path, what, limit)
    except ValueError as err:
        fail(name, table, str(err))


def _netcdf_tagged(path, variable) -> bool:
    """Whether a NetCDF variable tags its no-data (a _FillValue, a missing_value)."""
    import xarray as xr

    with xr.open_dataset(path, mask_and_scale=False) as ds:
        attrs = ds[variable].attrs
    return "_FillValue" in attrs or "missing_value" in attrs


def _seam(scenario, grid, where, name, table):
    """The seam of a table, its roof read from the file it names if it does,
    and the nodes where that file has no data (None if it has data everywhere).

    A roof file is an ESRI ASCII raster on the grid's own nodes: of its
    shape, its lower-left node and its spacing, or it is refused. Where it
    has no data there is no seam: the roof there is a placeholder (its lowest
    value), and a source that opens a void there is refused.
    """
    roof = table["roof_elevation"]
    values = gaps = None
    if isinstance(roof, dict) and "file" in roof:
        from landlab_subsidence.io.raster import nodata_as_nan

        path = scenario.folder / roof["file"]
        label = f"roof_elevation file {roof['file']!r}"
        _regular(scenario.name, where, path, "roof_elevation file")
        try:
            # its header first: a file of another shape is not read whole
            header = esri_header(path)
            shape = (header["nrows"], header["ncols"])
            if shape == grid.shape:
                _, other, roof_values = read_esri_ascii(path)
        except Exception as err:  # a reader's own error, whatever it is
            fail(
                scenario.name,
                where,
                f"cannot read roof_elevation file {str(path)!r}: {err}",
            )
        for got in (shape, other.shape if shape == grid.shape else shape):
            if got != grid.shape:
                fail(
                    scenario.name,
                    where,
                    f"{label} has shape {got}, the grid {grid.shape}",
                )
        # the roof at the grid's own nodes, or it is another place's roof
        corner, at = tuple(map(float, other.xy_of_lower_left)), grid.xy_of_lower_left
        if not (
            math.isclose(other.dx, grid.dx, rel_tol=1e-9)
            and np.allclose(corner, at, rtol=0.0, atol=1e-6 * grid.dx)
        ):
            fail(
                scenario.name,
                where,
                f"{label} has its lower-left node at ({corner[0]:.10g}, "
                f"{corner[1]:.10g}) and a spacing of {other.dx:.10g}; the grid's is "
                f"at ({float(at[0]):.10g}, {float(at[1]):.10g}) with a spacing of "
                f"{grid.dx:.10g}: resample it onto the grid's nodes",
            )
        with reported(scenario.name, where):
            values = nodata_as_nan(roof_values, header.get("nodata_value"), label)
        gaps = np.isnan(values)
        if gaps.all():
            fail(scenario.name, where, f"{label} has no data at all")
        if gaps.any():
            values[gaps] = float(values[~gaps].min())
        else:
            gaps = None
    with reported(scenario.name, where):
        return make_seam(name, table, values), gaps


#: The most substeps LinearDiffuser may take in one step of the run.
MAX_SUBSTEPS = 10**5


def _check_substeps(name, grid, diffusion, dt):
    """Refuse a diffusivity that would have LinearDiffuser loop (nearly) forever.

    LinearDiffuser is explicit: it splits a step into substeps of at most
    ``0.2 dx**2 / kd`` (its stability bound).
    """
    kd = diffusion.get("linear_diffusivity", 0.01)
    if not isinstance(kd, (int, float)) or isinstance(kd, bool):
        return  # a field's name: LinearDiffuser's own check names it
    if kd < 0:
        # LinearDiffuser takes it, and diffuses nothing (or anti-diffuses)
        fail(
            name,
            "processes.diffusion",
            f"linear_diffusivity must not be negative, got {kd:g}",
        )
    from landlab_subsidence._checks import in_range

    with reported(name, "processes.diffusion"):
        in_range(kd, "linear_diffusivity")
    if kd == 0:
        return
    with np.errstate(over="ignore"):
        substeps = dt * kd / (0.2 * grid.dx**2)
    if not substeps <= MAX_SUBSTEPS:
        fail(
            name,
            "processes.diffusion",
            f"linear_diffusivity {kd:g} with dt {dt:g} on cells of {grid.dx:g} "
            f"needs {substeps:.3g} substeps of LinearDiffuser a step (it is stable "
            f"for kd dt / dx**2 <= 0.2); at most {MAX_SUBSTEPS:.0e}",
        )
