"""Validation shared by the whole package (numbers need only numpy).

It holds the rules that ``landlab-subsidence check`` applies without Landlab
or the engine: the lattice's limits (:data:`MAX_PLATES`,
:data:`MAX_RELIEF_PLATES`, :func:`plates_below`), the surface rules, the
drift's parameters, time intervals, and :class:`RasterShape`, a raster's
nodes without Landlab.

Each check names the parameter or field it was given, so that a bad input is
reported in words the caller used, before anything is changed. Input files
are checked to be regular files of a bounded size before they are opened
(:func:`regular_file`): a FIFO blocks its reader, a device never ends.
"""

from __future__ import annotations

import math
import os
import stat
import warnings
from dataclasses import dataclass
from numbers import Real

import numpy as np

#: The most nodes a grid may have (10^8: 0.8 GB a field of floats, and the
#: lattice holds several): a scenario's grid, DEM or resampling of a DEM, and
#: the BMI's grid, are refused beyond it before anything is allocated.
MAX_NODES = 10**8

#: The most time steps a scenario takes, or one BMI ``update_until`` (10^7).
MAX_STEPS = 10**7

#: The deepest void below the top of the land surface the lattice takes, in
#: plates: deeper, its window alone would not fit in memory.
MAX_PLATES = 10**6

#: The most plates the land surface's relief may span (10^4: the Earth's
#: relief in plates of 2 m): a climb's work through the relief grows with the
#: square of its plates, so that a step over 10^5 of them takes minutes even
#: on a grid of a few hundred nodes.
MAX_RELIEF_PLATES = 10**4

#: How a cell of the lattice meets the land surface (the engine's rules).
SURFACE_RULES = ("continuum", "nearest", "linear")

__all__ = [
    "MAX_NODES",
    "MAX_PLATES",
    "MAX_RELIEF_PLATES",
    "MAX_STEPS",
    "RANGES",
    "SURFACE_RULES",
    "Range",
    "RasterShape",
    "check_interval",
    "check_surface_rule",
    "datum_holds",
    "datum_parameters",
    "drift_parameters",
    "interval_share",
    "plates_below",
    "in_range",
    "all_finite",
    "all_positive",
    "finite_at_node",
    "finite_number",
    "positive_integer",
    "positive_number",
    "real_number",
    "regular_file",
    "require_raster",
    "values_at_node",
]


def real_number(value, name: str) -> float:
    """``value`` as a float; TypeError unless it is a real number (not a bool).

    Examples
    --------
    >>> real_number(3, "dt")
    3.0
    >>> real_number("3", "dt")
    Traceback (most recent call last):
    ...
    TypeError: dt must be a real number, got '3'
    """
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    return float(value)


def finite_number(value, name: str) -> float:
    """``value`` as a float; ValueError if NaN or infinite.

    Examples
    --------
    >>> finite_number(float("inf"), "start")
    Traceback (most recent call last):
    ...
    ValueError: start must be finite, got inf
    """
    value = real_number(value, name)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}")
    return value


def positive_number(value, name: str) -> float:
    """``value`` as a float; ValueError unless positive and finite.

    Examples
    --------
    >>> positive_number(0.0, "cell_height")
    Traceback (most recent call last):
    ...
    ValueError: cell_height must be a positive finite number, got 0.0
    """
    value = real_number(value, name)
    if not (value > 0.0 and math.isfinite(value)):
        raise ValueError(f"{name} must be a positive finite number, got {value}")
    return value


def plates_of(cell_height, tan_beta) -> tuple[float | None, float | None]:
    """The medium's plates: ``cell_height`` or ``tan_beta``, one of them.

    Returns the pair checked (each positive and finite, the other None).

    Examples
    --------
    >>> plates_of(5.0, None), plates_of(None, 2.0)
    ((5.0, None), (None, 2.0))
    >>> plates_of(5.0, 2.0)
    Traceback (most recent call last):
    ...
    ValueError: give either cell_height or tan_beta, not both (tan_beta grades \
the plates by depth), got cell_height=5.0
    """
    if tan_beta is None:
        return positive_number(cell_height, "cell_height"), None
    if cell_height is not None:
        raise ValueError(
            "give either cell_height or tan_beta, not both (tan_beta grades "
            f"the plates by depth), got cell_height={cell_height!r}"
        )
    return None, in_range(positive_number(tan_beta, "tan_beta"), "tan_beta", warn=False)


