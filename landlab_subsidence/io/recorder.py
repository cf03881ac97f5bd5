"""Fields of a raster as an xarray Dataset, one step or a time series.

:func:`grid_to_dataset` turns fields at node into a Dataset with dims
``(y, x)`` (or ``(time, y, x)``), coordinates in the grid's units and the
units and doc strings of the fields as attributes; :class:`SubsidenceRecorder`
keeps such snapshots across the steps of a run. Both work on any Landlab
raster, with or without :class:`~landlab_subsidence.FiniteCellSubsidence`, and
their Datasets round-trip through NetCDF (``Dataset.to_netcdf`` and
``xarray.open_dataset``); :func:`dataset_to_grid` rebuilds the grid.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from collections.abc import Sequence
from importlib.metadata import version

import numpy as np
import xarray as xr
from landlab import RasterModelGrid

from landlab_subsidence._checks import finite_number
from landlab_subsidence._checks import require_raster
from landlab_subsidence.analysis.deformation import deformation_fields
from landlab_subsidence.fields import FIELDS
from landlab_subsidence.io.cf import CONVENTIONS
from landlab_subsidence.io.cf import GRID_MAPPING
from landlab_subsidence.io.cf import cf_units
from landlab_subsidence.io.cf import grid_mapping_attrs
from landlab_subsidence.io.cf import node_coords
from landlab_subsidence.io.cf import time_attrs

__all__ = [
    "SubsidenceRecorder",
    "dataset_to_grid",
    "grid_to_dataset",
    "indices_dataset",
]


def grid_to_dataset(
    grid: RasterModelGrid,
    fields: Sequence[str] | Mapping[str, np.ndarray] | None = None,
    time: float | None = None,
    time_units: str = "yr",
    attrs: Mapping | None = None,
    crs=None,
) -> xr.Dataset:
    """Return fields at node of a raster as an xarray Dataset.

    Parameters
    ----------
    grid : RasterModelGrid
    fields : sequence of str, or mapping of str to array at node, optional
        Names of fields at node, or arrays at node by name (their dtype is
        kept). All fields at node by default.
    time : float, optional
        If given, the Dataset has a leading ``time`` dim of length one.
    time_units : str, optional
        Units of ``time``.
    attrs : mapping, optional
        Attributes added to the Dataset's own.
    crs : pyproj.CRS or str, optional
        The grid's coordinate reference system, kept as the CF grid-mapping
        coordinate ``spatial_ref`` that every variable names.

    Returns
    -------
    xarray.Dataset
        Dims ``(y, x)`` or ``(time, y, x)``; coordinates ``x`` and ``y`` at
        the nodes, in the grid's ``axis_units`` (``"m"``, the units of the
        component's fields, where the grid leaves them unset). Each variable
        has ``units`` and, for the fields this package knows, a
        ``long_name`` (the field's doc string). The Dataset's attributes
        hold the grid's spacing and lower-left corner.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> _ = grid.add_ones("topographic__subsidence", at="node")
    >>> ds = grid_to_dataset(grid, time=2.0)
    >>> ds["topographic__subsidence"].dims
    ('time', 'y', 'x')
    >>> ds["x"].values
    array([ 0., 10., 20., 30.])
    >>> ds["topographic__subsidence"].attrs["units"]
    'm'
    """
    require_raster(grid)
    if fields is None:
        fields = list(grid.at_node.keys())
    if isinstance(fields, str):
        raise TypeError("fields must be a sequence of names or a mapping, not a str")
    if isinstance(fields, Mapping):
        arrays = {}
        for name, values in fields.items():
            array = np.asarray(values)
            if array.size != grid.number_of_nodes:
                raise ValueError(
                    f"fields[{name!r}] must have one value per node "
                    f"({grid.number_of_nodes}), got size {array.size}"
                )
            arrays[name] = array
        units = {name: FIELDS.get(name, {}).get("units") for name in arrays}
    else:
        names = list(fields)
        _check_names(grid, names, "fields")
        arrays = {name: grid.at_node[name] for name in names}
        units = {name: _units(grid, name) for name in names}
    if time is not None:
        time = _time(time)

    shape = grid.shape
    dims = ("y", "x") if time is None else ("time", "y", "x")
    data = {}
    for name, values in arrays.items():
        values = np.array(values).reshape(shape)
        if time is not None:
            values = values[np.newaxis]
        data[name] = (dims, values, _attrs(name, units[name]))
    coords = _coords(grid)
    if time is not None:
        coords["time"] = ("time", [time], time_attrs(time_units))
    ds = xr.Dataset(data, coords=coords, attrs=_dataset_attrs(grid, attrs))
    return _with_crs(ds, crs)


def dataset_to_grid(dataset: xr.Dataset, time: int | None = -1) -> RasterModelGrid:
    """Rebuild a raster and its fields at node from a Dataset of this module.

    Parameters
    ----------
    dataset : xarray.Dataset
        As :func:`grid_to_dataset` or :class:`SubsidenceRecorder` make it
        (also after a NetCDF round trip).
    time : int, optional
        Position along ``time`` of the snapshot to load (the last by
        default); ignored without a ``time`` dim.

    Returns
    -------
    RasterModelGrid
        With the spacing, lower-left corner and every ``(y, x)`` variable as a
        field at node (units restored).

    A Dataset of a run that did not finish (a scenario run's file marked
    ``run_status = "unfinished"``) gives its grid with an
    :class:`~landlab_subsidence.io.netcdf.UnfinishedRunWarning`.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=5.0, xy_of_lower_left=(100, 0))
    >>> _ = grid.add_field("topographic__elevation", grid.x_of_node, at="node")
    >>> back = dataset_to_grid(grid_to_dataset(grid))
    >>> back.x_of_node[:4]
    array([100., 105., 110., 115.])
    >>> back.at_node["topographic__elevation"][:4]
    array([100., 105., 110., 115.])
    """
    from landlab_subsidence.io.netcdf import UnfinishedRunWarning
    from landlab_subsidence.io.netcdf import run_status

    if run_status(dataset) == "unfinished":
        warnings.warn(
            "the dataset is of an unfinished run (run_status): its last frame "
            "is not the run's end",
            UnfinishedRunWarning,
            stacklevel=2,
        )
    if "x" not in dataset.coords or "y" not in dataset.coords:
        raise ValueError("dataset must have x and y coordinates")
    x = np.asarray(dataset["x"].values, dtype=float)
    y = np.asarray(dataset["y"].values, dtype=float)
    spacing = dataset.attrs.get("xy_spacing")
    if spacing is None:
        if x.size < 2 or y.size < 2:
            raise ValueError("dataset needs xy_spacing or two x and y coordinates")
        spacing = (x[1] - x[0], y[1] - y[0])
    grid = RasterModelGrid(
        (y.size, x.size),
        xy_spacing=tuple(float(s) for s in np.broadcast_to(spacing, 2)),
        xy_of_lower_left=(float(x[0]), float(y[0])),
    )
    if "time" in dataset.dims:
        dataset = dataset.isel(time=time)
    for name, variable in dataset.data_vars.items():
        if variable.dims == ("y", "x"):
            grid.add_field(
                name,
                np.asarray(variable.values).reshape(-1),
                at="node",
                units=variable.attrs.get("units", "?"),
            )
    return grid


def indices_dataset(
    grid: RasterModelGrid,
    subsidence="topographic__subsidence",
    ux="topographic__horizontal_displacement_x",
    uy="topographic__horizontal_displacement_y",
    time: float | None = None,
):
    """The deformation indices and damage category as an xarray Dataset.

    Dims ``(y, x)``, or ``(time, y, x)`` if ``time`` is given, with the
    coordinates, units and doc strings of
    :func:`grid_to_dataset`; arguments as for
    :func:`~landlab_subsidence.analysis.deformation.deformation_fields`.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> ds = indices_dataset(grid, 0.004 * grid.x_of_node, 0.0, 0.0, time=1.0)
    >>> ds["subsidence__damage_category"].dims
    ('time', 'y', 'x')
    >>> ds["topographic__curvature"].attrs["units"]
    '1/m'
    """
    return grid_to_dataset(grid, deformation_fields(grid, subsidence, ux, uy), time)


class SubsidenceRecorder:
    """Snapshots of fields at node across the steps of a run, as a Dataset.

    Parameters
    ----------
    grid : RasterModelGrid
    fields : sequence of str, optional
        Names of the fields at node to record; every field at node that
        exists when the recorder is made, by default.
    time_units : str, optional
        Units of the times given to :meth:`record`.
    attrs : mapping, optional
        Attributes of the Dataset.
    crs : pyproj.CRS or str, optional
        The grid's coordinate reference system (see :func:`grid_to_dataset`).

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> from landlab_subsidence import FiniteCellSubsidence
    >>> grid = RasterModelGrid((5, 5))
    >>> _ = grid.add_zeros("topographic__elevation", at="node")
    >>> sub = FiniteCellSubsidence(grid)
    >>> recorder = SubsidenceRecorder(grid, ["topographic__subsidence"])
    >>> sub.add_void(1.0, -2.0)
    >>> for t in (1.0, 2.0):
    ...     sub.run_one_step(1.0)
    ...     recorder.record(t)
    >>> ds = recorder.dataset
    >>> ds["topographic__subsidence"].dims, ds.sizes["time"]
    (('time', 'y', 'x'), 2)
    >>> float(ds["topographic__subsidence"].isel(time=-1, y=2, x=2))
    1.0
    """

    def __init__(
        self,
        grid: RasterModelGrid,
        fields: Sequence[str] | None = None,
        time_units: str = "yr",
        attrs: Mapping | None = None,
        crs=None,
    ):
        require_raster(grid)
        if isinstance(fields, str):
            raise TypeError("fields must be a sequence of field names, not a str")
        names = list(grid.at_node.keys()) if fields is None else list(fields)
        _check_names(grid, names, "fields")
        if len(set(names)) != len(names):
            raise ValueError(f"fields must not repeat a name, got {names}")
        if not isinstance(time_units, str):
            raise TypeError(f"time_units must be a str, got {time_units!r}")
        self._grid = grid
        self._names = names
        self._time_units = time_units
        self._attrs = dict(attrs or {})
        self._crs = crs
        self._times: list[float] = []
        self._frames: dict[str, list[np.ndarray]] = {name: [] for name in names}

    @property
    def fields(self) -> list[str]:
        """Names of the recorded fields."""
        return list(self._names)

    @property
    def times(self) -> np.ndarray:
        """Times recorded so far."""
        return np.array(self._times, dtype=float)

    def record(self, time: float) -> None:
        """Take a snapshot of the fields at ``time``.

        Parameters
        ----------
        time : float
            Time of the snapshot; it must be later than the last one.

        Examples
        --------
        A snapshot is a copy: changing the field later does not change it.

        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 3))
        >>> w = grid.add_zeros("topographic__subsidence", at="node")
        >>> recorder = SubsidenceRecorder(grid)
        >>> recorder.record(0.0)
        >>> w += 0.5
        >>> recorder.record(1.0)
        >>> recorder.dataset["topographic__subsidence"].values[:, 1, 1]
        array([0. , 0.5])
        >>> recorder.record(1.0)
        Traceback (most recent call last):
        ...
        ValueError: time must increase from one record to the next, got 1.0 after 1.0
        """
        time = _time(time)
        if self._times and not time > self._times[-1]:
            raise ValueError(
                f"time must increase from one record to the next, got {time} "
                f"after {self._times[-1]}"
            )
        _check_names(self._grid, self._names, "fields")
        shape = self._grid.shape
        frames = {
            name: self._grid.at_node[name].reshape(shape).copy() for name in self._names
        }
        for name, frame in frames.items():
            self._frames[name].append(frame)
        self._times.append(time)

    @property
    def dataset(self) -> xr.Dataset:
        """The snapshots as a Dataset with dims ``(time, y, x)``."""
        grid = self._grid
        data = {
            name: (
                ("time", "y", "x"),
                np.stack(frames) if frames else np.zeros((0,) + grid.shape),
                _attrs(name, _units(grid, name)),
            )
            for name, frames in self._frames.items()
        }
        coords = _coords(grid)
        coords["time"] = ("time", self.times, time_attrs(self._time_units))
        ds = xr.Dataset(data, coords=coords, attrs=_dataset_attrs(grid, self._attrs))
        return _with_crs(ds, self._crs)

    def to_netcdf(self, path, **kwargs) -> None:
        """Write :attr:`dataset` to a NetCDF file (``xarray.Dataset.to_netcdf``).

        Parameters
        ----------
        path : path
            File to write.
        **kwargs
            Passed on to :meth:`xarray.Dataset.to_netcdf`.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> import xarray as xr
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 3))
        >>> _ = grid.add_ones("topographic__subsidence", at="node")
        >>> recorder = SubsidenceRecorder(grid)
        >>> recorder.record(2.0)
        >>> with tempfile.TemporaryDirectory() as folder:
        ...     path = pathlib.Path(folder) / "run.nc"
        ...     recorder.to_netcdf(path)
        ...     with xr.open_dataset(path) as ds:
        ...         print(ds.time.values, ds["topographic__subsidence"].attrs["units"])
        [2.] m
        """
        self.dataset.to_netcdf(path, **kwargs)


# --------------------------------------------------------------------------
def _check_names(grid, names, what):
    for name in names:
        if not isinstance(name, str):
            raise TypeError(f"{what} must hold field names, got {name!r}")
        if name not in grid.at_node:
            raise ValueError(f"{what}: no field {name!r} at node")


def _time(time):
    return finite_number(time, "time")


def _units(grid, name):
    units = grid.at_node.units.get(name)
    if units in (None, "?"):
        units = FIELDS.get(name, {}).get("units")
    return units


def _attrs(name, units):
    # an array of unknown units is not labelled dimensionless
    attrs = {} if units is None else {"units": cf_units(units)}
    attrs["long_name"] = FIELDS[name]["doc"] if name in FIELDS else name
    return attrs


def _length_units(grid):
    units = tuple(str(u) for u in grid.axis_units)
    return tuple("m" if u == "-" else u for u in units)


def _coords(grid):
    return node_coords(grid, _length_units(grid))


def _with_crs(ds, crs):
    if crs is None:
        return ds
    ds = ds.assign_coords({GRID_MAPPING: ((), np.int32(0), grid_mapping_attrs(crs))})
    for var in ds.data_vars.values():
        if var.dims[-2:] == ("y", "x"):
            var.attrs["grid_mapping"] = GRID_MAPPING
    return ds


def _dataset_attrs(grid, extra):
    attrs = {
        "Conventions": CONVENTIONS,
        "title": "landlab_subsidence fields at node",
        "source": f"landlab_subsidence {version('landlab-subsidence')}",
        "grid_type": "uniform_rectilinear",
        "xy_spacing": np.array([grid.dx, grid.dy]),
        "xy_of_lower_left": np.array(grid.xy_of_lower_left, dtype=float),
    }
    attrs.update(extra or {})
    return attrs
