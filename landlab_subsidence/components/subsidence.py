"""The ``FiniteCellSubsidence`` Landlab component.

A thin wrapper around :mod:`landlab_subsidence.engine`: it validates what it is
given, reads the land surface and the void inputs from the grid's fields, hands
them to the engine, applies Knothe's time function and the subsidence factor,
lowers ``topographic__elevation`` and keeps the volume budget.
"""

from __future__ import annotations

import math

import numpy as np
from landlab import Component
from landlab import RasterModelGrid

from landlab_subsidence._checks import all_finite
from landlab_subsidence._checks import in_range
from landlab_subsidence._checks import real_number
from landlab_subsidence._checks import values_at_node
from landlab_subsidence.analysis.deformation import deformation_fields
from landlab_subsidence.components.parameters import nodata_nodes
from landlab_subsidence.components.parameters import subsidence_parameters
from landlab_subsidence.datasets import section as _section
from landlab_subsidence.engine import MAX_PLATES
from landlab_subsidence.engine import MediumSpec
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import knothe_fraction
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.engine._kernels import lower_surface
from landlab_subsidence.fields import BUDGET
from landlab_subsidence.fields import INDEX_FIELDS
from landlab_subsidence.fields import field_info

__all__ = ["FiniteCellSubsidence"]


class FiniteCellSubsidence(Component):
    """Subsidence of the land surface over voids, by the finite-cell method.

    A void opened underground (a mined seam, the gap left where bedrock has
    dropped) migrates up through the medium above it as a cavity that climbs
    from plate to plate of a lattice of cells, a quarter into each of the four
    cells above (Litwiniszyn's stochastic theory of loose media, in the
    finite-cell form of the paper cited below). What reaches the land surface
    lowers it; the horizontal displacement follows the paper's flux-vector
    rule on flat ground and, under the default ``surface_rule``, its
    continuum limit ``u = (dx**2 / 4 b) grad(w)`` elsewhere. The lattice's
    plates have height ``cell_height`` and its cells the grid's node
    spacing, so the ratio of the two sets how wide the trough spreads: a
    void ``n`` plates down spreads as a Gaussian of variance
    ``n * dx**2 / 4`` per axis. ``docs/method.md`` gives the full rules,
    including how the lattice meets a land surface that is not flat.

    ``add_void`` queues a void opened now; optional fields
    ``void__opening_rate`` and ``void__roof_elevation`` open
    ``rate * dt`` of void at every step. ``run_one_step(dt)`` propagates what
    was opened since the last step against the land surface as it stands
    then (so other components may erode or deposit between steps), and
    applies it. A ``subsidence_factor`` q scales the void that reaches the
    surface, the rest being taken up by bulking of the broken rock. With a
    ``time_constant`` c, only ``1 - exp(-c dt)`` of the subsidence still to
    come appears in each step (Knothe's time function); the rest is pending
    and carries over. ``volume_budget`` keeps ``void + slipped = absorbed +
    subsided + outside + nodata + pending`` to round-off (``slipped`` is nil
    without a ``slope_slip_coefficient``).

    The ground does not stop at the model's edge: every node subsides,
    boundary nodes included, so fixed-value outlets move too; beyond the
    grid the land surface is taken to continue at the elevation of the
    nearest edge node, and what subsides there is counted as ``outside``.
    A DEM's no-data nodes (``nodata_value``, the nodes Landlab's
    ``set_nodata_nodes_to_closed`` closes) are treated the same way: there
    the lattice takes the land surface to continue at the elevation of the
    nearest valid node, the elevation keeps its no-data value, the fields of
    the movement hold what the ground there does, and the volume that
    subsides there is counted as ``nodata``.

    With ``keep_indices=True`` the component also keeps the tilt, curvature
    and horizontal strain of the ground and its mining-area damage category
    as fields (:mod:`landlab_subsidence.analysis.deformation`). :meth:`section` and
    :meth:`line_section` give the displacement inside the medium over a void
    (:mod:`landlab_subsidence.datasets.section`).

    Examples
    --------
    A unit-thickness void, one cell across, four plates (4 m) below a flat
    surface spreads as the outer product of binomials (paper, Fig. 17):

    >>> from landlab import RasterModelGrid
    >>> from landlab_subsidence import FiniteCellSubsidence
    >>> grid = RasterModelGrid((5, 5))
    >>> z = grid.add_zeros("topographic__elevation", at="node")
    >>> sub = FiniteCellSubsidence(grid, cell_height=1.0)
    >>> void = grid.zeros(at="node")
    >>> void[12] = 1.0
    >>> sub.add_void(void, roof_elevation=-4.0)
    >>> sub.run_one_step(1.0)
    >>> grid.at_node["topographic__subsidence"].reshape(grid.shape) * 256
    array([[ 1.,  4.,  6.,  4.,  1.],
           [ 4., 16., 24., 16.,  4.],
           [ 6., 24., 36., 24.,  6.],
           [ 4., 16., 24., 16.,  4.],
           [ 1.,  4.,  6.,  4.,  1.]])
    >>> z[12]
    -0.140625

    Surface points move towards the void:

    >>> ux = grid.at_node["topographic__horizontal_displacement_x"]
    >>> ux.reshape(grid.shape)[2] * 256
    array([ 3.,  6.,  0., -6., -3.])
    >>> sub.volume_budget["subsided"]
    1.0

    With a time constant the subsidence comes gradually:

    >>> grid = RasterModelGrid((5, 5))
    >>> z = grid.add_zeros("topographic__elevation", at="node")
    >>> sub = FiniteCellSubsidence(grid, time_constant=0.5)
    >>> sub.add_void(void, roof_elevation=-4.0)
    >>> sub.run_one_step(2.0)
    >>> round(sub.volume_budget["pending"], 6)
    0.367879

    The medium in the vertical section through row 2 (under the flat ground
    of the start), and the indices of the step:

    >>> grid = RasterModelGrid((5, 5), xy_spacing=10.0)
    >>> z = grid.add_zeros("topographic__elevation", at="node")
    >>> sub = FiniteCellSubsidence(grid, cell_height=10.0, keep_indices=True)
    >>> ds = sub.section(void, -40.0, row=2)
    >>> ds["vertical_displacement"].isel(z=-1).values[1::2] * 256
    array([ 6., 24., 36., 24.,  6.])
    >>> sub.add_void(void, roof_elevation=-40.0)
    >>> sub.run_one_step(1.0)
    >>> grid.at_node["subsidence__damage_category"].reshape(grid.shape)[2]
    array([4, 5, 5, 5, 4], dtype=int8)

    References
    ----------
    **Required Software Citation(s) Specific to this Component**

    The method of finite cells for the analysis of terrain subsidence caused
    by tectonic movements or by subterrain exploitation (the seed paper of
    this package).

    **Additional References**

    Litwiniszyn, J. (1956). Application of the equation of stochastic
    processes to mechanics of loose bodies. Archiwum Mechaniki Stosowanej,
    8(4), 393-411.

    Knothe, S. (1957). Observations of surface movements under influence of
    mining and their theoretical interpretation. Proceedings of the European
    Congress on Ground Movement, Leeds, 210-218.
    """

    _name = "FiniteCellSubsidence"

    _unit_agnostic = True

    # @misc, not @article: the copy of the seed paper we have gives no
    # authors, journal or year, and an @article needs all three
    _cite_as = """
    @misc{finitecells,
      title = {{The method of finite cells for the analysis of terrain
                subsidence caused by tectonic movements or by subterrain
                exploitation}},
      note = {Finite-cell form of Litwiniszyn's stochastic theory}
    }
    @article{litwiniszyn1956,
      author = {Litwiniszyn, J.},
      title = {{Application of the equation of stochastic processes to
                mechanics of loose bodies}},
      journal = {Archiwum Mechaniki Stosowanej},
      volume = {8},
      number = {4},
      pages = {393--411},
      year = {1956}
    }
    """

    _info = {
        "topographic__elevation": field_info("topographic__elevation", "inout", False),
        "void__opening_rate": field_info("void__opening_rate", "in", True),
        "void__roof_elevation": field_info("void__roof_elevation", "in", True),
        **{
            name: field_info(name, "out", False)
            for name in (
                "topographic__subsidence",
                "topographic__subsidence_increment",
                "topographic__horizontal_displacement_x",
                "topographic__horizontal_displacement_y",
            )
        },
        # kept only with keep_indices=True
        **{name: field_info(name, "out", True) for name in INDEX_FIELDS},
    }

    def __init__(
        self,
        grid: RasterModelGrid,
        cell_height: float | None = None,
        subsidence_factor: float = 1.0,
        time_constant: float | None = None,
        keep_indices: bool = False,
        surface_rule: str = "continuum",
        nodata_value: float | None = None,
        horizontal_coefficient: float | None = None,
        propagation_angle: float = 90.0,
        propagation_direction: float = 0.0,
        tan_beta: float | None = None,
        slope_slip_coefficient: float | None = None,
        medium: MediumSpec | None = None,
    ):
        """
        Parameters
        ----------
        grid : RasterModelGrid
            A raster with equal spacing in x and y (the lattice's cell width).
        cell_height : float or None, optional
            Height ``b`` of a plate of the lattice, in the grid's length
            units (1.0 when neither it nor ``tan_beta`` is given). With the
            node spacing ``a`` it sets how far the trough spreads (a void
            ``n = depth / b`` plates down spreads with standard deviation
            ``a * sqrt(n) / 2``, the square root of its depth).
        subsidence_factor : float, optional
            Fraction q, ``0 < q <= 1``, of the void volume that reaches the
            surface; the rest is taken up by bulking of broken rock.
        time_constant : float or None, optional
            Knothe's time constant c (1 / time). None (the default) makes the
            subsidence appear in the step its void opens.
        keep_indices : bool, optional
            If True, keep the deformation indices of the cumulative
            subsidence and horizontal displacement as output fields, updated
            at every step: ``topographic__tilt``, ``topographic__curvature``,
            ``topographic__horizontal_strain`` and
            ``subsidence__damage_category`` (see
            :mod:`landlab_subsidence.analysis.deformation`; the category assumes the
            grid is in metres).
        surface_rule : {"continuum", "nearest", "linear"}, optional
            How a cell of the lattice meets a land surface that is not flat
            (``docs/method.md``, section 3). ``"continuum"`` climbs the
            relief band one plate at a time on the node lattice and converges
            to Litwiniszyn's continuum medium on sloping and real ground (no
            terraces); ``"nearest"`` (the paper's literal rule) rounds the
            surface to whole plates, so a slope becomes terraces and a
            uniform void under it subsides with a ripple of a quarter of its
            thickness at every step; ``"linear"`` lets a cell that the surface
            crosses capture the fraction of its cavity its height in the plate
            gives, which leaves a ripple of about a quarter of the slope in
            plates per cell. All three are the same on a flat surface.
        nodata_value : float or None, optional
            The value of ``topographic__elevation`` at a DEM's no-data nodes
            when the component is made (Landlab's ``nodata_value``). The
            component never changes the elevation there; the lattice sees
            the land surface of the nearest valid node instead, and what
            subsides there is the budget's ``nodata``. None (the default):
            every node is valid.
        horizontal_coefficient : float or None, optional
            The probability-integral method's horizontal displacement
            coefficient ``b`` (field values 0.2 to 0.4; Budryk-Knothe's
            ``B = b r`` is 0.32 r to 0.40 r): the surface moves sideways by
            ``U = b r grad(W)``, void by void, with ``r`` each void's own
            radius of influence in this medium, ``a sqrt(pi H / (2 b))`` for
            a void ``H`` below the surface, so that ``U_max = b W0`` over a
            supercritical panel; tilt, curvature, strain and the damage
            category follow. At most 2 (no ground moves sideways twice as
            far as it sinks; a warning outside 0.1 to 0.6: the ranges of
            ``docs/limits.md``). None (the default): the medium's own
            displacement (the flux-vector rule of the paper), whose
            coefficient is ``1 / (2 pi tan(beta))``, 0.08 at ``tan(beta) =
            2``.
        propagation_angle : float, optional
            The angle of propagation ``theta`` of an inclined seam, in degrees
            from horizontal, ``0 < theta <= 90``: a void's trough lies
            ``H cot(theta)`` towards ``propagation_direction`` of it, ``H``
            its depth below the land surface (in practice ``theta = 90 - k
            alpha`` for a seam dipping ``alpha``, ``k`` 0.5 to 0.8 by
            overburden). At least 10 (a trough 5.7 times its depth from its
            void; a warning below 45). 90 (the default): straight up.
        propagation_direction : float, optional
            Where the trough moves, in degrees counter-clockwise from +x:
            down the dip, as :meth:`~landlab_subsidence.sources.Seam.inclined`'s
            ``dip_direction``.
        tan_beta : float or None, optional
            Instead of ``cell_height``, Knothe's ``tan(beta)``: plates that
            thin with depth, ``b(z) = pi a**2 tan(beta)**2 / (4 z)`` a depth
            ``z`` below the land surface over the point, so that a void
            ``H`` under it spreads as Knothe's trough of radius ``H /
            tan(beta)`` at every depth, and under relief as Litwiniszyn's
            medium graded from the ground above
            (:attr:`~landlab_subsidence.engine.Medium.local_grading`). Its
            own horizontal displacement at the surface is nil: give
            ``horizontal_coefficient`` with it. From 0.3 to 100 (measured
            values are 1 to 3.5; a warning outside 1 to 4): a step's work
            grows about as ``tan_beta**-4``, 5 s for a 31 x 41 grid at 0.3.
        slope_slip_coefficient : float or None, optional
            ``D`` of the slip of sloping ground (the probability-integral
            method's extension to hilly terrain): where the land surface
            slopes by ``tan(phi)`` the subsiding ground moves a further
            ``D W tan(phi)`` down the slope and ``D W tan(phi)**2`` down
            (:attr:`~landlab_subsidence.engine.Medium.slope_slip_coefficient`);
            nil on flat ground. The volume it lowers is the budget's
            ``slipped``. At most 10 (a warning above 1, where the slip on a
            45 degree slope passes the subsidence). None (the default): no
            slip.
        medium : MediumSpec or None, optional
            The medium built once, instead of ``cell_height``,
            ``surface_rule``, ``horizontal_coefficient``, the drift,
            ``tan_beta`` and ``slope_slip_coefficient``
            (:class:`~landlab_subsidence.engine.MediumSpec`; giving both is
            refused). Its datum (``top``, ``band_floor``) fixes where the
            lattice's plates fall for every step: the land surface must stay
            between the two, and ground beyond a trough's reach then leaves
            it as it is, to round-off, however the surface erodes.
        """
        if not isinstance(grid, RasterModelGrid):
            raise TypeError(
                f"grid must be a landlab RasterModelGrid, got {type(grid).__name__}"
            )
        if grid.dx != grid.dy:
            raise ValueError(
                f"grid must have equal spacing in x and y, got dx={grid.dx}, "
                f"dy={grid.dy}"
            )
        if medium is not None:
            spec = MediumSpec.of(
                medium, cell_height=cell_height, surface_rule=surface_rule,
                horizontal_coefficient=horizontal_coefficient,
                propagation_angle=propagation_angle,
                propagation_direction=propagation_direction, tan_beta=tan_beta,
                slope_slip_coefficient=slope_slip_coefficient,
            )  # fmt: skip
            cell_height, tan_beta = spec.cell_height, spec.tan_beta
            surface_rule = spec.surface_rule
            horizontal_coefficient = spec.horizontal_coefficient
            propagation_angle = spec.propagation_angle
            propagation_direction = spec.propagation_direction
            slope_slip_coefficient = spec.slope_slip_coefficient
        # checked without the grid, by the function a scenario's check runs
        keys = subsidence_parameters(
            cell_height=cell_height,
            subsidence_factor=subsidence_factor,
            time_constant=time_constant,
            keep_indices=keep_indices,
            surface_rule=surface_rule,
            nodata_value=nodata_value,
            horizontal_coefficient=horizontal_coefficient,
            propagation_angle=propagation_angle,
            propagation_direction=propagation_direction,
            tan_beta=tan_beta,
            slope_slip_coefficient=slope_slip_coefficient,
        )
        self._cell_height, self._tan_beta = keys["cell_height"], keys["tan_beta"]
        self._q, self._c = keys["subsidence_factor"], keys["time_constant"]
        self._keep_indices = keep_indices
        self._surface_rule = keys["surface_rule"]
        self._horizontal = keys["horizontal_coefficient"]
        # how the ground moves beyond the lattice's own rule, for every step's medium
        self._drift = keys["drift"]
        self._spec = medium or MediumSpec(
            self._cell_height, self._tan_beta, self._surface_rule,
            self._horizontal, **self._drift,
        )  # fmt: skip
        nodata_value = keys["nodata_value"]

        super().__init__(grid)
        all_finite(grid.at_node["topographic__elevation"], "topographic__elevation")
        self._nodata_value = nodata_value
        self._nodata, self._nearest = nodata_nodes(
            grid.at_node["topographic__elevation"], grid.shape, nodata_value
        )
        if self._spec.top is not None or self._spec.band_floor is not None:
            # a datum must hold the land surface (here, and at every step)
            self._spec.over(self._surface().reshape(grid.shape), grid.dx)
        self.initialize_output_fields()
        if keep_indices:
            for name in INDEX_FIELDS:
                if name not in grid.at_node:
                    grid.add_zeros(
                        name,
                        at="node",
                        dtype=self.var_type(name),
                        units=self.var_units(name),
                    )

        self._queue: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        # subsidence, ux, uy still to come, and the rows and columns that
        # hold any of it: work is done only there
        self._pending = np.zeros((3,) + grid.shape)
        self._pending_region: tuple[slice, slice] | None = None
        # what a step without time constant propagated, applied at once
        self._fresh: tuple | None = None
        self._pending_outside = 0.0
        self._last_region: tuple[slice, slice] | None = None
        self._budget = dict.fromkeys(list(BUDGET)[:-1], 0.0)

    # ------------------------------------------------------------------
    @property
    def cell_height(self) -> float | None:
        """Plate height ``b`` of the lattice (None when graded by ``tan_beta``)."""
        return self._cell_height

    @property
    def medium(self) -> MediumSpec:
        """The medium, before the land surface of any step
        (:class:`~landlab_subsidence.engine.MediumSpec`)."""
        return self._spec

    @property
    def tan_beta(self) -> float | None:
        """Knothe's ``tan(beta)`` of a lattice graded by depth, or None."""
        return self._tan_beta

    @property
    def subsidence_factor(self) -> float:
        """Fraction q of the void volume that reaches the surface."""
        return self._q

    @property
    def time_constant(self) -> float | None:
        """Knothe's time constant c, or None for immediate subsidence."""
        return self._c

    @property
    def surface_rule(self) -> str:
        """How the lattice meets the land surface: ``"continuum"``, ``"nearest"``
        or ``"linear"``."""
        return self._surface_rule

    @property
    def horizontal_coefficient(self) -> float | None:
        """The PIM's ``b`` of ``U = b r grad(W)``, or None (the medium's own)."""
        return self._horizontal

    @property
    def slope_slip_coefficient(self) -> float | None:
        """``D`` of the slip of sloping ground, or None (no slip)."""
        return self._drift["slope_slip_coefficient"]

    @property
    def propagation_angle(self) -> float:
        """The angle of propagation of inclined seams, degrees from horizontal."""
        return float(self._drift["propagation_angle"])

    @property
    def propagation_direction(self) -> float:
        """Where the trough drifts, degrees counter-clockwise from +x."""
        return float(self._drift["propagation_direction"])

    @property
    def nodata_value(self) -> float | None:
        """The elevation that marks a no-data node, or None."""
        return self._nodata_value

    @property
    def nodata_nodes(self) -> np.ndarray:
        """The no-data nodes, as a boolean array at node (copy).

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 3))
        >>> z = grid.add_zeros("topographic__elevation", at="node")
        >>> z[:3] = -9999.0
        >>> FiniteCellSubsidence(grid, nodata_value=-9999.0).nodata_nodes[:4]
        array([ True,  True,  True, False])
        """
        if self._nodata is None:
            return np.zeros(self._grid.number_of_nodes, dtype=bool)
        return self._nodata.copy()

    @property
    def lattice_surface(self) -> np.ndarray:
        """The land surface the lattice meets, at node (copy).

        ``topographic__elevation``, but at the no-data nodes the elevation of
        the nearest valid node.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 3))
        >>> z = grid.x_of_node + 10.0 * grid.y_of_node
        >>> z = grid.add_field("topographic__elevation", z, at="node")
        >>> z[grid.x_of_node == 0.0] = -9999.0
        >>> sub = FiniteCellSubsidence(grid, nodata_value=-9999.0)
        >>> sub.lattice_surface.reshape(grid.shape)
        array([[ 1.,  1.,  2.],
               [11., 11., 12.],
               [21., 21., 22.]])
        """
        return np.array(self._surface(), dtype=float)

    @property
    def volume_budget(self) -> dict[str, float]:
        """Volumes of void opened and where they went.

        ``void``: void opened and propagated so far; ``slipped``: surface
        lowering by the slip of sloping ground, which no void opened
        (``slope_slip_coefficient``); ``absorbed``: taken up by bulking,
        ``(1 - q) * void``; ``subsided``: volume of surface lowering applied
        on the grid's valid nodes; ``outside``: surface lowering that fell
        beyond the grid's edges; ``nodata``: surface lowering at the no-data
        nodes; ``pending``: still to come under the time function. ``void +
        slipped = absorbed + subsided + outside + nodata + pending`` holds to
        round-off. Voids queued but not yet propagated are not counted.
        """
        budget = dict(self._budget)
        pending = 0.0
        if self._pending_region is not None:
            pending = float(self._pending[0][self._pending_region].sum())
        budget["pending"] = self._pending_outside + pending * self._cell_area
        return {key: float(value) for key, value in budget.items()}

    @property
    def pending_subsidence(self) -> np.ndarray:
        """Subsidence at nodes still to come under the time function (copy)."""
        return self._pending[0].reshape(-1).copy()

    @property
    def _cell_area(self) -> float:
        return self._grid.dx * self._grid.dy

    # ------------------------------------------------------------------
    def get_state(self) -> dict[str, np.ndarray]:
        """What the next steps depend on besides the grid's fields (copies).

        With the grid's fields (the land surface, the subsidence and its
        increment, the horizontal displacements), this is all the component
        carries from one step to the next: the movement still pending under
        the time function (at node), the rows and columns that hold it and
        that the last step changed (``[row0, row1, col0, col1]``, ``-1``
        for none), the volume pending beyond the grid's edges, and the
        budget's running sums. :meth:`set_state` on a component made on the
        same grid, with those fields restored, carries on exactly: the same
        steps give the same numbers to the last bit. Take it between steps
        (no void queued).

        Returns
        -------
        dict of str to ndarray
            Float arrays (0-d for volumes), int64 arrays for the regions.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((5, 5))
        >>> _ = grid.add_zeros("topographic__elevation", at="node")
        >>> sub = FiniteCellSubsidence(grid, time_constant=0.5)
        >>> sub.add_void(1.0, -3.0)
        >>> sub.run_one_step(1.0)
        >>> state = sub.get_state()
        >>> sorted(state)  # doctest: +NORMALIZE_WHITESPACE
        ['budget_absorbed', 'budget_nodata', 'budget_outside', 'budget_slipped',
         'budget_subsided', 'budget_void', 'last_region', 'pending_displacement_x',
         'pending_displacement_y', 'pending_outside', 'pending_region',
         'pending_subsidence']
        >>> state["pending_region"]
        array([0, 5, 0, 5])
        >>> other = FiniteCellSubsidence(grid, time_constant=0.5)
        >>> other.set_state(state)
        >>> other.volume_budget == sub.volume_budget
        True
        """
        if self._queue:
            raise ValueError(
                "voids are queued for the next step; take the state between steps"
            )
        n = self._grid.number_of_nodes
        state = {
            f"pending_{part}": self._pending[k].reshape(n).copy()
            for k, part in enumerate(_PENDING_PARTS)
        }
        state["pending_region"] = _region_array(self._pending_region)
        state["last_region"] = _region_array(self._last_region)
        state["pending_outside"] = np.array(float(self._pending_outside))
        for key, value in self._budget.items():
            state[f"budget_{key}"] = np.array(float(value))
        return state

    def set_state(self, state: dict) -> None:
        """Take up the state :meth:`get_state` gave (on a component like this).

        Parameters
        ----------
        state : dict
            Every key :meth:`get_state` gives, with arrays of its shapes.

        Raises
        ------
        ValueError
            Naming the key, if one is missing or unknown, of the wrong shape,
            not finite or (a region) not within the grid; nothing changes
            then.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 3))
        >>> _ = grid.add_zeros("topographic__elevation", at="node")
        >>> sub = FiniteCellSubsidence(grid)
        >>> state = sub.get_state()
        >>> state["pending_region"] = np.array([0, 9, 0, 3])
        >>> sub.set_state(state)
        Traceback (most recent call last):
        ...
        ValueError: state pending_region must be [row0, row1, col0, col1] within \
the grid's 3 x 3 nodes (or all -1), got [0, 9, 0, 3]
        """
        expected = self.get_state()
        given = set(state) if isinstance(state, dict) else set()
        if given != set(expected):
            missing = sorted(set(expected) - given)
            unknown = sorted(given - set(expected))
            raise ValueError(
                f"state must have the keys {sorted(expected)}; missing {missing}, "
                f"unknown {unknown}"
            )
        values = {}
        for key, like in expected.items():
            value = np.asarray(state[key])
            if value.shape != like.shape:
                raise ValueError(
                    f"state {key} must have shape {like.shape}, got {value.shape}"
                )
            if like.dtype.kind == "i":
                values[key] = _region_slices(value, key, self._grid.shape)
            else:
                value = value.astype(float)
                all_finite(value, f"state {key}")
                values[key] = value
        for k, part in enumerate(_PENDING_PARTS):
            self._pending[k].reshape(-1)[:] = values[f"pending_{part}"]
        self._pending_region = values["pending_region"]
        self._last_region = values["last_region"]
        self._pending_outside = float(values["pending_outside"])
        for key in self._budget:
            self._budget[key] = float(values[f"budget_{key}"])
        self._fresh = None

    # ------------------------------------------------------------------
    def add_void(self, thickness, roof_elevation) -> None:
        """Queue a void opened now, to be propagated at the next step.

        Parameters
        ----------
        thickness : float, array at node, or field name
            Thickness of the void (volume per plan area); zero where none.
        roof_elevation : float, array at node, or field name
            Elevation of the void's roof; it must not lie above the land
            surface where the void is. If the land surface is lowered below a
            queued roof before the next step, that void opens at the surface.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 3))
        >>> _ = grid.add_zeros("topographic__elevation", at="node")
        >>> sub = FiniteCellSubsidence(grid)
        >>> sub.add_void(-1.0, -10.0)
        Traceback (most recent call last):
        ...
        ValueError: thickness must not be negative (min -1.0)
        """
        _, _, void = self._checked_void(thickness, roof_elevation)
        if void[0].size:
            self._queue.append(void)

    def run_one_step(self, dt: float) -> None:
        """Propagate the voids opened since the last step and apply them.

        Parameters
        ----------
        dt : float
            Length of the step. It sets how much void ``void__opening_rate``
            opens and, with a time constant, how much of the pending
            subsidence appears.

        Examples
        --------
        A void opening at 0.5 per unit time, four plates down, for two steps
        (the second step's void climbs under the trough of the first, so the
        centre is not quite the flat ground's 36 / 256 of the whole void):

        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((5, 5))
        >>> _ = grid.add_zeros("topographic__elevation", at="node")
        >>> rate = grid.add_zeros("void__opening_rate", at="node")
        >>> _ = grid.add_full("void__roof_elevation", -4.0, at="node")
        >>> rate[12] = 0.5
        >>> sub = FiniteCellSubsidence(grid)
        >>> sub.run_one_step(1.0)
        >>> sub.run_one_step(1.0)
        >>> round(grid.at_node["topographic__subsidence"][12] * 256, 4)
        38.0894
        >>> sub.volume_budget["void"]
        1.0
        """
        dt = real_number(dt, "dt")
        if not dt >= 0.0 or math.isinf(dt):
            raise ValueError(f"dt must be a non-negative finite number, got {dt}")
        grid = self._grid
        z = self._surface()
        top = float(z.max())
        if not (math.isfinite(top) and math.isfinite(float(z.min()))):
            all_finite(z, "topographic__elevation")
        voids = list(self._queue)
        opened = self._opened_by_rate(dt, z)
        if opened is not None:
            voids.append(opened)

        self._propagate(voids, z)
        self._queue.clear()
        self._apply(knothe_fraction(self._c, dt))
        if self._keep_indices:
            at = grid.at_node
            for name, values in deformation_fields(grid).items():
                at[name][:] = values

    # ------------------------------------------------------------------
    def section(
        self,
        thickness,
        roof_elevation,
        *,
        row: int | None = None,
        column: int | None = None,
    ):
        """Displacement of the medium in a vertical section over a void.

        The component keeps the surface effect of the voids it propagated,
        not the voids, and a void's displacement field depends on the land
        surface it migrates to; so the void is given here and meets the land
        surface as it stands now, as a void added now would. The component's
        state does not change. The subsidence factor scales the whole field,
        as it scales the surface; the time function does not apply (this is
        the final field). See
        :func:`landlab_subsidence.datasets.section.vertical_section`.

        Parameters
        ----------
        thickness, roof_elevation : float, array at node, or field name
            The void, as for :meth:`add_void`.
        row, column : int
            Row (plane of constant y) or column of nodes; give exactly one.

        Returns
        -------
        xarray.Dataset
            Dims ``("z", "x")`` (row) or ``("z", "y")`` (column).

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((5, 5))
        >>> _ = grid.add_zeros("topographic__elevation", at="node")
        >>> sub = FiniteCellSubsidence(grid, subsidence_factor=0.5)
        >>> void = grid.zeros(at="node")
        >>> void[grid.x_of_node == 2] = 1.0
        >>> ds = sub.section(void, -2.0, row=2)
        >>> ds["vertical_displacement"].sel(z=0.0).values[1::2] * 8
        array([0., 1., 2., 1., 0.])
        """
        thickness, roof = self._void_arrays(thickness, roof_elevation)
        surface, thickness, roof = self._surface_and_void(thickness, roof)
        medium = self._medium(surface)
        ds = _section.vertical_section(
            surface,
            thickness,
            roof,
            row=row,
            column=column,
            xy_of_lower_left=self._grid.xy_of_lower_left,
            medium=medium,
        )
        return self._scaled(ds)

    def line_section(
        self,
        thickness,
        roof_elevation,
        start: tuple[float, float],
        end: tuple[float, float],
        num: int | None = None,
    ):
        """Displacement of the medium and of the surface along a straight line.

        As :meth:`section`, along the line from ``start`` to ``end`` (``(x,
        y)`` inside the grid, ``num`` points); see
        :func:`landlab_subsidence.datasets.section.line_section`.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((7, 7), xy_spacing=10.0)
        >>> _ = grid.add_zeros("topographic__elevation", at="node")
        >>> sub = FiniteCellSubsidence(grid, cell_height=10.0)
        >>> void = grid.zeros(at="node")
        >>> void[24] = 1.0
        >>> ds = sub.line_section(void, -40.0, (0.0, 30.0), (60.0, 30.0), num=7)
        >>> ds["surface_subsidence"].values * 256
        array([ 0.,  6., 24., 36., 24.,  6.,  0.])
        """
        thickness, roof = self._void_arrays(thickness, roof_elevation)
        surface, thickness, roof = self._surface_and_void(thickness, roof)
        medium = self._medium(surface)
        ds = _section.line_section(
            surface,
            thickness,
            roof,
            start=start,
            end=end,
            num=num,
            xy_of_lower_left=self._grid.xy_of_lower_left,
            medium=medium,
        )
        return self._scaled(ds)

    def _checked_void(self, thickness, roof_elevation):
        """A void's arrays at node, and its (nodes, roof, thickness) where it is.

        Raises, naming the argument, on anything :meth:`add_void` refuses.
        """
        thickness = values_at_node(self._grid, thickness, "thickness")
        roof = values_at_node(self._grid, roof_elevation, "roof_elevation")
        # only where there is a void do its values matter; NaN counts as one
        where = np.flatnonzero(thickness)
        t = thickness[where]
        all_finite(t, "thickness", where)
        if np.any(t < 0.0):
            raise ValueError(f"thickness must not be negative (min {t.min()})")
        # (a void of 1e300 dropped the land surface to -5e298: every void after
        # it lay above the ground)
        in_range(t, "thickness", warn=False)
        r = roof[where]
        all_finite(r, "roof_elevation", where)
        surface = self._surface()
        z = surface[where]
        _check_roof(r, z, "roof_elevation", where)
        _check_depth(self._medium_of(surface), r, "roof_elevation")
        return thickness, roof, (where, r, t)

    def _void_arrays(self, thickness, roof_elevation):
        thickness, roof, _ = self._checked_void(thickness, roof_elevation)
        return thickness, roof

    def _surface(self):
        """The land surface the lattice meets: the elevation, continued from
        the nearest valid node at the no-data nodes."""
        z = self._grid.at_node["topographic__elevation"]
        return z if self._nearest is None else z[self._nearest]

    def _surface_and_void(self, thickness, roof):
        shape = self._grid.shape
        z = self._surface()
        all_finite(z, "topographic__elevation")
        return z.reshape(shape), thickness.reshape(shape), roof.reshape(shape)

    def _scaled(self, ds):
        for name in _section.DISPLACEMENT_VARIABLES:
            if name in ds:
                ds[name] = ds[name].copy(data=ds[name].values * self._q)
        return ds

    # ------------------------------------------------------------------
    def _opened_by_rate(self, dt, z):
        """The void that the opening-rate fields open in a step of ``dt``."""
        at = self._grid.at_node
        if "void__opening_rate" not in at:
            return None
        rate = at["void__opening_rate"]
        where = np.flatnonzero(rate)
        r = rate[where]
        all_finite(r, "void__opening_rate", where)
        if np.any(r < 0.0):
            raise ValueError(f"void__opening_rate must not be negative (min {r.min()})")
        if where.size == 0 or dt == 0.0:
            return None
        if "void__roof_elevation" not in at:
            raise ValueError(
                "void__roof_elevation field is required where "
                "void__opening_rate is positive"
            )
        in_range(r * dt, "void__opening_rate * dt", warn=False, key="thickness")
        roof = at["void__roof_elevation"][where]
        all_finite(roof, "void__roof_elevation", where)
        _check_roof(roof, z[where], "void__roof_elevation", where)
        _check_depth(self._medium_of(z), roof, "void__roof_elevation")
        return where, roof, r * dt

    def _medium(self, surface):
        """The medium over the land surface as it stands."""
        return self._spec.over(surface, self._grid.dx)

    def _medium_of(self, surface):
        """The medium's plates over a surface (anchored, without its band)."""
        return self._spec.plates(float(np.max(surface)), self._grid.dx)

    def _propagate(self, voids, z):
        """Run the engine on the voids and add what they give to pending."""
        if not voids:
            return
        where = np.concatenate([v[0] for v in voids])
        # a roof the land surface has since fallen below opens at it
        roof = np.minimum(np.concatenate([v[1] for v in voids]), z[where])
        thickness = np.concatenate([v[2] for v in voids])
        surface = z.reshape(self._grid.shape)
        moved = propagate_at(
            surface, Voids(where, roof, thickness), self._medium(surface), crop=True
        )
        del where, roof, thickness
        q = self._q
        self._budget["void"] += moved.void_volume
        self._budget["slipped"] += q * moved.slip_volume
        self._budget["absorbed"] += (1.0 - q) * moved.void_volume
        self._pending_outside += q * moved.outside_volume
        region = moved.region
        parts = (moved.subsidence, moved.displacement_x, moved.displacement_y)
        if q != 1.0:
            for part in parts:
                part *= q
        if self._c is None and self._pending_region is None:
            # all of it appears in this step: no need to go through pending
            self._fresh = (region, parts)
            return
        for k, part in enumerate(parts):
            self._pending[k][region] += part
        self._pending_region = _union(self._pending_region, region)

    def _apply(self, fraction):
        """Apply ``fraction`` of the pending movement to the grid's fields."""
        at = self._grid.at_node
        shape = self._grid.shape
        increment = at["topographic__subsidence_increment"].reshape(shape)
        if self._last_region is not None:
            increment[self._last_region] = 0.0
        outside_step = self._pending_outside * fraction
        self._pending_outside -= outside_step
        self._budget["outside"] += outside_step
        pending = None
        if self._fresh is not None:
            region, step = self._fresh
            self._fresh = None
        else:
            region = self._pending_region
            if region is None:
                self._last_region = None
                return
            pending = self._pending[(slice(None),) + region]
            # all of it at once: apply the pending arrays themselves, then clear
            step = pending if fraction == 1.0 else pending * fraction
        self._last_region = region
        if self._nodata is None:
            # one pass over the five fields instead of five
            lowered = lower_surface(
                at["topographic__elevation"].reshape(shape)[region],
                at["topographic__subsidence"].reshape(shape)[region],
                increment[region],
                at["topographic__horizontal_displacement_x"].reshape(shape)[region],
                at["topographic__horizontal_displacement_y"].reshape(shape)[region],
                *step,
            )
            self._budget["subsided"] += lowered * self._cell_area
        else:
            # the elevation of a no-data node stays nodata_value
            valid = ~self._nodata.reshape(shape)[region]
            lowered = step[0].sum()
            on_valid = np.where(valid, step[0], 0.0)
            kept = on_valid.sum()
            self._budget["subsided"] += float(kept) * self._cell_area
            self._budget["nodata"] += float(lowered - kept) * self._cell_area
            at["topographic__elevation"].reshape(shape)[region] -= on_valid
            at["topographic__subsidence"].reshape(shape)[region] += step[0]
            increment[region] = step[0]
            for k, axis in ((1, "x"), (2, "y")):
                name = f"topographic__horizontal_displacement_{axis}"
                at[name].reshape(shape)[region] += step[k]
        if pending is None:
            return
        if fraction == 1.0:
            pending[...] = 0.0
            self._pending_region = None
        else:
            pending -= step


