"""Output of scenario runs: one frame per output time, appended to NetCDF.

:func:`output_frame` assembles what a run records at one time as an
:class:`xarray.Dataset` (dims ``time``, ``y``, ``x``): the subsidence, its
last increment, the horizontal displacements, the topography (and the
bedrock, soil, drainage area and lake depth when the model has them), the
deformation indices and damage category of
:func:`landlab_subsidence.analysis.deformation.deformation_fields`, and the volume
budget so far. :class:`NetCDFAppender` appends such frames to a
NetCDF file along an unlimited ``time`` dimension and flushes after each, so a
run stopped half-way (an exception, Ctrl-C, even a killed process) leaves a
readable file holding every frame written before it stopped. The file is
classic NetCDF (64-bit offset), whose record layout makes that so: the number
of records in the header is only updated once a record is complete.
"""

from __future__ import annotations

import os
import pathlib

import numpy as np
import xarray as xr
from landlab import RasterModelGrid

from landlab_subsidence.analysis.deformation import deformation_fields
from landlab_subsidence.fields import BUDGET
from landlab_subsidence.fields import FIELDS
from landlab_subsidence.io.cf import CONVENTIONS
from landlab_subsidence.io.cf import GRID_MAPPING
from landlab_subsidence.io.cf import cf_units
from landlab_subsidence.io.cf import grid_mapping_attrs
from landlab_subsidence.io.cf import node_coords
from landlab_subsidence.io.cf import time_attrs

__all__ = [
    "RECORDED",
    "STATE_PREFIX",
    "NetCDFAppender",
    "frame_state",
    "last_frame",
    "output_frame",
    "with_state",
]

#: Fields at node a frame records (units and doc strings from
#: :data:`landlab_subsidence.fields.FIELDS`): the first five always, the
#: others when the grid has them.
RECORDED = (
    "topographic__subsidence",
    "topographic__subsidence_increment",
    "topographic__horizontal_displacement_x",
    "topographic__horizontal_displacement_y",
    "topographic__elevation",
    "bedrock__elevation",
    "soil__depth",
    "drainage_area",
    "depression__depth",
)

_ALWAYS = 5


def output_frame(
    grid: RasterModelGrid,
    time: float,
    budget: dict[str, float] | None = None,
    nodata: np.ndarray | None = None,
    crs=None,
) -> xr.Dataset:
    """What a run records at one output time, as a one-frame Dataset.

    The frame follows CF 1.8 (:mod:`~landlab_subsidence.io.cf`): ``x`` and
    ``y`` are projection coordinates in metres, every variable has a
    ``long_name`` and ``units``, and with a CRS every map names the
    grid-mapping variable ``spatial_ref`` that holds it.

    Parameters
    ----------
    grid : RasterModelGrid
        The model's grid, with at least the subsidence component's fields.
    time : float
        Model time of the frame.
    budget : dict, optional
        The subsidence component's ``volume_budget``; recorded as
        ``budget__<key>`` variables along ``time``.
    nodata : array of bool at node, optional
        The DEM's no-data nodes: every map holds NaN there (the damage
        category, an integer, its ``_FillValue`` -1).
    crs : pyproj.CRS or str, optional
        The grid's coordinate reference system.

    Returns
    -------
    xarray.Dataset
        Dims ``time`` (length 1), ``y``, ``x``.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> from landlab_subsidence import FiniteCellSubsidence
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> _ = grid.add_zeros("topographic__elevation", at="node")
    >>> sub = FiniteCellSubsidence(grid)
    >>> frame = output_frame(grid, 0.0, sub.volume_budget, crs="EPSG:32613")
    >>> frame["topographic__subsidence"].dims
    ('time', 'y', 'x')
    >>> frame.x.values
    array([ 0., 10., 20., 30.])
    >>> frame["topographic__subsidence"].attrs["grid_mapping"]
    'spatial_ref'
    >>> frame["topographic__tilt"].attrs["units"]
    '1'
    """
    shape = grid.shape
    if nodata is not None:
        nodata = np.asarray(nodata, dtype=bool).reshape(shape)
        if not nodata.any():
            nodata = None
    maps = {}
    for k, name in enumerate(RECORDED):
        if name not in grid.at_node:
            if k < _ALWAYS:
                raise ValueError(f"grid has no {name} field to record")
            continue
        maps[name] = np.asarray(grid.at_node[name], dtype=float).reshape(shape).copy()
    # what the subsidence does to the ground: tilt, curvature, strain and the
    # damage category of the cumulative movement so far
    maps.update(deformation_fields(grid))
    data = {}
    for name, values in maps.items():
        meta = FIELDS[name]
        values = np.asarray(values, dtype=meta["dtype"]).reshape(shape)
        attrs = {"units": cf_units(meta["units"]), "long_name": meta["doc"]}
        if name == "subsidence__damage_category":
            attrs.update(_CATEGORY_FLAGS)
        if nodata is not None:
            values = values.copy()
            if values.dtype.kind == "f":
                values[nodata] = np.nan
                attrs["_FillValue"] = np.nan
            else:
                values[nodata] = _INT_FILL
                attrs["_FillValue"] = values.dtype.type(_INT_FILL)
        if crs is not None:
            attrs["grid_mapping"] = GRID_MAPPING
            # as xarray writes it: xarray.open_dataset then makes the grid
            # mapping a coordinate, where rioxarray's .rio.crs finds it
            attrs["coordinates"] = GRID_MAPPING
        data[name] = (("time", "y", "x"), values[np.newaxis], attrs)
    for key, value in (budget or {}).items():
        data[f"budget__{key}"] = (
            ("time",),
            np.array([float(value)]),
            {"units": "m**3", "long_name": BUDGET.get(key, key)},
        )
    if crs is not None:
        data[GRID_MAPPING] = ((), np.int32(0), grid_mapping_attrs(crs))
    coords = node_coords(grid)
    coords["time"] = ("time", np.array([float(time)]), time_attrs())
    return xr.Dataset(data, coords=coords)