def positive_integer(value, name: str) -> int:
    """``value`` as an int; ValueError unless an integer (not a bool) above 0.

    Python's and numpy's integers are integers; a float is not, even ``2.0``.

    Examples
    --------
    >>> positive_integer(4, "size")
    4
    >>> positive_integer(0, "size")
    Traceback (most recent call last):
    ...
    ValueError: size must be a positive integer, got 0
    >>> positive_integer(2.0, "size")
    Traceback (most recent call last):
    ...
    ValueError: size must be a positive integer, got 2.0
    """
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def all_finite(values, name: str, nodes=None) -> None:
    """Raise naming ``name`` if any value is NaN or infinite.

    ``nodes``, if given, are the node ids of ``values`` (for the message).

    Examples
    --------
    >>> import numpy as np
    >>> all_finite(np.array([0.0, np.nan]), "soil__depth")
    Traceback (most recent call last):
    ...
    ValueError: soil__depth has 1 non-finite value(s) (NaN or infinite), first at node 1
    """
    if not np.all(np.isfinite(values)):
        bad = np.flatnonzero(~np.isfinite(values))
        first = bad[0] if nodes is None else nodes[bad[0]]
        raise ValueError(
            f"{name} has {bad.size} non-finite value(s) (NaN or infinite), "
            f"first at node {first}"
        )


def all_positive(values, name: str) -> None:
    """Raise ValueError naming ``name`` unless every value is positive.

    The message gives the lowest value (NaN, which is not positive, if any).

    Examples
    --------
    >>> all_positive(-3.0, "thickness")
    Traceback (most recent call last):
    ...
    ValueError: thickness must be positive, got -3.0
    >>> all_positive([2.0, 0.0, 1.0], "thickness")
    Traceback (most recent call last):
    ...
    ValueError: thickness must be positive, got 0.0 (lowest of 3 values)
    """
    values = np.asarray(values)
    if not np.all(values > 0.0):
        lowest = values.min()
        of = f" (lowest of {values.size} values)" if values.size > 1 else ""
        raise ValueError(f"{name} must be positive, got {lowest}{of}")


def values_at_node(grid, value, name: str) -> np.ndarray:
    """A float, an array at node or a field name, as a (read-only) array at node.

    Raises, naming ``name``, for a missing field, an array of the wrong size
    or values that are not real numbers; does not look at their values.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((2, 3))
    >>> values_at_node(grid, 2, "thickness")
    array([2., 2., 2., 2., 2., 2.])
    >>> values_at_node(grid, [1.0, 2.0], "thickness")
    Traceback (most recent call last):
    ...
    ValueError: thickness must be a scalar or an array of one value per node (6), ...
    """
    n = grid.number_of_nodes
    if isinstance(value, str):
        if value not in grid.at_node:
            raise ValueError(f"{name}: no field {value!r} at node")
        array = np.asarray(grid.at_node[value])
    else:
        array = np.asarray(value)
        if array.ndim > 0 and array.size != n:
            raise ValueError(
                f"{name} must be a scalar or an array of one value per node "
                f"({n}), got size {array.size}"
            )
    if not np.issubdtype(array.dtype, np.number) or np.issubdtype(
        array.dtype, np.complexfloating
    ):
        raise TypeError(f"{name} must be real numbers, got {array.dtype}")
    return np.broadcast_to(np.asarray(array, dtype=float).reshape(-1), (n,))


def require_raster(grid) -> None:
    """Raise TypeError unless ``grid`` is a Landlab ``RasterModelGrid``.

    Examples
    --------
    >>> require_raster("grid")
    Traceback (most recent call last):
    ...
    TypeError: grid must be a landlab RasterModelGrid, got str

    A :class:`RasterShape` passes too (the nodes a check works on, without
    Landlab).
    """
    if isinstance(grid, RasterShape):
        return
    # imported here: the checks of numbers and of RasterShape need no Landlab
    from landlab import RasterModelGrid

    if not isinstance(grid, RasterModelGrid):
        raise TypeError(
            f"grid must be a landlab RasterModelGrid, got {type(grid).__name__}"
        )


