"""Tectonic void sources: bedrock dropped under a granular cover.

The paper's Fig. 1, 2 and 18: a thick cover of soil rests on the bedrock, and
a block of the bedrock drops. If the cover moved with the block as a rigid
body, the land surface would drop by the same throw, with a sharp step over
the block's edge (which is what Landlab's ``NormalFault`` gives when it acts on
``topographic__elevation``). In the finite-cell picture the cover does not
follow at once: where the bedrock surface drops by ``d``, a void of thickness
``d`` opens between the old and the new bedrock surface, its roof at the old
one, and migrates up through the cover. The land surface then sags into a
smooth drape fold (a monocline) over the block's edge, and the volume it loses
is the volume the block dropped.

* :class:`BedrockDrop` lowers ``bedrock__elevation`` over a block (a polygon
  or rectangle) by a throw, at once or at a steady rate, like ``NormalFault``
  does over a half-plane.
* :class:`CoverSubsidence` is :class:`~landlab_subsidence.FiniteCellSubsidence`
  for a cover over a moving bedrock surface: it turns the lowering of
  ``bedrock__elevation`` made by the tectonic components it runs (a
  ``NormalFault``, a :class:`BedrockDrop`) into voids at the old bedrock
  surface, and after the subsidence keeps Landlab's invariant
  ``topographic__elevation = bedrock__elevation + soil__depth``.

Where the bedrock rises, the cover is lifted with it as a rigid body: the land
surface rises by the same amount, no void opens and the soil depth is
unchanged. (A granular cover pushed up from below does not flow into voids;
the finite-cell theory has nothing to say about it.)
"""

from __future__ import annotations

import math
import warnings
from numbers import Real

import numpy as np
from landlab import Component
from landlab import FieldError
from landlab import RasterModelGrid

from landlab_subsidence._checks import all_finite
from landlab_subsidence._checks import check_interval
from landlab_subsidence._checks import finite_number
from landlab_subsidence._checks import interval_share
from landlab_subsidence.components.parameters import drop_parameters
from landlab_subsidence.components.subsidence import FiniteCellSubsidence
from landlab_subsidence.engine import MediumSpec
from landlab_subsidence.fields import field_info
from landlab_subsidence.sources.geometry import cell_cover

__all__ = ["BedrockDrop", "CoverSubsidence"]