# the Polish mining-area categories, as CF flags
_CATEGORY_FLAGS = {
    "flag_values": np.arange(6, dtype=np.int8),
    "flag_meanings": "category_0 category_I category_II category_III "
    "category_IV category_V",
}
_INT_FILL = -1


class NetCDFAppender:
    """Append one-frame Datasets to a NetCDF file, flushing after each.

    The first frame fixes the variables; every frame must have the same
    variables, each along ``time`` (then written frame by frame) or not
    (written once). The file is created (replacing any old one) when the
    appender is made.

    Why not Landlab's ``write_netcdf(..., append=True)``: that writes a
    grid's fields only, re-opens and rewrites the file at every call, and a
    run killed while it writes can leave a file nobody can read. This
    appender writes whole xarray Datasets (so the volume budget and the
    deformation indices, with their CF attributes, go along with the
    fields), keeps the file open, and after every frame the file on disk is
    complete up to that frame.

    Parameters
    ----------
    path : path
        File to write.
    attrs : dict, optional
        Global attributes (strings and numbers; others are written as
        their ``str``). ``Conventions`` is ``"CF-1.8"`` unless given.
    resume : bool, optional
        Open the file ``path`` a run wrote before and append after its last
        complete frame (its variables and attributes stay as they are;
        ``attrs`` is not used). A frame a killed run was writing when it
        stopped is not counted, and is written over.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import xarray as xr
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4))
    >>> for name in RECORDED:
    ...     _ = grid.add_zeros(name, at="node")
    >>> folder = tempfile.mkdtemp()
    >>> path = pathlib.Path(folder) / "run.nc"
    >>> with NetCDFAppender(path, {"title": "demo"}) as out:
    ...     for t in (0.0, 1.0, 2.0):
    ...         out.append(output_frame(grid, t))
    >>> with xr.open_dataset(path) as ds:
    ...     print(ds.sizes["time"], ds.attrs["title"])
    3 demo
    """

    def __init__(self, path, attrs: dict | None = None, *, resume: bool = False):
        import netCDF4

        if resume:
            self._open_to_resume(path)
            return
        self._path = pathlib.Path(path)
        self._path.parent.mkdir(parents=True, exist_ok=True)
        if self._path.exists():
            os.remove(self._path)
        self._nc = netCDF4.Dataset(self._path, "w", format="NETCDF3_64BIT_OFFSET")
        for key, value in {"Conventions": CONVENTIONS, **(attrs or {})}.items():
            if value is None:
                continue
            if not isinstance(value, (str, int, float, np.integer, np.floating)):
                value = str(value)
            if isinstance(value, bool):
                value = int(value)
            self._nc.setncattr(key, value)
        self._count = 0
        self._names: list[str] | None = None

    def _open_to_resume(self, path):
        """Open a file written before, to append after its last complete frame."""
        import netCDF4

        self._path = pathlib.Path(path)
        self._nc = netCDF4.Dataset(self._path, "a")
        # a record a killed run wrote only in part lies beyond the count the
        # header holds: it is overwritten
        self._count = len(self._nc.dimensions["time"])
        self._names = list(self._nc.variables)

    @property
    def path(self) -> pathlib.Path:
        """The file written."""
        return self._path

    @property
    def frames(self) -> int:
        """Number of frames written so far."""
        return self._count

    def append(self, frame: xr.Dataset) -> None:
        """Write one frame (a Dataset with ``time`` of length 1) and flush.

        Parameters
        ----------
        frame : xarray.Dataset
            As :func:`output_frame` makes it, with the first frame's variables.

        Examples
        --------
        Each frame is on disk as soon as it is appended, while the file is
        still open:

        >>> import pathlib, tempfile
        >>> import xarray as xr
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 4))
        >>> for name in RECORDED[:5]:
        ...     _ = grid.add_zeros(name, at="node")
        >>> with tempfile.TemporaryDirectory() as folder:
        ...     out = NetCDFAppender(pathlib.Path(folder) / "run.nc")
        ...     out.append(output_frame(grid, 0.0))
        ...     grid.at_node["topographic__subsidence"][5] = 0.5
        ...     out.append(output_frame(grid, 1.0))
        ...     with xr.open_dataset(out.path) as ds:
        ...         print(ds["topographic__subsidence"].values[:, 1, 1])
        ...     out.close()
        [0.  0.5]
        """
        if frame.sizes.get("time") != 1:
            raise ValueError(
                f"a frame must have one time, got {frame.sizes.get('time')}"
            )
        names = list(frame.variables)
        if self._names is None:
            self._define(frame)
            self._names = names
        elif sorted(names) != sorted(self._names):
            raise ValueError(
                f"frame variables {sorted(names)} differ from the first frame's "
                f"{sorted(self._names)}"
            )
        k = self._count
        for name in self._names:
            var = frame.variables[name]
            if "time" in var.dims:
                self._nc.variables[name][k] = var.values[0]
            elif k == 0:
                self._nc.variables[name][...] = var.values
        self._count += 1
        self._nc.sync()

    def close(self) -> None:
        """Close the file (safe to call twice).

        Examples
        --------
        >>> import pathlib, tempfile
        >>> import xarray as xr
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 4))
        >>> for name in RECORDED[:5]:
        ...     _ = grid.add_zeros(name, at="node")
        >>> with tempfile.TemporaryDirectory() as folder:
        ...     out = NetCDFAppender(pathlib.Path(folder) / "run.nc")
        ...     out.append(output_frame(grid, 0.0))
        ...     out.close()
        ...     out.close()
        ...     with xr.open_dataset(out.path) as ds:
        ...         print(out.frames, ds.sizes["time"])
        1 1
        """
        if self._nc.isopen():
            self._nc.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def _define(self, frame):
        nc = self._nc
        nc.createDimension("time", None)
        for dim, size in frame.sizes.items():
            if dim != "time":
                nc.createDimension(dim, size)
        for name, var in frame.variables.items():
            if "time" in var.dims and var.dims[0] != "time":
                raise ValueError(f"{name}: time must be the first dimension")
            # the damage category stays a small integer, the state's counts
            # and regions are integers (and the grid mapping an integer
            # holding nothing); the rest is double
            kind = _netcdf_kind(var.dtype)
            attrs = dict(var.attrs)
            # netCDF fixes the fill value when it creates a variable
            fill = attrs.pop("_FillValue", None)
            created = nc.createVariable(name, kind, var.dims, fill_value=fill)
            for key, value in attrs.items():
                created.setncattr(key, value)