def finite_at_node(grid, value, name: str) -> np.ndarray:
    """:func:`values_at_node` on a raster, raising if any value is not finite.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> finite_at_node(RasterModelGrid((2, 2)), float("nan"), "subsidence")
    Traceback (most recent call last):
    ...
    ValueError: subsidence has 4 non-finite value(s) (NaN or infinite), first at node 0
    """
    require_raster(grid)
    values = values_at_node(grid, value, name)
    all_finite(values, name)
    return values


#: What :func:`regular_file` calls a file that is not one (by ``stat``'s type).
_NOT_FILES = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def regular_file(path, name: str, limit: int | None = None) -> int:
    """The size in bytes of the regular file ``path``; ValueError if it is none.

    Checked with ``stat`` before the file is opened: opening a FIFO blocks
    until something writes to it, and a device such as ``/dev/zero`` is
    read until memory runs out. A path that does not exist is left to the
    reader (it may be a GDAL name such as ``netcdf:file.nc:z``), unless it
    is missing because a folder on its way is a file.

    Parameters
    ----------
    path : path
    name : str
        What the file is, for the message (``"survey"``, ``"plan file"``).
    limit : int, optional
        The most bytes the file may hold.

    Examples
    --------
    >>> import os, tempfile
    >>> folder = tempfile.mkdtemp()
    >>> regular_file(folder, "survey")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: survey '...' is a folder, not a regular file
    >>> regular_file("/dev/zero", "survey")
    Traceback (most recent call last):
    ...
    ValueError: survey '/dev/zero' is a character device, not a regular file
    >>> path = os.path.join(folder, "s.csv")
    >>> with open(path, "w") as f:
    ...     _ = f.write("x,y,subsidence\\n")
    >>> regular_file(path, "survey", limit=4)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: survey '...s.csv' holds 15 bytes, more than the 4 it may hold
    """
    shown = os.fspath(path)
    try:
        mode = os.stat(path)
    except FileNotFoundError:
        return 0
    except NotADirectoryError:
        raise ValueError(f"{name} {shown!r}: a folder on its path is a file") from None
    except (OSError, ValueError) as err:  # a loop of links, a NUL in the path
        reason = getattr(err, "strerror", None) or str(err)
        raise ValueError(f"{name} {shown!r}: cannot read it ({reason})") from None
    for test, what in _NOT_FILES:
        if test(mode.st_mode):
            raise ValueError(f"{name} {shown!r} is {what}, not a regular file")
    if limit is not None and mode.st_size > limit:
        raise ValueError(
            f"{name} {shown!r} holds {mode.st_size} bytes, more than the {limit} it "
            "may hold"
        )
    return int(mode.st_size)


@dataclass(frozen=True)
class Range:
    """What a parameter may be: within ``limits`` (beyond them is beyond
    physics, an error), and what it usually is (within ``usual``; beyond, a
    warning). ``why`` gives the reason for the limits, ``seen`` where the
    usual values come from; None in a pair is no bound on that side."""

    limits: tuple[float | None, float | None]
    usual: tuple[float | None, float | None]
    why: str
    seen: str


