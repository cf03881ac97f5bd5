"""The fields and budget terms of the package, each described once.

Every field at node the package reads or writes is described here: its
units, its doc string (Landlab's own where a Landlab component uses the
field) and its dtype. The components build their ``_info`` from this table,
and the recorder and the NetCDF writer label what they write with it, so the
three always agree. :data:`BUDGET` does the same for the terms of the
subsidence component's volume budget.

Examples
--------
>>> FIELDS["topographic__subsidence"]["units"]
'm'
>>> field_info("void__roof_elevation", "in", optional=True)["intent"]
'in'
>>> list(BUDGET)
['void', 'slipped', 'absorbed', 'subsided', 'outside', 'nodata', 'pending']
"""

from __future__ import annotations

import numpy as np

__all__ = ["BUDGET", "FIELDS", "INDEX_FIELDS", "field_info"]


def _field(units: str, doc: str, dtype=float) -> dict:
    return {"dtype": dtype, "units": units, "doc": doc}


#: The deformation indices and damage category (see
#: :mod:`landlab_subsidence.analysis.deformation`).
INDEX_FIELDS = {
    "topographic__tilt": _field(
        "-",
        "Tilt of the land surface caused by subsidence: magnitude of "
        "the gradient of topographic__subsidence",
    ),
    "topographic__curvature": _field(
        "1/m",
        "Principal curvature of the subsidence of larger magnitude; "
        "positive where the ground is bent convex (hogging), negative where "
        "concave (sagging)",
    ),
    "topographic__horizontal_strain": _field(
        "-",
        "Principal horizontal strain of the land surface of larger "
        "magnitude; extension positive",
    ),
    "subsidence__damage_category": _field(
        "-",
        "Mining-area damage category 0 to 5 (Polish categories 0 to V), "
        "the worst of tilt, curvature and horizontal strain governing",
        np.int8,
    ),
}

#: Every field at node the package knows, by name.
FIELDS = {
    "topographic__elevation": _field("m", "Land surface topographic elevation"),
    "void__opening_rate": _field(
        "m/yr",
        "Thickness of void opened underground per unit time (volume "
        "per plan area per time); rate * dt opens in a step",
    ),
    "void__roof_elevation": _field(
        "m", "Elevation of the roof of the void opened at void__opening_rate"
    ),
    "topographic__subsidence": _field(
        "m", "Cumulative lowering of the land surface (positive down)"
    ),
    "topographic__subsidence_increment": _field(
        "m", "Lowering of the land surface in the last step (positive down)"
    ),
    "topographic__horizontal_displacement_x": _field(
        "m", "Cumulative horizontal displacement of the land surface in x"
    ),
    "topographic__horizontal_displacement_y": _field(
        "m", "Cumulative horizontal displacement of the land surface in y"
    ),
    **INDEX_FIELDS,
    "bedrock__elevation": _field("m", "elevation of the bedrock surface"),
    "soil__depth": _field("m", "Depth of soil or weathered bedrock"),
    "drainage_area": _field("m**2", "Upstream accumulated surface area contributing"),
    "depression__depth": _field("m", "Depth of depression below its spillway point"),
}

#: The terms of the subsidence component's volume budget, in its order.
BUDGET = {
    "void": "Void opened and propagated so far",
    "slipped": "Volume of surface lowering by the slip of sloping ground",
    "absorbed": "Void volume taken up by bulking",
    "subsided": "Volume of surface lowering on the grid",
    "outside": "Volume of surface lowering beyond the grid's edges",
    "nodata": "Volume of surface lowering at the DEM's no-data nodes",
    "pending": "Volume of subsidence still to come under the time function",
}


def field_info(name: str, intent: str, optional: bool) -> dict:
    """The ``_info`` entry of a Landlab component for the field ``name``.

    Parameters
    ----------
    name : str
        A field of :data:`FIELDS`.
    intent : {"in", "out", "inout"}
    optional : bool

    Returns
    -------
    dict
        ``dtype``, ``intent``, ``optional``, ``units``, ``mapping`` (node) and
        ``doc``.

    Examples
    --------
    >>> info = field_info("topographic__elevation", "inout", optional=False)
    >>> info["units"], info["mapping"], info["optional"]
    ('m', 'node', False)
    """
    return {**FIELDS[name], "intent": intent, "optional": optional, "mapping": "node"}