def _netcdf_kind(dtype) -> str:
    dtype = np.dtype(dtype)
    if dtype == np.int8:
        return "i1"
    # classic NetCDF has no 64-bit integers: counts and indices fit in 32 bits
    return "i4" if dtype.kind in "iu" else "f8"


# -- the state a run resumes from ---------------------------------------------
# Kept apart from the frames' metadata: each frame carries, as ``state__*``
# variables along ``time``, what the model needs beyond the recorded fields to
# carry on from it exactly. Being part of the frame's record, a frame and its
# state are complete together or not at all.

#: Prefix of the state variables in a frame.
STATE_PREFIX = "state__"


def with_state(frame: xr.Dataset, state: dict) -> xr.Dataset:
    """The frame with a model's state added as ``state__<key>`` variables.

    Parameters
    ----------
    frame : xarray.Dataset
        As :func:`output_frame` makes it.
    state : dict of str to array
        Arrays of one value per node (recorded on ``y``, ``x``), 0-d values
        (along ``time`` only) or short 1-d arrays (each on a dimension of its
        own, ``state__<key>_part``).

    Returns
    -------
    xarray.Dataset

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> from landlab_subsidence import FiniteCellSubsidence
    >>> grid = RasterModelGrid((3, 4))
    >>> _ = grid.add_zeros("topographic__elevation", at="node")
    >>> sub = FiniteCellSubsidence(grid)
    >>> frame = with_state(output_frame(grid, 0.0), sub.get_state())
    >>> frame["state__pending_subsidence"].dims, frame["state__last_region"].dims
    (('time', 'y', 'x'), ('time', 'state__last_region_part'))
    >>> frame_state(frame)["last_region"]
    array([-1, -1, -1, -1])
    """
    shape = (frame.sizes["y"], frame.sizes["x"])
    frame = frame.copy()
    for key, value in state.items():
        value = np.asarray(value)
        name = f"{STATE_PREFIX}{key}"
        if value.size == shape[0] * shape[1] and value.ndim == 1:
            dims, value = ("time", "y", "x"), value.reshape(shape)
        elif value.ndim == 0:
            dims = ("time",)
        elif value.ndim == 1:
            dims = ("time", f"{name}_part")
        else:
            raise ValueError(f"state {key} must be 0-d, 1-d or at node")
        frame[name] = (
            dims,
            value[np.newaxis].copy(),
            {"long_name": f"state to resume from: {key}"},
        )
    return frame