#: The documented range of each physical parameter (``docs/limits.md``), in
#: the grid's length units taken as metres and angles in degrees. Checked by
#: :func:`in_range` where the parameter is validated (the medium, the
#: component, the seams and sources, the bedrock drops, the surveys).
RANGES: dict[str, Range] = {
    "tan_beta": Range(
        (0.3, 100.0),
        (1.0, 4.0),
        "tan(beta) is the depth of a void over its trough's radius of influence: "
        "below 0.3 the trough would spread over more than three times its depth "
        "(beta under 17 degrees, beyond any measured) and the graded lattice's "
        "plates, whose number grows as 1 / tan(beta)**2, could not be climbed in "
        "reasonable time; above 100 the trough would be a chimney a hundredth of "
        "its depth wide",
        "measured values are 1 to 3.5 (beta 45 to 74 degrees)",
    ),
    "horizontal_coefficient": Range(
        (None, 2.0),
        (0.1, 0.6),
        "U_max = b W0: no ground moves sideways twice as far as it sinks",
        "field values of b are 0.2 to 0.4",
    ),
    "slope_slip_coefficient": Range(
        (None, 10.0),
        (None, 1.0),
        "the slip D W tan(phi) on a 45 degree slope would be over ten times the "
        "subsidence itself: a landslide, not subsidence",
        "D up to 1 keeps the slip within the subsidence on slopes up to 45 degrees",
    ),
    "propagation_angle": Range(
        (1.0, 90.0),
        (45.0, 90.0),
        "below 1 degree a trough would lie over 57 times its depth from its "
        "void (H cot(theta)), beyond any seam's and any grid's",
        "theta = 90 - k alpha with k 0.5 to 0.8 is 45 degrees or more for dips to "
        "55 degrees",
    ),
    "thickness": Range(
        (None, 1e4),
        (None, 100.0),
        "no mined or dissolved void is 10 km thick",
        "seams mined underground are at most some tens of metres thick; only "
        "solution caverns in salt are taller",
    ),
    "throw": Range(
        (None, 2e4),
        (None, 1e3),
        "no fault throws the ground more than 20 km, the brittle crust's depth",
        "a block's throw within a scenario's time is at most some hundreds of metres",
    ),
    "depth": Range(
        (None, 2e4),
        (None, 5e3),
        "no void lies deeper than 20 km below the land surface, the brittle "
        "crust's depth (a void 1e7 m down climbed a million plates)",
        "the deepest mines reach 4 km",
    ),
    "linear_diffusivity": Range(
        (None, 100.0),
        (None, 1.0),
        "no hillslope creeps at 100 m2/yr (1e7 took minutes a step of Landlab's "
        "explicit LinearDiffuser)",
        "measured hillslope diffusivities are 1e-4 to 0.1 m2/yr",
    ),
    "subsidence": Range(
        (-1e4, 1e4),
        (None, None),
        "no ground sinks or rises 10 km: no void is that thick",
        "",
    ),
}


def in_range(value, name: str, warn: bool = True, key: str | None = None):
    """``value`` (a number or an array) checked against ``RANGES[key]``.

    Beyond its limits a ValueError naming ``name`` and the reason; beyond
    its usual values a :class:`UserWarning` (if ``warn``: only where the
    parameter is given, not at every step that checks it again). ``key``
    is the parameter's entry (``name`` by default).

    Examples
    --------
    >>> in_range(2.0, "tan_beta")
    2.0
    >>> in_range(0.1, "tan_beta")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: tan_beta must be at least 0.3, got 0.1 (tan(beta) is the depth ...
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     _ = in_range(200.0, "seam 'main' thickness", key="thickness")
    >>> print(caught[0].message)  # doctest: +ELLIPSIS
    seam 'main' thickness 200 is unusual (at most 100 is usual: seams mined ...
    """
    rule = RANGES[name if key is None else key]
    values = np.asarray(value, dtype=float)
    if values.size == 0:
        return value
    low, high = float(values.min()), float(values.max())
    lo, hi = rule.limits
    below, above = lo is not None and low < lo, hi is not None and high > hi
    for bad, bound, side in ((below, lo, "at least"), (above, hi, "at most")):
        if bad:
            got = low if side == "at least" else high
            of = f" ({'lowest' if side == 'at least' else 'highest'} value)"
            raise ValueError(
                f"{name} must be {side} {bound:g}, got {got:g}"
                f"{of if values.size > 1 else ''} ({rule.why})"
            )
    ulo, uhi = rule.usual
    if warn and ((ulo is not None and low < ulo) or (uhi is not None and high > uhi)):
        got = low if ulo is not None and low < ulo else high
        usual = (
            f"{ulo:g} to {uhi:g}" if ulo is not None and uhi is not None
            else f"at least {ulo:g}" if ulo is not None else f"at most {uhi:g}"
        )  # fmt: skip
        warnings.warn(
            f"{name} {got:g} is unusual ({usual} is usual: {rule.seen})",
            UserWarning,
            stacklevel=3,
        )
    return value


