"""An ensemble's NetCDF file: CF-clean on disk, :func:`run_ensemble`'s Dataset back.

:func:`~landlab_subsidence.ensemble.run_ensemble`'s Dataset holds what CF
does not take as it is: coordinates named by the members' dotted overrides
(``subsidence.cell_height``; CF names are letters, digits and underscores),
strings (each member's overrides as JSON, its error) and a string coordinate
``category`` along its own dimension (the damage categories' labels). So
:func:`write_ensemble` writes it as CF has it, and :func:`read_ensemble`
reads it back as it was:

* an override's values are a variable ``override__<key>`` (dots and other
  characters of the key as ``__``) along ``member``, its key in the
  attribute ``override_key``;
* strings are character arrays (``overrides``, ``error``, and overrides that
  are not numbers);
* ``category`` is the categories' numbers 0 to 5, with their labels as
  ``flag_meanings`` and as the variable ``category_label``.
"""

from __future__ import annotations

import json
import os
import re

import numpy as np
import xarray as xr

from landlab_subsidence.io.cf import CATEGORY_FILL
from landlab_subsidence.io.cf import CONVENTIONS

__all__ = ["read_ensemble", "to_cf", "write_ensemble"]

_OVERRIDE = "override__"
_LABEL = "category_label"

# what run_ensemble's coordinates of the members and the summaries are
_COORDINATE_ATTRS = {
    "member": {"long_name": "ensemble member", "units": "1"},
    "percentile": {
        "long_name": "percentile over the members that ran",
        "units": "percent",
    },
    "overrides": {"long_name": "the member's overrides of the scenario (JSON)"},
    "error": {"long_name": "why the member failed (empty: it ran)"},
}


# the units of the scenario keys members override most (by the key's last
# part: the default scenario's comments give them); others go without
_OVERRIDE_UNITS = {
    "cell_height": "m",
    "subsidence_factor": "1",
    "time_constant": "1/yr",
    "horizontal_coefficient": "1",
    "dt": "yr",
    "steps": "1",
    "every": "1",
    "seed": "1",
    "roof_elevation": "m",
    "thickness": "m",
    "base": "m",
    "relief": "m",
    "spacing": "m",
    "x": "m",
    "y": "m",
    "advance_rate": "m/yr",
    "start": "yr",
    "end": "yr",
    "linear_diffusivity": "m**2/yr",
}


def _variable_name(key: str, taken: set[str]) -> str:
    """A CF name (letters, digits, underscores) for an override's key."""
    name = _OVERRIDE + re.sub(r"[^A-Za-z0-9_]", "__", key)
    base, k = name, 1
    while name in taken:
        k += 1
        name = f"{base}_{k}"
    return name


def _override_keys(ds: xr.Dataset) -> list[str]:
    """The keys the members override: those of the ``overrides`` coordinate's JSON."""
    if "overrides" not in ds.variables:
        return []
    keys = set()
    for text in ds["overrides"].values.ravel():
        keys.update(json.loads(str(text)))
    return sorted(keys)