def frame_state(frame: xr.Dataset) -> dict[str, np.ndarray]:
    """The state :func:`with_state` added to a frame (of one time), by key.

    Arrays at node come back flat, one value per node, as they went in.

    Examples
    --------
    See :func:`with_state`.
    """
    state = {}
    for name, var in frame.data_vars.items():
        if not name.startswith(STATE_PREFIX):
            continue
        values = var.values
        if "time" in var.dims:
            values = values[0] if frame.sizes.get("time", 1) == 1 else values[-1]
        if var.dims[-2:] == ("y", "x"):
            values = values.reshape(-1)
        state[name[len(STATE_PREFIX) :]] = np.array(values)
    return state


def last_frame(path) -> xr.Dataset:
    """The last complete frame of a file :class:`NetCDFAppender` wrote, loaded.

    Parameters
    ----------
    path : path

    Returns
    -------
    xarray.Dataset
        Dims ``time`` (length 1, the last frame), ``y``, ``x``; the file's
        global attributes; ``attrs["frames"]``, the number of frames in it.

    Raises
    ------
    ValueError
        If the file cannot be read or holds no frame.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4))
    >>> for name in RECORDED[:5]:
    ...     _ = grid.add_zeros(name, at="node")
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "run.nc"
    >>> with NetCDFAppender(path, {"title": "demo"}) as out:
    ...     for t in (0.0, 1.0, 2.0):
    ...         out.append(output_frame(grid, t))
    >>> frame = last_frame(path)
    >>> float(frame.time[0]), frame.attrs["frames"], frame.attrs["title"]
    (2.0, 3, 'demo')
    """
    try:
        with xr.open_dataset(path, engine="netcdf4", decode_times=False) as ds:
            frames = ds.sizes.get("time", 0)
            frame = ds.isel(time=[frames - 1]).load() if frames else None
    except (OSError, RuntimeError, KeyError, ValueError) as err:
        raise ValueError(f"cannot read {path}: {err}") from None
    if frame is None:
        raise ValueError(f"{path} holds no frame")
    frame.attrs["frames"] = frames
    return frame