@dataclass(frozen=True)
class RasterShape:
    """The nodes of a raster, as a Landlab ``RasterModelGrid`` lays them out,
    without Landlab: what the sources and the checks of a scenario need of a
    grid (``landlab-subsidence check`` makes no Landlab grid).

    Parameters
    ----------
    shape : (int, int)
        Rows and columns of nodes.
    xy_spacing : float or (float, float)
        The node spacing, or the spacings of the columns and the rows.
    xy_of_lower_left : (float, float)
        The lower-left node.

    Examples
    --------
    >>> raster = RasterShape((2, 3), 10.0, (5.0, 0.0))
    >>> raster.number_of_nodes, raster.dx, raster.x_of_node[:3]
    (6, 10.0, array([ 5., 15., 25.]))
    >>> raster.y_of_node
    array([ 0.,  0.,  0., 10., 10., 10.])
    """

    shape: tuple[int, int]
    xy_spacing: float | tuple[float, float] = 1.0
    xy_of_lower_left: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self):
        spacing = self.xy_spacing
        if np.ndim(spacing) == 0:
            spacing = (spacing, spacing)
        object.__setattr__(self, "shape", tuple(int(n) for n in self.shape))
        object.__setattr__(self, "xy_spacing", tuple(float(v) for v in spacing))
        object.__setattr__(
            self, "xy_of_lower_left", tuple(float(v) for v in self.xy_of_lower_left)
        )
        # no fields: a field's name is a Landlab grid's
        object.__setattr__(self, "at_node", {})

    @property
    def dx(self) -> float:
        """Spacing of the columns."""
        return self.xy_spacing[0]

    @property
    def dy(self) -> float:
        """Spacing of the rows."""
        return self.xy_spacing[1]

    @property
    def number_of_nodes(self) -> int:
        """Rows times columns."""
        return self.shape[0] * self.shape[1]

    @property
    def x_of_node(self) -> np.ndarray:
        """x of every node, south row first (Landlab's order)."""
        columns = self.xy_of_lower_left[0] + self.dx * np.arange(self.shape[1])
        return np.tile(columns, self.shape[0])

    @property
    def y_of_node(self) -> np.ndarray:
        """y of every node, south row first (Landlab's order)."""
        rows = self.xy_of_lower_left[1] + self.dy * np.arange(self.shape[0])
        return np.repeat(rows, self.shape[1])

    node_x = x_of_node
    node_y = y_of_node


def check_surface_rule(surface_rule: str) -> str:
    """Return ``surface_rule`` if it is one of :data:`SURFACE_RULES`, else raise.

    Examples
    --------
    >>> check_surface_rule("linear")
    'linear'
    >>> check_surface_rule("cubic")
    Traceback (most recent call last):
    ...
    ValueError: surface_rule must be 'continuum', 'nearest' or 'linear', got 'cubic'
    """
    if surface_rule not in SURFACE_RULES:
        raise ValueError(
            "surface_rule must be 'continuum', 'nearest' or 'linear', "
            f"got {surface_rule!r}"
        )
    return surface_rule


def plates_below(depth, cell_height: float, spacing: float, tan_beta=None):
    """How many plates of the lattice lie in ``depth`` below its top.

    ``depth / cell_height`` for plates of one height; for plates graded by
    Knothe's ``tan(beta)``, ``2 d |d| / (pi a**2 tan(beta)**2)`` (the medium
    of :class:`~landlab_subsidence.engine.Medium`, whose depth and relief
    limits, :data:`MAX_PLATES` and :data:`MAX_RELIEF_PLATES`, count these).

    Examples
    --------
    >>> plates_below(300.0, 10.0, 10.0)
    30.0
    >>> round(float(plates_below(300.0, 1.0, 10.0, tan_beta=2.0)), 3)
    143.239
    """
    depth = np.asarray(depth, dtype=float)
    if tan_beta is None:
        plates = depth / cell_height
    else:
        plates = 2.0 * depth * np.abs(depth) / (math.pi * (spacing * tan_beta) ** 2)
    return float(plates) if np.ndim(plates) == 0 else plates