_PENDING_PARTS = ("subsidence", "displacement_x", "displacement_y")


def _region_array(region) -> np.ndarray:
    """``[row0, row1, col0, col1]`` of a (rows, cols) slice pair; -1 for None."""
    if region is None:
        return np.full(4, -1, dtype=np.int64)
    rows, cols = region
    return np.array([rows.start, rows.stop, cols.start, cols.stop], dtype=np.int64)


def _region_slices(bounds, key, shape):
    """The slice pair of ``[row0, row1, col0, col1]`` (None for all -1), checked."""
    bounds = [int(b) for b in bounds]
    if bounds == [-1] * 4:
        return None
    r0, r1, c0, c1 = bounds
    if not (0 <= r0 <= r1 <= shape[0] and 0 <= c0 <= c1 <= shape[1]):
        raise ValueError(
            f"state {key} must be [row0, row1, col0, col1] within the grid's "
            f"{shape[0]} x {shape[1]} nodes (or all -1), got {bounds}"
        )
    return slice(r0, r1), slice(c0, c1)


def _union(a, b):
    """The smallest (rows, cols) slice pair that covers both, either may be None.

    A region empty along an axis (a movement the drift carried wholly past
    the grid's edge) covers nothing and does not widen the other.
    """
    if a is None or _empty(a):
        return b
    if b is None or _empty(b):
        return a
    return tuple(
        slice(min(p.start, q.start), max(p.stop, q.stop))
        for p, q in zip(a, b, strict=True)
    )


def _empty(region):
    """Whether a (rows, cols) slice pair on the grid holds no node."""
    return any(axis.stop <= axis.start for axis in region)


def _check_depth(medium, roof, name):
    """Raise naming ``name`` if a void lies deeper than physics or the lattice
    takes."""
    if roof.size:
        depth = medium.top - float(roof.min())
        in_range(depth, f"{name}: the depth of a void below the top of the land "
                 "surface", warn=False, key="depth")  # fmt: skip
        plates = medium.plates_below_top(float(roof.min()))
        if not plates <= MAX_PLATES:
            raise ValueError(
                f"{name}: a void lies {plates:.3g} plates (cell_height "
                f"{medium.cell_height:g}) below the top of the land surface; the "
                f"lattice takes at most {MAX_PLATES:.0e}"
            )


def _check_roof(roof, z, name, nodes):
    """Raise naming ``name`` if a void's roof lies above the land surface."""
    above = roof > z
    if np.any(above):
        k = int(np.flatnonzero(above)[0])
        raise ValueError(
            f"{name} lies above the land surface at {np.count_nonzero(above)} "
            f"node(s), first at node {nodes[k]} ({roof[k]} > {z[k]})"
        )