class BedrockDrop(Component):
    """Drop a block of the bedrock by a throw, at once or at a steady rate.

    The block is a polygon or rectangle in the grid's coordinates; a node's
    lowering is the throw times the fraction of its cell the block covers, so
    the volume the bedrock loses is the block's area times the throw
    wherever its edges fall. With ``end=None`` the whole throw happens in the
    step that contains ``start``; otherwise it is spread evenly over
    ``[start, end)``. The component keeps its own clock, starting at 0, like
    ``NormalFault``.

    Given no block (no ``polygon``, ``x`` or ``y``), the block is the eastern
    half of the grid, the way ``NormalFault`` has a default fault trace: a
    fault strikes north through the middle of the grid, halfway between its
    westernmost and easternmost nodes, and everything east of it drops, the
    boundary nodes too, out to the edges of the nodes' cells. So
    ``BedrockDrop(grid)`` drops the eastern half by 1 at time 0.

    Parameters
    ----------
    grid : RasterModelGrid
    polygon : sequence of (x, y), optional
        Outline of the block.
    x, y : (float, float), optional
        Instead of a polygon, the extent of a rectangular block.
    throw : float
        How far the block drops: positive, at most 20 km (a warning above
        1 km; ``docs/limits.md``).
    start : float, optional
        When it starts dropping.
    end : float or None, optional
        When it stops; ``None`` (and no ``rate``) drops it at once at
        ``start``.
    rate : float or None, optional
        Instead of ``end``, the rate of the drop (length per unit time):
        the block then stops at ``start + throw / rate``.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> zb = grid.add_zeros("bedrock__elevation", at="node")
    >>> drop = BedrockDrop(grid, x=(10.0, 50.0), y=(-5.0, 25.0), throw=2.0,
    ...                    start=0.0, end=4.0)
    >>> drop.run_one_step(1.0)
    >>> zb.reshape(grid.shape)[0]
    array([ 0.  , -0.25, -0.5 , -0.5 ])
    >>> drop.current_time
    1.0

    With no block given, the eastern half of the grid drops (a node on the
    fault, in the middle column of an odd number of columns, by half):

    >>> grid = RasterModelGrid((3, 5))
    >>> zb = grid.add_zeros("bedrock__elevation", at="node")
    >>> drop = BedrockDrop(grid)
    >>> drop.polygon
    array([[ 2. , -0.5],
           [ 4.5, -0.5],
           [ 4.5,  2.5],
           [ 2. ,  2.5]])
    >>> drop.run_one_step(1.0)
    >>> zb.reshape(grid.shape)
    array([[ 0. ,  0. , -0.5, -1. , -1. ],
           [ 0. ,  0. , -0.5, -1. , -1. ],
           [ 0. ,  0. , -0.5, -1. , -1. ]])

    References
    ----------
    **Required Software Citation(s) Specific to this Component**

    The method of finite cells for the analysis of terrain subsidence caused
    by tectonic movements or by subterrain exploitation (the seed paper of
    this package).

    **Additional References**

    None Listed
    """

    _name = "BedrockDrop"

    _unit_agnostic = True

    _cite_as = FiniteCellSubsidence._cite_as

    _info = {
        "bedrock__elevation": field_info("bedrock__elevation", "inout", False),
    }

    def __init__(
        self,
        grid: RasterModelGrid,
        polygon=None,
        x=None,
        y=None,
        throw: float = 1.0,
        start: float = 0.0,
        end: float | None = None,
        rate: float | None = None,
    ):
        if not isinstance(grid, RasterModelGrid):
            raise TypeError(
                f"grid must be a landlab RasterModelGrid, got {type(grid).__name__}"
            )
        # checked by the function a scenario's check runs (without Landlab)
        keys = drop_parameters(grid, polygon, x, y, throw, start, end, rate)
        block, self._throw = keys["polygon"], keys["throw"]
        self._start, self._end = keys["start"], keys["end"]
        super().__init__(grid)
        self._polygon = block
        self._cover = cell_cover(grid, block)
        self._current_time = 0.0

    @property
    def throw(self) -> float:
        """Total drop of the block."""
        return self._throw

    @property
    def polygon(self) -> np.ndarray:
        """Outline of the block (counter-clockwise)."""
        return self._polygon.copy()

    @property
    def start(self) -> float:
        """When the block starts dropping."""
        return self._start

    @property
    def end(self) -> float:
        """When it has dropped the whole throw."""
        return self._end

    @property
    def current_time(self) -> float:
        """The component's clock (settable, to resume a run at its time).

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 3))
        >>> _ = grid.add_zeros("bedrock__elevation", at="node")
        >>> drop = BedrockDrop(grid, x=(0, 2), y=(0, 2), throw=1.0)
        >>> drop.current_time = 4.0
        >>> drop.current_time
        4.0
        """
        return self._current_time

    @current_time.setter
    def current_time(self, time: float) -> None:
        self._current_time = finite_number(time, "current_time")

    def lowering(self, t0: float, t1: float) -> np.ndarray:
        """Lowering of the bedrock at each node in ``[t0, t1)`` (positive down).

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 3))
        >>> _ = grid.add_zeros("bedrock__elevation", at="node")
        >>> drop = BedrockDrop(grid, x=(0.5, 3), y=(-1, 3), throw=4.0, start=2.0)
        >>> drop.lowering(0.0, 2.0).max(), drop.lowering(2.0, 3.0).max()
        (0.0, 4.0)
        """
        t0, t1 = check_interval(t0, t1)
        share = interval_share(t0, t1, self._start, self._end)
        return share * self._throw * self._cover

    def run_one_step(self, dt: float) -> None:
        """Lower ``bedrock__elevation`` by the drop scheduled in the next ``dt``.

        Parameters
        ----------
        dt : float
            Length of the step (not negative); the component's clock
            advances by it.

        Examples
        --------
        A block dropped at once at ``t = 1.5`` drops in the step that
        contains that time, and only then:

        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 3))
        >>> zb = grid.add_zeros("bedrock__elevation", at="node")
        >>> drop = BedrockDrop(grid, x=(0.5, 3), y=(-1, 3), throw=4.0, start=1.5)
        >>> drop.run_one_step(1.0)
        >>> zb.min()
        0.0
        >>> drop.run_one_step(1.0)
        >>> drop.run_one_step(1.0)
        >>> zb.reshape(grid.shape)[1], drop.current_time
        (array([ 0., -4., -4.]), 3.0)
        """
        dt = finite_number(dt, "dt")
        if dt < 0.0:
            raise ValueError(f"dt must not be negative, got {dt}")
        lowering = self.lowering(self._current_time, self._current_time + dt)
        self._grid.at_node["bedrock__elevation"] -= lowering
        self._current_time += dt

    def describe(self) -> dict:
        """A JSON-friendly description of the block and its schedule.

        Examples
        --------
        A drop given by its rate is described by when it ends:

        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 3))
        >>> _ = grid.add_zeros("bedrock__elevation", at="node")
        >>> drop = BedrockDrop(grid, x=(0, 2), y=(0, 2), throw=3.0, start=1.0, rate=1.5)
        >>> drop.describe()
        {'type': 'bedrock_drop', 'polygon': [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0],
         [0.0, 2.0]], 'throw': 3.0, 'start': 1.0, 'end': 3.0}
        """
        return {
            "type": "bedrock_drop",
            "polygon": self._polygon.tolist(),
            "throw": self._throw,
            "start": self._start,
            "end": self._end,
        }


