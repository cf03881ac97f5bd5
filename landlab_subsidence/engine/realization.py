"""The stochastic medium itself: realizations of quanta climbing the lattice.

The finite-cell numbers are the expectation of a random process: a void split
into discrete quanta of cavity, each climbing the lattice at random, into one
of the four cells of the plate above with probability 1/4, until a cell of the
land surface captures it (the paper's Sec. 2 and 4, the walk its coin
experiments of Fig. 6 and 7 show). This module draws such realizations, on
plain numpy arrays, with a seeded :class:`numpy.random.Generator`, so a run
is reproducible and its mean over realizations converges to
:func:`~landlab_subsidence.engine.migration.propagate` at the rate of the
counting noise.

What a quantum does, rule by rule (the expectation of each step is the step
the engine takes, so the mean is the engine's result, not an approximation):

* below every plate that can capture, the walk of ``n`` plates moves a
  quantum ``B - n/2`` cells along each axis, ``B`` binomial ``(n, 1/2)``: it
  is drawn in one step;
* ``"nearest"`` and ``"linear"``: from there it climbs plate by plate, node-
  and corner-centred in turn, a half cell along each axis at random, and a
  cell of plate ``k`` with land surface level ``L``
  (:func:`~landlab_subsidence.engine.lattice.surface_levels`) captures it
  with probability ``clip(k + 1 - L, 0, 1)``, 0 or 1 under the nearest rule.
  A quantum captured in a corner-centred cell lowers one of the cell's four
  nodes, each with probability 1/4 (the engine shares it equally);
* Knothe's graded plates under the ``"continuum"`` rule over relief
  (:attr:`~landlab_subsidence.engine.medium.Medium.local_grading`): from
  the deepest void on the node lattice, a cell along each axis with
  probability ``ratio * plates / 8`` each way, ``ratio`` the spread ratio of
  the cell the quantum is in, two plates a step below the relief band and
  one in it, where the band's capture applies;
* ``"continuum"`` (the default): from the first plate of the relief band
  (:func:`~landlab_subsidence.engine.lattice.relief_band`) it climbs on the
  node lattice, one cell along each axis with probability 1/8 each way, and
  a node's cell of plate ``k`` captures it with probability
  ``clip(k + 1 - L, 0, 1)``, ``L`` the cell-mean level
  (:func:`~landlab_subsidence.engine.lattice.cell_mean_levels`).

On a flat surface every rule captures a quantum in the surface plate, exactly.
The band and the levels are those of the window the engine works on
(:func:`~landlab_subsidence.engine.lattice.window`); a quantum that wanders
beyond it (a chance below
:data:`~landlab_subsidence.engine.lattice.TAIL_MASS`) meets the level of the
window's nearest edge cell. A quantum captured off the grid counts as outside.
Only the vertical movement is drawn: the horizontal displacement is the
engine's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from landlab_subsidence.engine.lattice import band_capture_fraction
from landlab_subsidence.engine.lattice import capture_fraction
from landlab_subsidence.engine.lattice import down_share
from landlab_subsidence.engine.lattice import even_plate_above
from landlab_subsidence.engine.lattice import even_plate_below
from landlab_subsidence.engine.lattice import surface_levels
from landlab_subsidence.engine.medium import MediumSpec
from landlab_subsidence.engine.medium import Voids

__all__ = ["Realization", "allocate_quanta", "realize", "realizations"]

#: What a seed may be: anything :func:`numpy.random.default_rng` takes but None.
Seed = int | np.random.SeedSequence | np.random.Generator


@dataclass
class Realization:
    """One realization of the stochastic medium.

    Attributes
    ----------
    subsidence : ndarray of float, shape (n_rows, n_cols)
        Lowering of the land surface at nodes: the volume of the quanta
        captured there over the cell area.
    counts : ndarray of int, shape (n_rows, n_cols)
        Number of quanta captured at each node.
    quanta : ndarray of int
        Number of quanta each void (entry of the flattened voids, in row-major
        order of the void stack) was split into.
    void_volume : float
        Volume of the voids.
    outside_volume : float
        Volume of the quanta captured beyond the grid.
    """

    subsidence: np.ndarray
    counts: np.ndarray
    quanta: np.ndarray
    void_volume: float
    outside_volume: float


def allocate_quanta(volume: np.ndarray, quanta: int) -> np.ndarray:
    """Split ``quanta`` among voids in proportion to their ``volume``.

    Every void gets at least one quantum (a void with none would be lost from
    the mean), the rest go by largest remainder, so the counts add up to
    ``quanta`` exactly.

    Parameters
    ----------
    volume : ndarray of float
        Volume (or thickness) of each void, positive.
    quanta : int
        Total number of quanta, at least the number of voids.

    Returns
    -------
    ndarray of int

    Examples
    --------
    >>> allocate_quanta(np.array([1.0, 2.0, 1.0]), 10)
    array([3, 4, 3])
    """
    volume = np.asarray(volume, dtype=float)
    if isinstance(quanta, bool) or int(quanta) != quanta or quanta < volume.size:
        raise ValueError(
            f"quanta must be an integer at least the number of void nodes "
            f"({volume.size}), got {quanta!r}"
        )
    spare = int(quanta) - volume.size
    share = spare * volume / volume.sum()
    n = np.floor(share).astype(np.int64)
    left = spare - int(n.sum())
    if left:
        # ties go to the first void in order, so the split is deterministic
        order = np.argsort(-(share - n), kind="stable")
        n[order[:left]] += 1
    return n + 1


def realize(
    surface: np.ndarray,
    thickness: np.ndarray,
    roof_elevation: np.ndarray | float,
    cell_height: float | None,
    quanta: int,
    seed: Seed,
    spacing: float = 1.0,
    surface_rule: str = "continuum",
    *,
    tan_beta: float | None = None,
    propagation_angle: float = 90.0,
    propagation_direction: float = 0.0,
    medium: MediumSpec | None = None,
) -> Realization:
    """Draw one realization of voids climbing the stochastic medium.

    Parameters
    ----------
    surface : ndarray of float, shape (n_rows, n_cols)
        Elevation of the land surface at nodes.
    thickness : ndarray of float, shape (n_rows, n_cols) or (m, n_rows, n_cols)
        Thickness of the void at nodes (zero where there is none), for one
        void or a stack of ``m``; not negative.
    roof_elevation : float or ndarray of float
        Elevation of each void's roof, broadcastable to ``thickness``.
    cell_height : float or None
        Plate height ``b``; None with ``tan_beta``.
    quanta : int
        Number of quanta all the voids together are split into, in proportion
        to their volume (:func:`allocate_quanta`); at least the number of
        void nodes.
    seed : int, numpy.random.SeedSequence or numpy.random.Generator
        The random stream; the same seed gives the same realization.
    spacing : float, optional
        Cell width ``a``.
    surface_rule : {"continuum", "nearest", "linear"}, optional
        How a cell meets the land surface (see the module docstring).
    tan_beta, propagation_angle, propagation_direction : optional
        The medium's plates graded by depth and an inclined seam's drift
        (:class:`~landlab_subsidence.engine.Medium`): each quantum of a
        drifted void starts at one of the four nodes around where its
        trough is carried, in the bilinear proportions.
    medium : MediumSpec, optional
        The medium built once, instead of ``cell_height``, ``surface_rule``,
        ``tan_beta`` and the drift
        (:class:`~landlab_subsidence.engine.medium.MediumSpec`; give
        ``cell_height`` None). Quanta land where the lattice puts them: a
        slope slip, which moves the ground after they land, is refused.

    Returns
    -------
    Realization

    Examples
    --------
    A unit cavity four plates down (the paper's Fig. 17) split into 256
    quanta: each lands in one cell of the surface plate, and the counts
    scatter around the finite-cell numbers ``1 4 6 4 1 x 1 4 6 4 1``:

    >>> import numpy as np
    >>> void = np.zeros((5, 5))
    >>> void[2, 2] = 1.0
    >>> one = realize(np.zeros((5, 5)), void, -4.0, 1.0, quanta=256, seed=7)
    >>> int(one.counts.sum()), one.outside_volume
    (256, 0.0)
    >>> bool(np.all(one.counts == realize(
    ...     np.zeros((5, 5)), void, -4.0, 1.0, quanta=256, seed=7).counts))
    True
    """
    surface = np.asarray(surface, dtype=float)
    if surface.ndim != 2:
        raise ValueError(f"surface must be 2-D, got shape {surface.shape}")
    spec = MediumSpec.of(
        medium, cell_height=cell_height, surface_rule=surface_rule,
        tan_beta=tan_beta, propagation_angle=propagation_angle,
        propagation_direction=propagation_direction,
    )  # fmt: skip
    if spec.slope_slip_coefficient is not None:
        raise ValueError(
            "medium: realize draws where quanta land; the slope slip "
            "(slope_slip_coefficient) moves the ground after, and is not drawn"
        )
    medium = spec.over(surface, spacing)
    cell_height = medium.cell_height
    if isinstance(seed, bool) or not isinstance(
        seed, int | np.integer | np.random.SeedSequence | np.random.Generator
    ):
        raise TypeError(
            f"seed must be an int, a SeedSequence or a Generator, got {seed!r}"
        )
    voids = _voids(surface, thickness, roof_elevation)
    if len(voids) == 0:
        raise ValueError("thickness holds no void (all zero)")
    flat, t = voids.nodes, voids.thickness
    plan = medium.plan(surface, voids)
    n = allocate_quanta(t, quanta)
    rng = np.random.default_rng(seed)

    win, level = plan.window, plan.level
    # one entry per quantum: its void, its plate, its position in the window;
    # a void between two plates starts each quantum in the upper with the
    # void's share there (Medium.between_plates)
    owner = np.repeat(np.arange(t.size), n)
    lower, upper = medium.between_plates(voids, surface)
    plate = lower.astype(np.int64)[owner]
    above = upper[owner]
    split = above > 0.0
    if split.any():
        plate[split] += 2 * (rng.random(int(split.sum())) < above[split])
    rows, cols = np.divmod(flat, surface.shape[1])
    rows, cols = rows[owner], cols[owner]
    drift = medium.drift(voids, surface)
    if drift is not None:
        # each quantum starts at one of the four nodes around where its
        # void's trough is carried, in the bilinear proportions
        for index, shift in ((0, drift[0]), (1, drift[1])):
            at = (rows, cols)[index] + shift[owner]
            low = np.floor(at)
            moved = low.astype(np.int64) + (rng.random(at.size) < at - low)
            rows, cols = (moved, cols) if index == 0 else (rows, moved)
    quanta_of = _Quanta(plate=plate, row=rows - win.row0, col=cols - win.col0)
    if medium.local_grading:
        row, col = _local_walk(rng, quanta_of, plan)
    elif medium.rule == "continuum":
        row, col = _continuum_walk(
            rng, quanta_of, level, medium.band_start, plan.summit
        )
    else:
        top, rule = medium.top, medium.rule
        node_level = surface_levels(win.surface[1:-1, 1:-1], top, cell_height, rule)
        corner_level = surface_levels(down_share(win.surface), top, cell_height, rule)
        row, col = _lattice_walk(rng, quanta_of, node_level, corner_level)

    # back to the grid; every quantum of a void carries t / n of it
    row = row + win.row0
    col = col + win.col0
    weight = (t / n)[owner[quanta_of.order]]
    on = (row >= 0) & (row < surface.shape[0]) & (col >= 0) & (col < surface.shape[1])
    at = row[on] * surface.shape[1] + col[on]
    area = float(spacing) ** 2
    counts = np.bincount(at, minlength=surface.size).reshape(surface.shape)
    subsidence = np.bincount(at, weights=weight[on], minlength=surface.size)
    return Realization(
        subsidence.reshape(surface.shape),
        counts,
        n,
        float(t.sum()) * area,
        float(weight[~on].sum()) * area,
    )


def realizations(
    surface: np.ndarray,
    thickness: np.ndarray,
    roof_elevation: np.ndarray | float,
    cell_height: float,
    quanta: int,
    count: int,
    seed: int | np.random.SeedSequence,
    spacing: float = 1.0,
    surface_rule: str = "continuum",
    **medium,
) -> np.ndarray:
    """The subsidence of ``count`` independent realizations, stacked.

    Each realization draws from its own stream spawned from ``seed``
    (:meth:`numpy.random.SeedSequence.spawn`), so realization ``i`` is the
    same whatever ``count`` is, and realizations can be drawn apart (on other
    workers) with the same result. The other parameters are :func:`realize`'s.

    Returns
    -------
    ndarray of float, shape (count, n_rows, n_cols)

    Examples
    --------
    The spread of possible troughs over a unit cavity ten plates down: their
    mean at the centre against the finite-cell number, 252**2 / 2**20, which
    50 realizations of 1000 quanta give to within 0.0011 (a standard
    deviation of the counting noise):

    >>> import numpy as np
    >>> void = np.zeros((11, 11))
    >>> void[5, 5] = 1.0
    >>> stack = realizations(np.zeros((11, 11)), void, -10.0, 1.0,
    ...                      quanta=1000, count=50, seed=3)
    >>> stack.shape
    (50, 11, 11)
    >>> round(252**2 / 2**20, 4), round(float(stack[:, 5, 5].mean()), 4)
    (0.0606, 0.0599)
    >>> bool(np.all(stack[7] == realizations(np.zeros((11, 11)), void, -10.0,
    ...     1.0, quanta=1000, count=8, seed=3)[7]))
    True
    """
    if isinstance(count, bool) or int(count) != count or count < 1:
        raise ValueError(f"count must be a positive integer, got {count!r}")
    if not isinstance(seed, int | np.integer | np.random.SeedSequence) or isinstance(
        seed, bool
    ):
        raise TypeError(f"seed must be an int or a SeedSequence, got {seed!r}")
    parent = seed if isinstance(seed, np.random.SeedSequence) else None
    parent = parent or np.random.SeedSequence(int(seed))
    surface = np.asarray(surface, dtype=float)
    out = np.empty((int(count), *surface.shape))
    for i, child in enumerate(parent.spawn(int(count))):
        out[i] = realize(
            surface, thickness, roof_elevation, cell_height, quanta, child,
            spacing=spacing, surface_rule=surface_rule, **medium,
        ).subsidence  # fmt: skip
    return out


# --------------------------------------------------------------------------
# the walks
# --------------------------------------------------------------------------
@dataclass
class _Quanta:
    """The quanta's starting plates and window positions, sorted by plate."""

    plate: np.ndarray
    row: np.ndarray
    col: np.ndarray

    def __post_init__(self):
        # quanta enter the walk plate by plate: keep them in that order, and
        # the order itself to give each captured quantum back its void
        self.order = np.argsort(self.plate, kind="stable")
        for name in ("plate", "row", "col"):
            setattr(self, name, getattr(self, name)[self.order])

    def entering(self, start, stop):
        """Slice of the quanta whose plate lies in ``(start, stop]``."""
        lo, hi = np.searchsorted(self.plate, [start, stop], side="right")
        return slice(lo, hi)


def _jump(rng, half_row, half_col, plates):
    """Walk ``plates`` (even, per quantum) lattice plates in one draw.

    Positions are in half cells; each plate moves a half cell either way
    along each axis, so the net move is ``2 B - plates`` half cells.
    """
    half_row += 2 * rng.binomial(plates, 0.5) - plates
    half_col += 2 * rng.binomial(plates, 0.5) - plates


def _half_step(rng, half_row, half_col):
    """One plate of the lattice: a half cell either way along each axis."""
    step = rng.integers(0, 2, size=(2, half_row.size), dtype=np.int64)
    half_row += 2 * step[0] - 1
    half_col += 2 * step[1] - 1


def _captured(rng, fraction):
    """Which quanta a cell keeping ``fraction`` of its cavity captures."""
    return rng.random(fraction.size) < fraction


def _at(level, row, col):
    """``level`` at the cells ``row``, ``col``, clipped into its extent."""
    return level[
        np.clip(row, 0, level.shape[0] - 1), np.clip(col, 0, level.shape[1] - 1)
    ]


class _Walk:
    """The quanta still climbing and where the captured ones ended."""

    def __init__(self, size):
        self.index = np.empty(0, dtype=np.int64)
        self.row = np.empty(0, dtype=np.int64)
        self.col = np.empty(0, dtype=np.int64)
        self.end_row = np.empty(size, dtype=np.int64)
        self.end_col = np.empty(size, dtype=np.int64)
        self.left = size

    def add(self, index, row, col):
        self.index = np.concatenate([self.index, index])
        self.row = np.concatenate([self.row, row])
        self.col = np.concatenate([self.col, col])

    def capture(self, caught, row=None, col=None):
        """End the walk of the quanta ``caught`` at ``row``, ``col``."""
        row = self.row[caught] if row is None else row
        col = self.col[caught] if col is None else col
        self.end_row[self.index[caught]] = row
        self.end_col[self.index[caught]] = col
        self.left -= int(np.count_nonzero(caught))
        keep = ~caught
        self.index, self.row, self.col = (
            self.index[keep],
            self.row[keep],
            self.col[keep],
        )


def _enter(walk, quanta, index, half, rng, plates=None):
    """Put the quanta ``index`` on the walk, first climbing ``plates`` each."""
    row = 2 * quanta.row[index]
    col = 2 * quanta.col[index]
    if plates is not None:
        _jump(rng, row, col, plates)
    if not half:
        row //= 2
        col //= 2
    walk.add(index, row, col)


def _entering(quanta, plate):
    """The quanta that enter at ``plate``."""
    part = quanta.entering(plate - 1, plate)
    return np.arange(part.start, part.stop)


def _below(quanta, plate):
    """The quanta that start below ``plate``."""
    return np.arange(quanta.entering(-np.inf, plate - 1).stop)


def _lattice_walk(rng, quanta, node_level, corner_level):
    """The ``"nearest"`` and ``"linear"`` rules: the lattice to the surface."""
    lowest = float(min(node_level.min(), corner_level.min()))
    # below plate `first` no cell captures (k + 1 <= lowest level)
    first = max(even_plate_below(lowest), int(quanta.plate[0]))
    summit = even_plate_above(
        max(node_level.max(), corner_level.max(), quanta.plate[-1])
    )
    walk = _Walk(quanta.plate.size)
    # positions in half cells: even on node-centred plates, odd on corners
    below = _below(quanta, first)
    _enter(walk, quanta, below, True, rng, first - quanta.plate[below])
    plate = first
    while True:
        _enter(walk, quanta, _entering(quanta, plate), True, rng)
        level = _at(node_level, walk.row // 2, walk.col // 2)
        walk.capture(_captured(rng, capture_fraction(plate, level)))
        if walk.left == 0:
            break
        if plate >= summit:
            raise AssertionError("quanta left above the summit plate")
        _half_step(rng, walk.row, walk.col)
        plate += 1
        # corner cell (i, j) lies at half cells (2 i - 1, 2 j - 1)
        level = _at(corner_level, (walk.row + 1) // 2, (walk.col + 1) // 2)
        caught = _captured(rng, capture_fraction(plate, level))
        if caught.any():
            # one of the corner cell's four nodes, each with probability 1/4
            row, col = walk.row[caught].copy(), walk.col[caught].copy()
            _half_step(rng, row, col)
            walk.capture(caught, row, col)
        _half_step(rng, walk.row, walk.col)
        plate += 1
    return walk.end_row // 2, walk.end_col // 2


def _continuum_walk(rng, quanta, level, start, summit):
    """The ``"continuum"`` rule: the lattice to the band, the band on nodes."""
    walk = _Walk(quanta.plate.size)
    # voids below the band climb the lattice to its first plate, capturing
    # nothing
    below = _below(quanta, start)
    _enter(walk, quanta, below, False, rng, start - quanta.plate[below])
    plate = start
    while True:
        # void plates are even: the odd plates of the band take no new quanta
        _enter(walk, quanta, _entering(quanta, plate), False, rng)
        if _band_capture(rng, walk, plate, level, summit):
            break
        # a cell along each axis with probability 1/8 either way: the kernel
        # [1/8, 3/4, 1/8] of the band's plate
        _node_step(rng, walk, 0.125)
        plate += 1
    return walk.end_row, walk.end_col


def _band_capture(rng, walk, plate, level, summit):
    """The relief band's capture at ``plate``; True once every quantum is
    captured."""
    kept = band_capture_fraction(plate, _at(level, walk.row, walk.col))
    walk.capture(_captured(rng, kept))
    if walk.left == 0:
        return True
    if plate >= summit:
        raise AssertionError("quanta left above the summit plate")
    return False


def _node_step(rng, walk, side):
    """A step on the node lattice: a cell along each axis with probability
    ``side`` (a number, or one a quantum) either way."""
    u = rng.random((2, walk.row.size))
    walk.row += (u[0] >= 1.0 - side).astype(np.int64) - (u[0] < side)
    walk.col += (u[1] >= 1.0 - side).astype(np.int64) - (u[1] < side)


def _local_walk(rng, quanta, plan):
    """Knothe's medium graded from the ground above: the ``"continuum"``
    rule's walk on the node lattice from the deepest void, two plates a step
    below the band and one in it, a quantum moving a cell either way along
    each axis with probability ``ratio * plates / 8`` each, ``ratio`` the
    :meth:`~landlab_subsidence.engine.medium.Medium.spread_ratio` of the
    cell it is in (the expectation is
    :func:`~landlab_subsidence.engine.migration.local_climb`'s step)."""
    medium, level, ground, summit = plan.medium, plan.level, plan.ground, plan.summit
    start = medium.band_start
    walk = _Walk(quanta.plate.size)
    plate = plan.first
    while True:
        _enter(walk, quanta, _entering(quanta, plate), False, rng)
        if plate >= start and _band_capture(rng, walk, plate, level, summit):
            break
        step = 1 if plate >= start else 2
        ratio = medium.spread_ratio(ground, plate, plate + step)
        _node_step(rng, walk, 0.125 * step * _at(ratio, walk.row, walk.col))
        plate += step
    return walk.end_row, walk.end_col


def _voids(surface, thickness, roof):
    """The voids of the arrays (:meth:`Voids.from_arrays`), checked finite."""
    voids = Voids.from_arrays(thickness, roof, surface.shape)
    t = voids.thickness
    if not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError("thickness must be finite and not negative")
    if not np.all(np.isfinite(voids.roof)):
        raise ValueError("roof_elevation must be finite where there is void")
    return voids