def datum_parameters(top, band_floor, surface_rule: str) -> dict:
    """A datum for the lattice (``engine.MediumSpec``'s ``top`` and
    ``band_floor``), checked without a land surface: each finite where
    given, a floor only under the ``"continuum"`` rule and at or below the
    top.

    Examples
    --------
    >>> datum_parameters(10, -5.0, "continuum")
    {'top': 10.0, 'band_floor': -5.0}
    >>> datum_parameters(None, 1.0, "nearest")
    Traceback (most recent call last):
    ...
    ValueError: band_floor is the continuum rule's, not 'nearest''s
    """
    datum = {"top": top, "band_floor": band_floor}
    for name, value in datum.items():
        if value is not None:
            datum[name] = finite_number(value, name)
    top, floor = datum["top"], datum["band_floor"]
    if floor is not None:
        if surface_rule != "continuum":
            raise ValueError(
                f"band_floor is the continuum rule's, not {surface_rule!r}'s"
            )
        if top is not None and not floor <= top:
            raise ValueError(f"band_floor ({floor}) must lie at or below top ({top})")
    return datum


def datum_holds(top, band_floor, low: float, high: float) -> None:
    """Raise unless a datum holds a land surface whose nodes lie from
    ``low`` to ``high``: ``top`` at or above the highest, ``band_floor`` at
    or below the lowest.

    Examples
    --------
    >>> datum_holds(10.0, None, 0.0, 12.0)
    Traceback (most recent call last):
    ...
    ValueError: top must lie at or above the highest node (12.0), got 10.0
    """
    if top is not None and top < high:
        raise ValueError(
            f"top must lie at or above the highest node ({high}), got {top}"
        )
    if band_floor is not None and band_floor > low:
        raise ValueError(
            f"band_floor must lie at or below the lowest node ({low}), got "
            f"{band_floor}"
        )


def drift_parameters(
    propagation_angle=90.0, propagation_direction=0.0, slope_slip_coefficient=None
) -> dict:
    """How the ground moves beyond the lattice's own rule, checked: the angle
    of propagation in (0, 90] degrees, its direction finite, the slip of
    sloping ground positive (each within its range, :data:`RANGES`).

    Examples
    --------
    >>> drift_parameters(80, 45.0)
    {'propagation_angle': 80.0, 'propagation_direction': 45.0, \
'slope_slip_coefficient': None}
    >>> drift_parameters(95.0)
    Traceback (most recent call last):
    ...
    ValueError: propagation_angle must be in (0, 90] degrees from horizontal, got 95.0
    """
    if slope_slip_coefficient is not None:
        slope_slip_coefficient = in_range(
            positive_number(slope_slip_coefficient, "slope_slip_coefficient"),
            "slope_slip_coefficient",
            warn=False,
        )
    angle = finite_number(propagation_angle, "propagation_angle")
    if not 0.0 < angle <= 90.0:
        raise ValueError(
            f"propagation_angle must be in (0, 90] degrees from horizontal, got {angle}"
        )
    in_range(angle, "propagation_angle", warn=False)
    return {
        "propagation_angle": angle,
        "propagation_direction": finite_number(
            propagation_direction, "propagation_direction"
        ),
        "slope_slip_coefficient": slope_slip_coefficient,
    }


def check_interval(t0, t1) -> tuple[float, float]:
    """``(t0, t1)`` as floats; raise unless both are finite and ``t0 <= t1``.

    Examples
    --------
    >>> check_interval(1, 2.5)
    (1.0, 2.5)
    >>> check_interval(3.0, 2.0)
    Traceback (most recent call last):
    ...
    ValueError: t1 must not be before t0, got [3.0, 2.0)
    """
    t0 = finite_number(t0, "t0")
    t1 = finite_number(t1, "t1")
    if t1 < t0:
        raise ValueError(f"t1 must not be before t0, got [{t0}, {t1})")
    return t0, t1


def interval_share(t0: float, t1: float, start: float, end: float) -> float:
    """The share of ``[start, end)`` that ``[t0, t1)`` covers.

    What is spread uniformly over ``[start, end)`` falls in ``[t0, t1)`` by
    this share.

    With ``end == start`` it happens at once, at ``start``: all of it falls
    in the interval that holds ``start``. The shares of consecutive
    intervals add up to the share of their union.

    Examples
    --------
    >>> interval_share(0.0, 3.0, start=2.0, end=6.0)
    0.25
    >>> interval_share(2.0, 3.0, start=2.0, end=2.0)
    1.0
    """
    if end == start:
        return 1.0 if t0 <= start < t1 else 0.0
    overlap = min(t1, end) - max(t0, start)
    return max(overlap, 0.0) / (end - start)