class CoverSubsidence(FiniteCellSubsidence):
    """Subsidence of a granular cover over a bedrock surface that moves.

    It runs the tectonic components it is given (``NormalFault`` or
    :class:`BedrockDrop` acting on ``bedrock__elevation``, or any callable
    ``f(dt)`` that moves it), then turns the change they made into the
    movement of the cover:

    * where the bedrock dropped by ``d``, a void of thickness ``d`` opens
      with its roof at the old bedrock surface and migrates up through the
      cover by the finite-cell rules of :class:`FiniteCellSubsidence`: the
      land surface sags into a drape fold instead of a step;
    * where the bedrock rose, the cover is lifted with it rigidly: the land
      surface rises as much, no void opens.

    After the subsidence, ``soil__depth`` is set to
    ``topographic__elevation - bedrock__elevation``, so Landlab's invariant
    holds; where the time function still holds part of the subsidence back,
    or the subsidence factor absorbs part of the void, the cover is that
    much thicker (dilated). Other components may change the land surface,
    the soil and the bedrock between steps (erosion, diffusion, weathering):
    only the change the listed tectonic components make within
    :meth:`run_one_step` becomes void. To move the bedrock yourself, copy
    ``bedrock__elevation``, move it and call :meth:`follow_bedrock` with the
    copy before :meth:`run_one_step`.

    The lattice treats everything above a void's roof as cover: if the
    trough reaches nodes where the cover is thinner than the lowering, the
    land surface there falls below the bedrock and ``soil__depth`` turns
    negative; a ``RuntimeWarning`` says so. Keep the cover thick where the
    trough spreads. Voids queued with :meth:`add_void` (e.g. a mined seam in
    the bedrock) lower the land surface but not ``bedrock__elevation``, which
    this component never writes; use :class:`FiniteCellSubsidence` for
    mining without a cover.

    Parameters
    ----------
    grid : RasterModelGrid
        With ``topographic__elevation`` and ``bedrock__elevation`` at nodes,
        the land surface nowhere below the bedrock. If ``soil__depth``
        exists it must equal their difference.
    tectonics : sequence, optional
        Components with ``run_one_step(dt)`` (or callables ``f(dt)``) that
        move ``bedrock__elevation``; run in order at every step.
    cell_height, subsidence_factor, time_constant, surface_rule
        As for :class:`FiniteCellSubsidence`.
    horizontal_coefficient, propagation_angle, propagation_direction
        As for :class:`FiniteCellSubsidence`.
    tan_beta, slope_slip_coefficient
        As for :class:`FiniteCellSubsidence` (``tan_beta`` instead of
        ``cell_height``).
    medium : MediumSpec, optional
        As for :class:`FiniteCellSubsidence`: the medium built once, instead
        of its loose parameters.

    Examples
    --------
    A long block of bedrock three cells wide drops by one unit under a cover
    four plates thick; the surface above the end of the block is the paper's
    Fig. 19 (times 256):

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((7, 12))
    >>> z = grid.add_full("topographic__elevation", 4.0, at="node")
    >>> zb = grid.add_zeros("bedrock__elevation", at="node")
    >>> drop = BedrockDrop(grid, x=(1.5, 20.0), y=(1.5, 4.5), throw=1.0)
    >>> cover = CoverSubsidence(grid, tectonics=[drop], cell_height=1.0)
    >>> cover.run_one_step(1.0)
    >>> w = grid.at_node["topographic__subsidence"].reshape(grid.shape)
    >>> (w[:, :8] * 256).astype(int)
    array([[  1,   5,  11,  15,  16,  16,  16,  16],
           [  5,  25,  55,  75,  80,  80,  80,  80],
           [ 11,  55, 121, 165, 176, 176, 176, 176],
           [ 14,  70, 154, 210, 224, 224, 224, 224],
           [ 11,  55, 121, 165, 176, 176, 176, 176],
           [  5,  25,  55,  75,  80,  80,  80,  80],
           [  1,   5,  11,  15,  16,  16,  16,  16]])
    >>> np.array_equal(z, zb + grid.at_node["soil__depth"])
    True

    With Landlab's ``NormalFault`` dropping the block east of a fault
    (a negative throw rate lowers the block it calls upthrown):

    >>> from landlab.components import NormalFault
    >>> grid = RasterModelGrid((20, 20))
    >>> z = grid.add_full("topographic__elevation", 8.0, at="node")
    >>> zb = grid.add_zeros("bedrock__elevation", at="node")
    >>> fault = NormalFault(
    ...     grid,
    ...     faulted_surface="bedrock__elevation",
    ...     fault_trace={"x1": 9.5, "y1": 20.0, "x2": 9.5, "y2": 0.0},
    ...     fault_throw_rate_through_time={"time": [0.0], "rate": [-0.5]},
    ... )
    >>> cover = CoverSubsidence(grid, tectonics=[fault], cell_height=1.0)
    >>> for _ in range(4):
    ...     cover.run_one_step(1.0)
    >>> zb.reshape(grid.shape)[10, 7:13]
    array([ 0.,  0.,  0., -2., -2., -2.])
    >>> z.reshape(grid.shape)[10, 7:13].round(4)
    array([7.9191, 7.7098, 7.294 , 6.7453, 6.2846, 6.0593])
    """

    _name = "CoverSubsidence"

    _info = {
        **FiniteCellSubsidence._info,
        "bedrock__elevation": field_info("bedrock__elevation", "in", False),
        "soil__depth": field_info("soil__depth", "out", False),
    }

    def __init__(
        self,
        grid: RasterModelGrid,
        tectonics=(),
        cell_height: float | None = None,
        subsidence_factor: float = 1.0,
        time_constant: float | None = None,
        surface_rule: str = "continuum",
        horizontal_coefficient: float | None = None,
        propagation_angle: float = 90.0,
        propagation_direction: float = 0.0,
        tan_beta: float | None = None,
        slope_slip_coefficient: float | None = None,
        medium: MediumSpec | None = None,
    ):
        tectonics = list(tectonics)
        for k, item in enumerate(tectonics):
            if not (callable(getattr(item, "run_one_step", None)) or callable(item)):
                raise TypeError(
                    f"tectonics[{k}] ({type(item).__name__}) has no run_one_step(dt) "
                    "and is not callable"
                )
        if isinstance(grid, RasterModelGrid):
            for name in ("topographic__elevation", "bedrock__elevation"):
                if name not in grid.at_node:
                    raise FieldError(
                        f"{self._name} is missing required input field: {name} at node"
                    )
            z = grid.at_node["topographic__elevation"]
            zb = grid.at_node["bedrock__elevation"]
            all_finite(zb, "bedrock__elevation")
            all_finite(z, "topographic__elevation")
            _check_above(z, zb)
            if "soil__depth" in grid.at_node:
                soil = grid.at_node["soil__depth"]
                gap = np.abs(z - zb - soil)
                # z, zb and soil agree to the round-off of the elevations
                slack = 4.0 * np.spacing(np.maximum(np.abs(z), np.abs(zb)))
                if np.any(gap > slack):
                    node = int(np.argmax(gap - slack))
                    raise ValueError(
                        "topographic__elevation must equal bedrock__elevation + "
                        f"soil__depth; they differ by up to {gap.max():.6g} "
                        f"(first at node {node})"
                    )
        super().__init__(
            grid,
            cell_height=cell_height,
            subsidence_factor=subsidence_factor,
            time_constant=time_constant,
            surface_rule=surface_rule,
            horizontal_coefficient=horizontal_coefficient,
            propagation_angle=propagation_angle,
            propagation_direction=propagation_direction,
            tan_beta=tan_beta,
            slope_slip_coefficient=slope_slip_coefficient,
            medium=medium,
        )
        self._tectonics = tectonics
        self._update_soil()

    @property
    def tectonics(self) -> list:
        """The tectonic components run at every step."""
        return list(self._tectonics)

    def follow_bedrock(self, previous) -> None:
        """Turn the change of ``bedrock__elevation`` since ``previous`` into
        voids (where it dropped) and lifts of the cover (where it rose).

        The voids are queued for the next :meth:`run_one_step`; the lift is
        applied to ``topographic__elevation`` at once.

        Parameters
        ----------
        previous : array at node
            The bedrock elevation before it moved.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 3))
        >>> z = grid.add_full("topographic__elevation", 10.0, at="node")
        >>> zb = grid.add_zeros("bedrock__elevation", at="node")
        >>> cover = CoverSubsidence(grid)
        >>> before = zb.copy()
        >>> zb[4] += 1.0
        >>> cover.follow_bedrock(before)
        >>> z[4], grid.at_node["soil__depth"][4]
        (11.0, 10.0)
        """
        grid = self._grid
        previous = np.asarray(previous, dtype=float).reshape(-1)
        if previous.size != grid.number_of_nodes:
            raise ValueError(
                f"previous must hold one value per node ({grid.number_of_nodes}), "
                f"got {previous.size}"
            )
        all_finite(previous, "previous")
        zb = grid.at_node["bedrock__elevation"]
        z = grid.at_node["topographic__elevation"]
        all_finite(zb, "bedrock__elevation")
        change = zb - previous
        drop = np.maximum(-change, 0.0)
        rise = np.maximum(change, 0.0)
        # the cover rests on the old bedrock surface: that is the void's roof
        roof = np.minimum(previous, z)
        self.add_void(drop, roof)
        z += rise
        self._update_soil()

    def run_one_step(self, dt: float) -> None:
        """Run the tectonics, open the voids they make, and subside the cover.

        Parameters
        ----------
        dt : float
            Length of the step, passed to the tectonic components.

        Examples
        --------
        One node of the bedrock drops by 1 under a cover two plates thick:
        the void spreads over the nine nodes around it, the surface loses
        the volume the bedrock did, and the soil is what lies between them:

        >>> import numpy as np
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((5, 5))
        >>> z = grid.add_full("topographic__elevation", 2.0, at="node")
        >>> zb = grid.add_zeros("bedrock__elevation", at="node")
        >>> drop = BedrockDrop(grid, x=(1.5, 2.5), y=(1.5, 2.5), throw=1.0)
        >>> cover = CoverSubsidence(grid, tectonics=[drop], cell_height=1.0)
        >>> cover.run_one_step(1.0)
        >>> w = grid.at_node["topographic__subsidence"].reshape(grid.shape)
        >>> w[1:4, 1:4] * 16
        array([[1., 2., 1.],
               [2., 4., 2.],
               [1., 2., 1.]])
        >>> w.sum(), zb[12], z[12], grid.at_node["soil__depth"][12]
        (1.0, -1.0, 1.75, 2.75)
        """
        if isinstance(dt, bool) or not isinstance(dt, Real):
            raise TypeError(f"dt must be a real number, got {dt!r}")
        if not (dt >= 0.0 and math.isfinite(dt)):
            raise ValueError(f"dt must be a non-negative finite number, got {dt}")
        zb = self._grid.at_node["bedrock__elevation"]
        all_finite(zb, "bedrock__elevation")
        before = zb.copy()
        for item in self._tectonics:
            if callable(getattr(item, "run_one_step", None)):
                item.run_one_step(dt)
            else:
                item(dt)
        self.follow_bedrock(before)
        super().run_one_step(dt)
        self._update_soil()

    def _update_soil(self):
        at = self._grid.at_node
        soil = at["soil__depth"]
        np.subtract(at["topographic__elevation"], at["bedrock__elevation"], out=soil)
        if np.any(soil < 0.0):
            warnings.warn(
                "topographic__elevation is below bedrock__elevation (soil__depth "
                f"negative) at {np.count_nonzero(soil < 0)} node(s): the cover "
                "there is thinner than the subsidence, or a component eroded "
                "bedrock without lowering bedrock__elevation",
                RuntimeWarning,
                stacklevel=3,
            )


def _check_above(z, zb):
    below = z < zb
    if np.any(below):
        node = int(np.flatnonzero(below)[0])
        raise ValueError(
            f"topographic__elevation lies below bedrock__elevation at "
            f"{np.count_nonzero(below)} node(s), first at node {node} "
            f"({z[node]} < {zb[node]}); a component that erodes bedrock must "
            "lower bedrock__elevation too"
        )