def to_cf(ds: xr.Dataset) -> xr.Dataset:
    """:func:`run_ensemble`'s Dataset as :func:`write_ensemble` writes it.

    Parameters
    ----------
    ds : xarray.Dataset
        As :func:`~landlab_subsidence.ensemble.run_ensemble` returns it.

    Returns
    -------
    xarray.Dataset

    Examples
    --------
    >>> import numpy as np
    >>> import xarray as xr
    >>> ds = xr.Dataset(
    ...     {"w": ("member", [1.0, 2.0], {"units": "m", "long_name": "w"})},
    ...     coords={"member": [0, 1], "subsidence.cell_height": ("member", [5.0, 8.0]),
    ...             "overrides": ("member", ['{"subsidence.cell_height": 5.0}',
    ...                                      '{"subsidence.cell_height": 8.0}'])},
    ... )
    >>> cf = to_cf(ds)
    >>> cf["override__subsidence__cell_height"].attrs["override_key"]
    'subsidence.cell_height'
    >>> cf.attrs["Conventions"]
    'CF-1.8'
    """
    if not isinstance(ds, xr.Dataset):
        raise TypeError(f"ds must be an xarray.Dataset, got {type(ds).__name__}")
    if "member" not in ds.dims:
        raise ValueError("ds must have a 'member' dimension (run_ensemble's Dataset)")
    ds = ds.copy()
    # the members' files' encodings (an unlimited time, their character
    # dimensions' names) are not this file's
    for var in ds.variables.values():
        var.encoding = {}
    taken = set(ds.variables)
    renames = {}
    for name in _override_keys(ds):
        if name not in ds.coords or ds[name].dims != ("member",):
            continue
        # an override: a variable (not a coordinate: CF wants units on those,
        # and an override's units are the scenario key's) named as CF names
        new = _variable_name(name, taken)
        taken.add(new)
        renames[name] = new
    ds = ds.reset_coords(list(renames)).rename(renames)
    for key, new in renames.items():
        ds[new].attrs = {
            "long_name": f"the member's override of {key}",
            "override_key": key,
        }
        units = _OVERRIDE_UNITS.get(key.rsplit(".", 1)[-1])
        if units is not None and ds[new].dtype.kind in "iuf":
            ds[new].attrs["units"] = units
    for name, attrs in _COORDINATE_ATTRS.items():
        if name in ds.variables:
            ds[name].attrs = {**ds[name].attrs, **attrs}
    if "category" in ds.dims:
        labels = [str(v) for v in ds["category"].values]
        numbers = np.arange(len(labels), dtype=np.int8)
        ds = ds.assign_coords(
            category=("category", numbers),
            **{_LABEL: ("category", np.array(labels, dtype=object))},
        )
        ds["category"].attrs = {
            "long_name": "damage category (0 to 5: the labels in category_label)",
            "units": "1",
        }
        ds[_LABEL].attrs = {"long_name": "damage category's label"}
    for var in ds.variables.values():
        if "flag_values" in var.attrs and var.dtype.kind == "f":
            # the damage category, NaN where a member failed or a DEM has no
            # data: integers again, with the run's and the GeoTIFF's no-data
            # value, and its flags of its type (CF)
            var.encoding = {"dtype": "int16", "_FillValue": CATEGORY_FILL}
            var.attrs["flag_values"] = np.asarray(var.attrs["flag_values"], np.int16)
        if var.dtype.kind in "OUS":
            # a string per member: characters (CF has no variable-length
            # strings), along a dimension of the longest one's length
            var.encoding = {"dtype": "S1"}
    ds.attrs = {"Conventions": CONVENTIONS, **ds.attrs}
    return ds


def write_ensemble(ds: xr.Dataset, path: str | os.PathLike) -> None:
    """Write :func:`run_ensemble`'s Dataset to a CF-clean NetCDF file.

    Parameters
    ----------
    ds : xarray.Dataset
        As :func:`~landlab_subsidence.ensemble.run_ensemble` returns it.
    path : path
        The file to write (replaced if it exists).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import xarray as xr
    >>> ds = xr.Dataset(
    ...     {"w": ("member", [1.0, 2.0], {"units": "m", "long_name": "w"})},
    ...     coords={"member": [0, 1], "time.steps": ("member", [3, 4]),
    ...             "overrides": ("member", ['{"time.steps": 3}', '{"time.steps": 4}']),
    ...             "error": ("member", ["", "ValueError: no"])},
    ... )
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "ensemble.nc"
    >>> write_ensemble(ds, path)
    >>> back = read_ensemble(path)
    >>> back["time.steps"].values.tolist(), back["error"].values.tolist()
    ([3, 4], ['', 'ValueError: no'])
    """
    from landlab_subsidence.io.atomic import atomic_write

    # whole or not at all: a full disk leaves no truncated file
    with atomic_write(path) as temporary:
        to_cf(ds).to_netcdf(temporary)


def read_ensemble(path: str | os.PathLike) -> xr.Dataset:
    """Load an ensemble's file :func:`write_ensemble` wrote, as it was written from.

    The overrides are coordinates named by their keys again, and
    ``category`` holds the labels (the CF attributes stay).

    Parameters
    ----------
    path : path

    Returns
    -------
    xarray.Dataset

    Examples
    --------
    See :func:`write_ensemble`.
    """
    ds = xr.load_dataset(path)
    renames = {
        name: var.attrs["override_key"]
        for name, var in ds.variables.items()
        if name.startswith(_OVERRIDE) and "override_key" in var.attrs
    }
    for name in renames:
        ds[name].attrs = {}
    ds = ds.set_coords(list(renames)).rename(renames)
    if _LABEL in ds.variables:
        labels = [str(v) for v in ds[_LABEL].values]
        ds = ds.drop_vars(_LABEL).assign_coords(category=("category", labels))
    return ds
