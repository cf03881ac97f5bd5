"""From a map of measured subsidence back to the voids that caused it.

Over a given land surface the medium is linear: the subsidence is ``w = q G
t``, ``t`` the thickness of a void at each node with its roof where the seam
is (:func:`~landlab_subsidence.engine.propagate_at`), ``q`` the subsidence
factor. :func:`infer_voids` finds the thickness that explains the observed
subsidence: non-negative, regularised least squares on the medium's own
operator, matrix-free (the forward model is the engine's propagation, its
transpose the descent of :func:`~landlab_subsidence.engine.subsidence_adjoint`),

``minimise |A t - d|**2 + mu |D t|**2  over  t >= 0``,

``A`` the forward model sampled where ``d`` was observed and ``D`` the
differences between neighbouring nodes, so that ``mu`` (dimensionless)
weighs the roughness of the void against the misfit. The smoothing ``mu`` is
given, or chosen by the discrepancy principle from a given noise level (the
misfit equal to what the noise explains), or, without one, at the corner of
the L-curve (the discrepancy principle's search: bisection to a bracket,
then regula falsi on the log of the misfit, each solve started from the
nearest less smooth solution). A survey of few points (at most 1,000, and a
quarter of the nodes) has its ``A`` formed once, sparse, by a run of the
transpose for each point; the solver's products are then a matrix's. The
thickness a subsidence map implies at a depth is well constrained in volume
and position; its detail below the trough's width is not (the medium
spreads it), which is what the smoothing says.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import warnings
from dataclasses import dataclass
from dataclasses import field

import numpy as np
from landlab import RasterModelGrid
from scipy.optimize import Bounds
from scipy.optimize import minimize
from scipy.sparse.linalg import LinearOperator
from scipy.sparse.linalg import cg
from threadpoolctl import threadpool_limits

from landlab_subsidence._checks import positive_number
from landlab_subsidence.calibrate.survey import Survey
from landlab_subsidence.engine import Adjoint
from landlab_subsidence.engine import MediumSpec
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.progress import Progress
from landlab_subsidence.progress import check_progress
from landlab_subsidence.progress import stage

__all__ = ["DepthScan", "VoidInversion", "infer_voids", "scan_roof_depth"]


@dataclass(frozen=True)
class VoidInversion:
    """What :func:`infer_voids` found.

    Attributes
    ----------
    thickness : ndarray of float
        The inferred void's thickness at nodes (never negative).
    modelled : ndarray of float
        The subsidence it gives where each value was observed.
    residuals : ndarray of float
        Observed less modelled, at the same places.
    rms : float
        Root mean square of the residuals.
    smoothing : float
        The smoothing ``mu`` used.
    smoothing_rule : str
        How it was chosen: ``"given"``, ``"discrepancy"`` (from the noise
        level: the misfit is what the noise explains) or ``"l-curve"`` (the
        corner of the curve of roughness against misfit).
    chi_square : float or None
        With a noise level, the misfit over the noise variance per
        observation (about 1 when the model explains the data to the noise).
    volume : float
        The inferred void's volume.
    converged : bool
        Whether the last solve met its tolerance.
    volume_standard_error : float or None
        The standard error of ``volume``: ``volume_in`` of every node (see
        there for what it means and what it leaves out). None where no node
        is free of the bound (no void found), or where, without ``noise``,
        the residuals are all zero (no noise level to scale it with).
    noise_level : float
        The noise level ``sigma`` the standard errors scale with: the given
        ``noise``, or else the rms residual (which the fit's own degrees of
        freedom make a little smaller than the noise: the standard errors
        then are too, by ``sqrt(m / (m - p))`` for ``m`` observations and
        ``p`` the fit's effective number of parameters).
    """

    thickness: np.ndarray
    modelled: np.ndarray
    residuals: np.ndarray
    rms: float
    smoothing: float
    smoothing_rule: str
    chi_square: float | None
    volume: float
    converged: bool
    volume_standard_error: float | None = None
    noise_level: float | None = None
    _posterior: _Posterior | None = field(default=None, repr=False, compare=False)
    _cell_area: float = field(default=1.0, repr=False, compare=False)

    def volume_in(
        self, region, *, rtol: float = 1e-6, maxiter: int = 5000
    ) -> tuple[float, float | None]:
        """The inferred void's volume in a region, and its standard error.

        The standard error is the posterior standard deviation of the
        volume under the Gaussian of the problem linearised at the solution
        and conditional on its active set: the nodes held at the bound (no
        void) stay fixed, the smoothing is taken as a Gaussian prior
        (``mu |D t|**2 / sigma**2``), the noise as independent with the
        standard deviation ``sigma`` of ``noise_level``. For the
        weights ``c`` of the region's nodes (their cell's area),
        ``var(c^T t) = sigma**2 c_F^T H_F^-1 c_F``, ``H = A^T A + mu D^T
        D`` (half the Hessian of the objective) on the free nodes ``F``,
        by one preconditioned conjugate-gradient solve: each iteration a
        product with ``A`` and one with its transpose (a run of the engine
        and one of its transpose, or, for a survey of at most 1,000 points
        and a quarter of the nodes, a sparse ``A`` formed once by as many
        runs of the transpose as there are points).

        What it does not hold: the error of the medium's parameters (cell
        height, subsidence factor) and of the roof's depth (which trades
        off with the void's spread: :func:`scan_roof_depth`), and the
        bound's own part: where nodes at zero could take a void, the number
        understates the uncertainty (it is the spread of a void that stays
        where it was found). Nor does it hold the bias of the smoothing and
        the bound together: a smoothed edge of a panel would dip below zero
        beside it, the bound cuts that off, and the volume comes out a
        little large even without noise (0.8 % for the panel of the example
        below, with a standard error of 0.05 %; 0.6 % against 0.012 % on
        the 500 x 500 benchmark, ``benchmarks/inversion.py``). It says how
        far the noise moves the volume, not how far the volume is from the
        truth. Over repeated noise on one void the estimate scatters by
        ``sigma**2 c^T H^-1 A^T A H^-1 c`` (when no node is at the bound),
        less than this: the difference is what the smoothing's prior leaves
        unknown, a few per cent for the total volume (the roughness says
        nothing of a constant thickness), more for a small region.

        Its cost is a product with ``A`` and one with its transpose an
        iteration. Where the observations are fewer than the free nodes the
        gradients are preconditioned by the smoothing's own part, ``mu
        D_F^T D_F`` (a sparse factorisation), which leaves about as many
        iterations as observations (309 for the default scenario's survey
        of 200 points, against 2,139 unpreconditioned); where they are as
        many, by the medium's closed-form spectrum over flat-ish ground
        (``q**2 rho G**2 + mu D^T D``, ``G`` a Gaussian of Knothe's ``r``,
        by cosine transforms: 80 iterations against 245 at 200 x 200). The
        same again for each further region (``python
        benchmarks/inversion.py`` times them).

        Parameters
        ----------
        region : array of bool at node, or array of int
            The region: a mask with one value per node (or the grid's
            shape), or the ids of its nodes (each once).
        rtol : float, optional
            The relative residual the conjugate gradients stop at; the
            variance's own error is of the order of its square.
        maxiter : int, optional
            The most iterations; a solve stopped by it warns
            (``RuntimeWarning``) and gives a lower bound (conjugate
            gradients from zero approach the variance from below).

        Returns
        -------
        volume : float
            The inferred void's volume in the region.
        standard_error : float or None
            Its standard error; None where no node of the region is free
            of the bound (the inversion found no void there; the error is
            then one the bound alone sets, which this cannot tell), and
            where ``volume_standard_error`` is None.

        Raises
        ------
        ValueError
            For a region that is not a mask at node or node ids.

        Examples
        --------
        A panel 20 m down under flat ground, its trough measured at every
        node with 2 mm of noise: the void's volume and that of the grid's
        west half, with their standard errors:

        >>> import numpy as np
        >>> from landlab import RasterModelGrid
        >>> from landlab_subsidence import FiniteCellSubsidence
        >>> def flat_grid():
        ...     grid = RasterModelGrid((14, 14), xy_spacing=10.0)
        ...     _ = grid.add_zeros("topographic__elevation", at="node")
        ...     return grid
        >>> mined = flat_grid()
        >>> panel = (abs(mined.x_of_node - 65) < 30) & (abs(mined.y_of_node - 65) < 20)
        >>> sub = FiniteCellSubsidence(mined, cell_height=5.0)
        >>> sub.add_void(np.where(panel, 2.0, 0.0), -20.0)
        >>> sub.run_one_step(1.0)
        >>> rng = np.random.default_rng(0)
        >>> w = mined.at_node["topographic__subsidence"] + rng.normal(0, 0.002, 196)
        >>> found = infer_voids(flat_grid(), w, -20.0, cell_height=5.0,
        ...                     smoothing=1e-3, noise=0.002)
        >>> volume, error = found.volume_in(np.ones(196, dtype=bool))
        >>> bool(volume == found.volume and error == found.volume_standard_error)
        True
        >>> truth = 2.0 * panel.sum() * 100.0
        >>> print(f"{volume:.0f} +/- {error:.1f} m3 (truth {truth:.0f})")
        4842 +/- 2.7 m3 (truth 4800)
        >>> west, west_error = found.volume_in(mined.x_of_node < 65)
        >>> print(f"west half {west:.0f} +/- {west_error:.1f} m3")
        west half 2422 +/- 3.3 m3

        The data hold the whole void's volume better than where its halves
        part; the 42 m3 over the truth is the bias of the smoothing and the
        bound, not noise (the same data without noise give 4837 m3).
        """
        mask = _region(region, self.thickness.size, "region")
        rtol = positive_number(rtol, "rtol")
        if isinstance(maxiter, bool) or not isinstance(maxiter, (int, np.integer)):
            raise ValueError(f"maxiter must be a positive integer, got {maxiter!r}")
        if maxiter < 1:
            raise ValueError(f"maxiter must be a positive integer, got {maxiter}")
        volume = float(self.thickness[mask].sum()) * self._cell_area
        if self._posterior is None:
            return volume, None
        weights = np.where(mask, self._cell_area, 0.0)
        variance, converged = self._posterior.variance(weights, rtol, int(maxiter))
        if variance is None:
            return volume, None
        if not converged:
            warnings.warn(
                f"volume_in: the conjugate gradients did not reach rtol {rtol:g} "
                f"in {maxiter} iterations; the standard error is a lower bound",
                RuntimeWarning,
                stacklevel=2,
            )
        return volume, math.sqrt(max(variance, 0.0))


def infer_voids(
    grid: RasterModelGrid,
    observed,
    roof_elevation,
    *,
    cell_height: float | None = None,
    tan_beta: float | None = None,
    subsidence_factor: float = 1.0,
    surface_rule: str = "continuum",
    propagation_angle: float = 90.0,
    propagation_direction: float = 0.0,
    slope_slip_coefficient: float | None = None,
    horizontal_coefficient: float | None = None,
    line_of_sight=None,
    smoothing: float | None = None,
    noise: float | None = None,
    progress: Progress = False,
    medium: MediumSpec | None = None,
) -> VoidInversion:
    """The void, at a known roof, that explains a map of measured subsidence.

    Parameters
    ----------
    grid : RasterModelGrid
        The grid, with the land surface ``topographic__elevation`` as it
        stands.
    observed : array at node or Survey
        Measured subsidence (positive down) at nodes, NaN where not
        measured (an InSAR map resampled to the grid, levelling at nodes),
        or a :class:`~landlab_subsidence.calibrate.Survey` of points, the
        model read between nodes bilinearly.
    roof_elevation : float, array at node or field name
        Where the void's roof lies (a seam's roof).
    cell_height, tan_beta, subsidence_factor, surface_rule
        The medium, as for
        :class:`~landlab_subsidence.components.FiniteCellSubsidence`
        (``cell_height`` 1 by default).
    propagation_angle, propagation_direction, slope_slip_coefficient
        As for the component.
    horizontal_coefficient : float, optional
        The medium's horizontal displacement, ``U = b r grad(W)``, as for
        the component; needed with ``line_of_sight``.
    medium : MediumSpec, optional
        The medium built once, instead of ``cell_height``, ``tan_beta``,
        ``surface_rule``, the drift, ``slope_slip_coefficient`` and
        ``horizontal_coefficient``
        (:class:`~landlab_subsidence.engine.MediumSpec`).
    line_of_sight : (float, float), optional
        ``(incidence, heading)`` in degrees of a SAR track: ``observed`` is
        then the displacement along the line of sight, positive towards the
        satellite, ``e . (U_east, U_north, -W)`` with ``e = (-sin(i)
        cos(h), sin(i) sin(h), cos(i))`` for a right-looking sensor whose
        track heads ``h`` clockwise from north, seen at the incidence
        ``i``. The medium's horizontal displacement enters it: give
        ``horizontal_coefficient``. A sequence of such pairs, with a
        sequence of as many ``observed``, combines tracks (an ascending and
        a descending one), which tell the east-west movement from the
        vertical.
    smoothing : float, optional
        ``mu``, the weight of the roughness of the void against the misfit.
        By default chosen from ``noise`` (discrepancy principle) or, without
        it, at the corner of the L-curve.
    noise : float, optional
        Standard deviation of the measurement noise, in the units of
        ``observed``.
    progress : bool or callable, optional
        Report the stages as they go (it takes minutes on a large grid):
        the search for the smoothing (``"discrepancy search"``, a solve at
        each smoothing tried, at most 20; ``"L-curve"``, 17 solves; or the
        one ``"inversion"``), each solve's L-BFGS-B iterations, then
        ``"standard error"``'s conjugate-gradient iterations. True for a
        progress bar, a callable for ``progress(stage, done, total)``
        (:mod:`landlab_subsidence.progress`); False (the default) for none.

    Returns
    -------
    VoidInversion
        With the standard error of the volume
        (``volume_standard_error``, one more preconditioned
        conjugate-gradient solve, see :meth:`VoidInversion.volume_in`) and
        :meth:`VoidInversion.volume_in` for that of any region's.

    Examples
    --------
    A panel 60 m down under flat ground, its trough measured at every node
    with 2 mm of noise, found again to within a few per cent in volume:

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> from landlab_subsidence import FiniteCellSubsidence
    >>> def flat_grid():
    ...     grid = RasterModelGrid((30, 30), xy_spacing=10.0)
    ...     _ = grid.add_zeros("topographic__elevation", at="node")
    ...     return grid
    >>> mined = flat_grid()
    >>> panel = (abs(mined.x_of_node - 145) < 50) & (abs(mined.y_of_node - 145) < 40)
    >>> sub = FiniteCellSubsidence(mined, cell_height=5.0)
    >>> sub.add_void(np.where(panel, 2.0, 0.0), -60.0)
    >>> sub.run_one_step(1.0)
    >>> rng = np.random.default_rng(0)
    >>> observed = mined.at_node["topographic__subsidence"] + rng.normal(0, 0.002, 900)
    >>> found = infer_voids(flat_grid(), observed, -60.0, cell_height=5.0, noise=0.002)
    >>> found.smoothing_rule
    'discrepancy'
    >>> bool(abs(found.volume / (2.0 * panel.sum() * 100.0) - 1.0) < 0.05)
    True
    """
    if not isinstance(grid, RasterModelGrid):
        raise TypeError(
            f"grid must be a landlab RasterModelGrid, got {type(grid).__name__}"
        )
    if "topographic__elevation" not in grid.at_node:
        raise ValueError("grid has no topographic__elevation at node")
    q = positive_number(subsidence_factor, "subsidence_factor")
    if not q <= 1.0:
        raise ValueError(f"subsidence_factor must be in (0, 1], got {q}")
    if smoothing is not None:
        smoothing = positive_number(smoothing, "smoothing")
    if noise is not None:
        noise = positive_number(noise, "noise")
    progress = check_progress(progress)
    z = np.asarray(grid.at_node["topographic__elevation"], dtype=float)
    surface = z.reshape(grid.shape)
    if medium is None and tan_beta is None and cell_height is None:
        cell_height = 1.0
    spec = MediumSpec.of(
        medium, cell_height=cell_height, surface_rule=surface_rule,
        propagation_angle=propagation_angle,
        propagation_direction=propagation_direction,
        tan_beta=tan_beta, slope_slip_coefficient=slope_slip_coefficient,
        horizontal_coefficient=horizontal_coefficient,
    )  # fmt: skip
    horizontal_coefficient = spec.horizontal_coefficient
    slope_slip_coefficient = spec.slope_slip_coefficient
    medium = spec.over(surface, grid.dx)
    if line_of_sight is not None and horizontal_coefficient is None:
        raise ValueError(
            "line_of_sight: give horizontal_coefficient too (the medium's "
            "horizontal displacement U = b r grad(W) is part of what the "
            "satellite sees)"
        )
    if line_of_sight is not None and slope_slip_coefficient is not None:
        raise ValueError(
            "line_of_sight does not take the slip of sloping ground "
            "(slope_slip_coefficient)"
        )
    looks, observations = _tracks(line_of_sight, observed)
    roof = _roof(grid, roof_elevation, z)
    sample = _Stacked([_Sampler(grid, o) for o in observations], grid.number_of_nodes)
    d = sample.values
    n = grid.number_of_nodes
    model = _Model(surface, medium, roof, q, looks, sample)
    operator = _operator(model)

    rough, rough_grad = _roughness(grid.shape)

    def solve(mu, start, bar):
        iterations = 0

        def counted(_):
            nonlocal iterations
            iterations += 1
            bar.set_postfix_str(f"mu {mu:.3g}, iteration {iterations}")

        def objective(t):
            misfit, back = operator.misfit(t)
            value = misfit + mu * rough(t)
            grad = 2.0 * back + mu * rough_grad(t)
            return value, grad

        # L-BFGS-B's BLAS calls are on vectors of one value per node: a pool
        # of BLAS threads only spins against the engine's own
        with threadpool_limits(limits=1, user_api="blas"):
            return minimize(
                objective, start, jac=True, method="L-BFGS-B",
                bounds=Bounds(np.zeros(n), np.inf), callback=counted,
                options={"maxiter": 2000, "ftol": 1e-12, "gtol": 1e-10},
            )  # fmt: skip

    start = np.zeros(n)
    if smoothing is not None:
        rule = "given"
        with stage(progress, "inversion", 1, "solve") as bar:
            result = solve(smoothing, start, bar)
            bar.update()
        mu = smoothing
    elif noise is not None:
        rule = "discrepancy"
        with stage(progress, "discrepancy search", _SEARCH_SOLVES, "solve") as bar:
            mu, result = _discrepancy(solve, start, operator, d, noise, bar)
    else:
        rule = "l-curve"
        with stage(progress, "L-curve", _L_CURVE_POINTS, "solve") as bar:
            mu, result = _l_curve(solve, start, operator, d, rough, bar)
    t = np.maximum(result.x, 0.0)
    modelled = operator(t)
    residuals = d - modelled
    chi = None if noise is None else float(residuals @ residuals) / (noise**2 * d.size)
    rms = float(math.sqrt(np.mean(residuals**2)))
    sigma = noise if noise is not None else rms
    free = np.flatnonzero(t > 0.0)
    area = float(grid.dx * grid.dy)
    posterior = None
    if free.size > 0 and sigma > 0.0:
        spectrum = None
        if looks is None:
            radius = medium.influence_radius(Voids(free, roof[free], t[free]), surface)
            variance = float(np.mean(radius**2)) / (2.0 * math.pi * grid.dx**2)
            spectrum = _Spectrum(grid.shape, q, variance, d.size / n, float(mu))
        posterior = _Posterior(operator, free, float(mu), sigma, grid.shape,
                               spectrum)  # fmt: skip
    found = VoidInversion(
        thickness=t,
        modelled=modelled,
        residuals=residuals,
        rms=rms,
        smoothing=float(mu),
        smoothing_rule=rule,
        chi_square=chi,
        # the cell's area as volume_in takes it, so that the two agree to
        # the last digit
        volume=float(t.sum()) * area,
        converged=bool(result.success),
        noise_level=float(sigma),
        _posterior=posterior,
        _cell_area=area,
    )
    if posterior is None:
        return found
    # the conjugate gradients stop at a tolerance: their count is not known
    with stage(progress, "standard error", None, "iteration") as bar:
        posterior.counted = bar
        try:
            _, error = found.volume_in(np.ones(n, dtype=bool))
        finally:
            posterior.counted = None
    return dataclasses.replace(found, volume_standard_error=error)


@dataclass(frozen=True)
class DepthScan:
    """What :func:`scan_roof_depth` found, one entry per roof tried.

    Attributes
    ----------
    roofs : ndarray of float
        The roof elevations tried, as given.
    chi_square : ndarray of float
        The misfit per observation over the noise variance of the best
        non-negative void at each roof, the smoothing chosen by the
        discrepancy principle: 1 where a void fits the data to their noise.
    volume : ndarray of float
        The inferred void's volume at each roof.
    consistent : ndarray of bool
        Whether a void at that roof explains the data to their noise
        (``chi_square <= 1 + 3 sqrt(2 / m)``, ``m`` observations).
    deepest_consistent : float or None
        The deepest roof tried that explains the data; the roof lies no
        deeper. None if no roof does.
    inversions : tuple of VoidInversion
        Each roof's inversion.
    """

    roofs: np.ndarray
    chi_square: np.ndarray
    volume: np.ndarray
    consistent: np.ndarray
    deepest_consistent: float | None
    inversions: tuple


def scan_roof_depth(
    grid, observed, roofs, *, noise: float, progress: Progress = False, **medium
) -> DepthScan:
    """Which roofs (depths) of the void a subsidence map allows.

    At each roof, :func:`infer_voids` with the smoothing chosen from the
    noise; a roof is consistent with the data where a non-negative void
    there explains them to their noise.

    The physics bounds the depth from one side only. A void deeper than the
    one that caused a trough cannot make it as narrow as measured with any
    thickness that is nowhere negative, so deep roofs are excluded; a
    shallower void with a smoothly tapered thickness makes the same smooth
    trough, so depth and spread trade off and shallower roofs fit as well
    (measured, two panels 70 m down, 5 mm of noise at 1,920 nodes:
    chi-square 1.00 at 40 m, 0.99 at 70 m, 1.04 at 85 m, all consistent,
    and 1.63 at 100 m; the volume within 1.5 % at every one). What the scan
    gives is the deepest roof the data allow; a depth itself needs what the
    data do not say, such as a seam's known thickness extracted whole.

    Parameters
    ----------
    grid, observed
        As for :func:`infer_voids`.
    roofs : sequence of float
        The roof elevations to try (each one for every node).
    noise : float
        Standard deviation of the measurement noise.
    progress : bool or callable, optional
        Report the scan (``"depth scan"``, one inversion a roof) and each
        inversion's stages, as for :func:`infer_voids`.
    **medium
        The medium's keywords of :func:`infer_voids` (``cell_height``,
        ``tan_beta``, ``subsidence_factor``, ...).

    Returns
    -------
    DepthScan

    Examples
    --------
    A panel 20 m down, its trough measured at every node with 2 mm of
    noise, tried at 10, 20 and 40 m: the two shallower roofs explain it,
    the deepest cannot make the trough as narrow:

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> from landlab_subsidence import FiniteCellSubsidence
    >>> def flat_grid():
    ...     grid = RasterModelGrid((14, 14), xy_spacing=10.0)
    ...     _ = grid.add_zeros("topographic__elevation", at="node")
    ...     return grid
    >>> mined = flat_grid()
    >>> panel = (abs(mined.x_of_node - 65) < 30) & (abs(mined.y_of_node - 65) < 20)
    >>> sub = FiniteCellSubsidence(mined, cell_height=5.0)
    >>> sub.add_void(np.where(panel, 2.0, 0.0), -20.0)
    >>> sub.run_one_step(1.0)
    >>> rng = np.random.default_rng(0)
    >>> w = mined.at_node["topographic__subsidence"] + rng.normal(0, 0.002, 196)
    >>> scan = scan_roof_depth(flat_grid(), w, [-10.0, -20.0, -40.0], noise=0.002,
    ...                        cell_height=5.0)
    >>> scan.consistent.tolist(), scan.deepest_consistent
    ([True, True, False], -20.0)
    >>> bool(scan.chi_square[2] > 10.0)
    True
    """
    roofs = np.asarray(roofs, dtype=float).reshape(-1)
    if roofs.size == 0:
        raise ValueError("roofs: give at least one roof elevation")
    if not np.all(np.isfinite(roofs)):
        raise ValueError("roofs has non-finite values")
    for key in ("smoothing", "noise"):
        if key in medium:
            raise ValueError(f"{key}: scan_roof_depth chooses it at each roof")
    noise = positive_number(noise, "noise")
    progress = check_progress(progress)
    found = []
    with stage(progress, "depth scan", roofs.size, "roof") as bar:
        for r in roofs:
            bar.set_postfix_str(f"roof {r:g}")
            found.append(
                infer_voids(
                    grid, observed, float(r), noise=noise, progress=progress, **medium
                )
            )
            bar.update()
    found = tuple(found)
    chi = np.array([f.chi_square for f in found])
    m = found[0].residuals.size
    consistent = chi <= 1.0 + 3.0 * math.sqrt(2.0 / m)
    deepest = float(roofs[consistent].min()) if consistent.any() else None
    return DepthScan(
        roofs=roofs,
        chi_square=chi,
        volume=np.array([f.volume for f in found]),
        consistent=consistent,
        deepest_consistent=deepest,
        inversions=found,
    )


def _tracks(line_of_sight, observed):
    """The look vectors (None for vertical) and the observations, one a track.

    One ``(incidence, heading)`` and one ``observed``, or a sequence of each,
    of one length (an ascending and a descending track).
    """
    if line_of_sight is None:
        return None, [observed]
    several = (
        isinstance(line_of_sight, (list, tuple))
        and len(line_of_sight) > 0
        and all(isinstance(v, (list, tuple)) for v in line_of_sight)
    )
    if not several:
        return [_look_vector(line_of_sight)], [observed]
    if not isinstance(observed, (list, tuple)) or len(observed) != len(line_of_sight):
        raise ValueError(
            f"observed: give one map (or survey) for each of the {len(line_of_sight)} "
            "lines of sight"
        )
    return [_look_vector(v) for v in line_of_sight], list(observed)


def _look_vector(line_of_sight):
    """The unit vector from the ground to a right-looking SAR, (east, north, up)."""
    try:
        incidence, heading = (float(v) for v in line_of_sight)
    except (TypeError, ValueError):
        raise ValueError(
            "line_of_sight must be (incidence, heading) in degrees, got "
            f"{line_of_sight!r}"
        ) from None
    if not (0.0 <= incidence < 90.0 and math.isfinite(heading)):
        raise ValueError(
            f"line_of_sight: the incidence must be in [0, 90) degrees and the "
            f"heading finite, got ({incidence}, {heading})"
        )
    i, h = math.radians(incidence), math.radians(heading)
    return (-math.sin(i) * math.cos(h), math.sin(i) * math.sin(h), math.cos(i))


def _region(region, n, name):
    """A region as a mask at node: a mask (flat or the grid's shape) or node
    ids, each once."""
    values = np.asarray(region)
    if values.dtype == bool:
        if values.size != n or values.ndim > 2:
            raise ValueError(
                f"{name} must be a mask with one value per node ({n}) or node ids, "
                f"got a mask of shape {values.shape}"
            )
        return values.reshape(-1)
    if not np.issubdtype(values.dtype, np.integer) or values.ndim != 1:
        raise ValueError(
            f"{name} must be a mask with one value per node ({n}) or a 1-D array "
            f"of node ids, got dtype {values.dtype} and shape {values.shape}"
        )
    if values.size and (values.min() < 0 or values.max() >= n):
        raise ValueError(f"{name}: node ids must be in [0, {n}), got {values.min()} "
                         f"to {values.max()}")  # fmt: skip
    mask = np.zeros(n, dtype=bool)
    mask[values] = True
    if np.count_nonzero(mask) != values.size:
        raise ValueError(f"{name}: node ids must each be given once")
    return mask


def _roof(grid, roof_elevation, z):
    """The roof at every node: a number, an array at node or a field name."""
    if isinstance(roof_elevation, str):
        if roof_elevation not in grid.at_node:
            raise ValueError(f"roof_elevation: no field {roof_elevation!r} at node")
        roof = np.asarray(grid.at_node[roof_elevation], dtype=float)
    else:
        roof = np.broadcast_to(np.asarray(roof_elevation, dtype=float), z.shape)
        if roof.shape != z.shape:
            raise ValueError(
                f"roof_elevation must be a number or one value per node, got "
                f"shape {np.shape(roof_elevation)}"
            )
    if not np.all(np.isfinite(roof)):
        raise ValueError("roof_elevation has non-finite values")
    if np.any(roof > z):
        node = int(np.argmax(roof - z))
        raise ValueError(
            f"roof_elevation lies above the land surface (first at node {node})"
        )
    return np.array(roof, dtype=float)


class _Sampler:
    """The model read where the data were observed, and its transpose."""

    def __init__(self, grid, observed):
        n = grid.number_of_nodes
        if isinstance(observed, Survey):
            if observed.time is not None:
                # (its times were ignored: -1, 0 and 1e9 alike)
                times = np.unique(observed.time)
                raise ValueError(
                    f"observed: the survey has a time column ({times.size} time(s), "
                    f"{times[0]:g} to {times[-1]:g}); the inversion explains one map "
                    "of the subsidence the void has made in all: give the survey "
                    "without it"
                )
            self._matrix = _bilinear_matrix(grid, observed.x, observed.y)
            self.values = np.asarray(observed.subsidence, dtype=float)
            self._nodes = None
            self._gram = None
        else:
            values = np.asarray(observed, dtype=float).reshape(-1)
            if values.size != n:
                raise ValueError(
                    f"observed must have one value per node ({n}) or be a Survey, "
                    f"got shape {np.shape(observed)}"
                )
            if np.any(np.isinf(values)):
                raise ValueError("observed has infinite values (use NaN for none)")
            self._nodes = np.flatnonzero(np.isfinite(values))
            if self._nodes.size == 0:
                raise ValueError("observed has no values (every one is NaN)")
            self.values = values[self._nodes]
            self._matrix = None
        self._n = n

    def __call__(self, w):
        if self._nodes is not None:
            return w[self._nodes]
        return self._matrix @ w

    def transpose(self, r):
        if self._nodes is not None:
            out = np.zeros(self._n)
            out[self._nodes] = r
            return out
        return self._matrix.T @ r

    def normal(self, w):
        """``transpose(self(w))`` without a vector of one value per point: a
        survey of 200,000 points costs the Hessian's products its nodes only."""
        if self._nodes is not None:
            return self.transpose(self(w))
        return self._normal()[0] @ w

    def misfit(self, w):
        """``|r|**2`` and ``transpose(r)`` of the residual ``r = self(w) -
        values``; for a survey of more points than nodes, from the nodes
        alone (the Gram matrix ``G = S^T S``, about a reference ``w0`` that
        fits the data, so that no term is much larger than ``|r|**2``)."""
        if self._nodes is not None or self.values.size <= self._n:
            r = self(w) - self.values
            return float(r @ r), self.transpose(r)
        gram, w0, g0, c0 = self._normal()
        e = w - w0
        ge = gram @ e
        return float(e @ ge + 2.0 * (e @ g0) + c0), ge + g0

    def _normal(self):
        """``G``, ``w0`` (least squares by conjugate gradients on ``G``), ``G w0
        - S^T d`` and ``|S w0 - d|**2``, made once."""
        if self._gram is None:
            gram = (self._matrix.T @ self._matrix).tocsr()
            b = self._matrix.T @ self.values
            w0, _ = cg(gram, b, rtol=1e-13, atol=0.0, maxiter=10 * self._n)
            r0 = self._matrix @ w0 - self.values
            self._gram = (gram, w0, gram @ w0 - b, float(r0 @ r0))
        return self._gram


class _Stacked:
    """Several tracks' samplers, each reading its own block of node values."""

    def __init__(self, samplers, n):
        self._samplers = samplers
        self._n = n
        self._sizes = [s.values.size for s in samplers]
        self.values = np.concatenate([s.values for s in samplers])

    def __call__(self, v):
        n = self._n
        return np.concatenate(
            [s(v[k * n : (k + 1) * n]) for k, s in enumerate(self._samplers)]
        )

    def transpose(self, r):
        parts = np.split(r, np.cumsum(self._sizes)[:-1])
        return np.concatenate(
            [s.transpose(p) for s, p in zip(self._samplers, parts, strict=True)]
        )

    def normal(self, v):
        """``transpose(self(v))``, each track's in its own block."""
        n = self._n
        return np.concatenate(
            [s.normal(v[k * n : (k + 1) * n]) for k, s in enumerate(self._samplers)]
        )

    def misfit(self, v):
        """``|r|**2`` and ``transpose(r)`` of ``r = self(v) - values``."""
        n = self._n
        parts = [s.misfit(v[k * n : (k + 1) * n]) for k, s in enumerate(self._samplers)]
        return sum(p[0] for p in parts), np.concatenate([p[1] for p in parts])


class _Model:
    """The forward model on the grid and its transpose, matrix-free.

    ``forward(t)`` is the subsidence (or each track's line-of-sight
    displacement, stacked) at every node of a void of thickness ``t`` at
    every node; ``sample`` reads it where the data were observed, so that
    ``A t = sample(forward(t))``; ``adjoint(r)`` is ``A^T r``, its climb
    planned once.
    """

    def __init__(self, surface, medium, roof, q, looks, sample):
        self.surface, self.medium, self.roof = surface, medium, roof
        self.q, self.looks, self.sample = q, looks, sample
        self.nodes = np.arange(surface.size)
        self._transpose = Adjoint(surface, roof.reshape(surface.shape), medium)

    def forward(self, t):
        surface, q = self.surface, self.q
        moved = propagate_at(surface, Voids(self.nodes, self.roof, t), self.medium)
        if self.looks is None:
            return q * moved.subsidence.reshape(-1)
        seen = [
            east * moved.displacement_x + north * moved.displacement_y
            - up * moved.subsidence
            for east, north, up in self.looks
        ]  # fmt: skip
        return q * np.concatenate([v.reshape(-1) for v in seen])

    def adjoint(self, r):
        return self.adjoint_at_nodes(self.sample.transpose(r))

    def adjoint_at_nodes(self, values):
        """The adjoint of :meth:`forward` of values at every node (each track's)."""
        surface, transpose, q, looks = self.surface, self._transpose, self.q, self.looks
        fields = values.reshape(-1, *surface.shape)
        if looks is None:
            return q * transpose.subsidence(fields[0]).reshape(-1)
        # the tracks' weights summed first: both adjoints are linear
        east, north, up = (
            sum(v[k] * f for v, f in zip(looks, fields, strict=True)) for k in range(3)
        )
        moved = transpose.displacement(east, north)
        down = transpose.subsidence(up)
        return q * (moved - down).reshape(-1)


class _MatrixFree:
    """``A t`` and ``A^T r`` by a run of the engine and one of its transpose."""

    def __init__(self, model):
        self.model = model
        self.rows = model.sample.values.size

    def __call__(self, t):
        return self.model.sample(self.model.forward(t))

    def transpose(self, r):
        return self.model.adjoint(r)

    def misfit(self, t):
        """``|A t - d|**2`` and ``A^T (A t - d)``; for a survey of more points
        than nodes from the nodes alone (the sampler's Gram matrix)."""
        misfit, back = self.model.sample.misfit(self.model.forward(t))
        return misfit, self.model.adjoint_at_nodes(back)

    def free(self, free):
        """The operator on the free nodes ``F``: ``v -> A_F^T A_F v``."""
        model, n = self.model, self.model.nodes.size

        def normal(v):
            t = np.zeros(n)
            t[free] = v
            return model.adjoint_at_nodes(model.sample.normal(model.forward(t)))[free]

        return normal


class _Formed:
    """``A`` itself, formed row by row (one run of the transpose for each
    observation) where the observations are few: each product after is a
    sparse matrix's, not a run of the engine and one of its transpose.

    A row is the sensitivity of one observation to a void at every node,
    exactly nought beyond the lattice's reach from it: only the rest is
    kept, which leaves the products as they were.
    """

    def __init__(self, model, most):
        from scipy.sparse import csr_matrix

        m, n = model.sample.values.size, model.nodes.size
        columns, values, ends = [], [], [0]
        unit = np.zeros(m)
        for k in range(m):
            unit[k] = 1.0
            row = model.adjoint(unit)
            unit[k] = 0.0
            nonzero = np.flatnonzero(row)
            columns.append(nonzero)
            values.append(row[nonzero])
            ends.append(ends[-1] + nonzero.size)
            if ends[-1] > most:
                raise _TooMany
        self.matrix = csr_matrix(
            (np.concatenate(values), np.concatenate(columns), np.array(ends)),
            shape=(m, n),
        )
        self.rows = m
        self._values = model.sample.values

    def __call__(self, t):
        return self.matrix @ t

    def transpose(self, r):
        return self.matrix.T @ r

    def misfit(self, t):
        """``|A t - d|**2`` and ``A^T (A t - d)``."""
        r = self.matrix @ t - self._values
        return float(r @ r), self.matrix.T @ r

    def free(self, free):
        """The operator on the free nodes ``F``: ``v -> A_F^T A_F v``."""
        on_free = self.matrix[:, free]
        on_free_t = on_free.T.tocsr()
        return lambda v: on_free_t @ (on_free @ v)


class _TooMany(Exception):
    """The formed ``A`` would hold more values than it may."""


#: ``A`` is formed (:class:`_Formed`) for at most this many observations,
#: and this many values: each row costs a run of the transpose, as one
#: iteration of the solver does, and the discrepancy principle's search
#: takes thousands of them
_FORMED_ROWS = 1000
_FORMED_VALUES = 2**25


def _operator(model):
    """``A``, formed where the observations are few (and a quarter of the
    nodes at most: a map of a small grid is solved in fewer iterations than
    it has rows), else matrix-free."""
    m = model.sample.values.size
    if m <= _FORMED_ROWS and 4 * m <= model.nodes.size:
        try:
            return _Formed(model, _FORMED_VALUES)
        except _TooMany:
            pass
    return _MatrixFree(model)


class _Posterior:
    """``sigma**2 H_F^-1``, ``H = A^T A + mu D^T D`` on the free nodes ``F``,
    applied to a vector by conjugate gradients (a product with ``A`` and one
    with its transpose an iteration).

    Where the observations are fewer than the free nodes the gradients are
    preconditioned by the smoothing's own part, ``mu D_F^T D_F`` (a sparse
    factorisation): ``H_F`` is that plus ``A_F^T A_F`` of rank ``m``, so the
    preconditioned operator is the identity but for ``m`` directions, and
    the solve takes about ``m`` iterations instead of thousands.
    """

    def __init__(self, operator, free, smoothing, sigma, shape, spectrum=None):
        self.spectrum = spectrum
        self.normal = operator.free(free)
        self.m = operator.rows
        self.free, self.mu = free, smoothing
        self.sigma, self.shape = sigma, shape
        # a progress stage that counts the iterations, while one is reported
        self.counted = None
        self._roughness = _roughness_matrix(tuple(shape))[free][:, free].tocsc()
        self._factor = None

    def hessian(self, v):
        """``H_F v`` for ``v`` on the free nodes."""
        return self.normal(np.ravel(v)) + self.mu * (self._roughness @ np.ravel(v))

    def _preconditioner(self):
        """``(mu D_F^T D_F)^-1`` by its sparse factorisation, or, where the
        observations are as many as the free nodes, the medium's spectrum's
        (:class:`_Spectrum`), or None."""
        if self.m >= self.free.size:
            spectrum = self.spectrum
            if spectrum is None:
                return None
            size = self.free.size
            return LinearOperator((size, size), matvec=spectrum.solver(self.free),
                                  dtype=float)  # fmt: skip
        if self._factor is None:
            from scipy.sparse import identity
            from scipy.sparse.linalg import splu

            rough = self._roughness
            if self.free.size == int(np.prod(self.shape)):
                # every node free: D^T D holds the constants in its null space,
                # which a weight on one node takes out (A^T A holds it in H)
                pin = identity(rough.shape[0], format="csc")[:, :1]
                rough = rough + pin @ pin.T
            self._factor = splu((self.mu * rough).tocsc())
        size = self.free.size
        return LinearOperator((size, size), matvec=self._factor.solve, dtype=float)

    def variance(self, c, rtol, maxiter):
        """``sigma**2 c_F^T H_F^-1 c_F``, None where no node of ``c`` is free,
        and whether the solve met ``rtol``."""
        c = c[self.free]
        if not np.any(c):
            return None, True
        size = c.size
        operator = LinearOperator((size, size), matvec=self.hessian, dtype=float)
        bar = self.counted
        callback = None if bar is None else (lambda _: bar.update())
        with threadpool_limits(limits=1, user_api="blas"):
            x, info = cg(operator, c, rtol=rtol, atol=0.0, maxiter=maxiter,
                         callback=callback, M=self._preconditioner())  # fmt: skip
        return self.sigma**2 * float(c @ x), info == 0


class _Spectrum:
    """``H`` on flat-ish ground in closed form, inverted by cosine transforms.

    Over flat ground the medium is a convolution, close to a Gaussian of
    the variance ``r**2 / (2 pi)`` per axis (Knothe's ``r``,
    :meth:`~landlab_subsidence.engine.Medium.influence_radius`), and
    ``D^T D`` (at the grid's edges reflecting) is diagonal in the cosine
    transform's basis. With a share ``rho`` of the nodes observed, ``H =
    A^T A + mu D^T D`` is close to ``q**2 rho G^2 + mu D^T D``, whose
    inverse, on the free nodes, is the conjugate gradients' preconditioner.
    """

    def __init__(self, shape, q, variance, rho, mu):
        rows, cols = shape
        wy = np.pi * np.arange(rows) / rows
        wx = np.pi * np.arange(cols) / cols
        blur = np.exp(-variance * (wy[:, None] ** 2 + wx[None, :] ** 2))
        rough = (2.0 - 2.0 * np.cos(wy))[:, None] + (2.0 - 2.0 * np.cos(wx))[None, :]
        self.shape = shape
        self.symbol = q**2 * rho * blur + mu * rough

    def solver(self, free):
        from scipy.fft import dctn
        from scipy.fft import idctn

        shape, symbol, n = self.shape, self.symbol, int(np.prod(self.shape))

        def solve(v):
            full = np.zeros(n)
            full[free] = np.ravel(v)
            spectrum = dctn(full.reshape(shape), type=2, norm="ortho")
            return idctn(spectrum / symbol, type=2, norm="ortho").reshape(-1)[free]

        return solve


@functools.lru_cache(maxsize=4)
def _roughness_matrix(shape):
    """``D^T D``, the differences between neighbouring nodes and back, as a
    sparse matrix (a tuple ``shape``)."""
    from scipy.sparse import diags
    from scipy.sparse import kron

    def path(k):
        # the differences along a line of k nodes, and back
        inner = np.full(k, 2.0)
        inner[[0, -1]] = 1.0
        if k == 1:
            inner[:] = 0.0
        return diags([-np.ones(k - 1), inner, -np.ones(k - 1)], [-1, 0, 1])

    rows, cols = shape
    eye_r, eye_c = diags(np.ones(rows)), diags(np.ones(cols))
    return (kron(path(rows), eye_c) + kron(eye_r, path(cols))).tocsr()


def _bilinear_matrix(grid, x, y):
    """The sparse matrix reading node values bilinearly at points (x, y)."""
    from scipy.sparse import csr_matrix

    rows, cols = grid.shape
    x0, y0 = float(grid.x_of_node[0]), float(grid.y_of_node[0])
    fx = (np.asarray(x, dtype=float) - x0) / grid.dx
    fy = (np.asarray(y, dtype=float) - y0) / grid.dy
    if np.any((fx < 0) | (fx > cols - 1) | (fy < 0) | (fy > rows - 1)):
        raise ValueError("observed: survey points lie outside the grid")
    j = np.minimum(np.floor(fx).astype(int), cols - 2)
    i = np.minimum(np.floor(fy).astype(int), rows - 2)
    ax, ay = fx - j, fy - i
    point = np.arange(fx.size)
    data = np.concatenate([(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay])
    node = np.concatenate(
        [i * cols + j, i * cols + j + 1, (i + 1) * cols + j, (i + 1) * cols + j + 1]
    )
    return csr_matrix((data, (np.tile(point, 4), node)), shape=(fx.size, rows * cols))


def _roughness(shape):
    """``|D t|**2`` (differences between neighbouring nodes) and its gradient."""
    normal = _roughness_matrix(tuple(shape))

    def rough(t):
        t = t.reshape(shape)
        return float(np.sum(np.diff(t, axis=0) ** 2) + np.sum(np.diff(t, axis=1) ** 2))

    def grad(t):
        return 2.0 * (normal @ t)

    return rough, grad


#: The most solves of the discrepancy principle's search on ``log(mu)``.
_SEARCH_SOLVES = 20
#: The smoothings the L-curve tries, 1e-6 to 1e2.
_L_CURVE_POINTS = 17


def _discrepancy(solve, start, operator, d, noise, bar):
    """The smoothing whose misfit is what the noise explains, by a search on
    ``log(mu)``: the misfit grows with ``mu``.

    Until the target is bracketed, a step along ``log`` misfit against
    ``log(mu)`` from the last trial, with the slope of the last two trials
    or, after one, a slope of 1 (the misfit's part of each singular value
    grows as ``mu**2`` at most, and over the trough's smoothing about as
    ``mu``), halving the bracket instead where that leaves it; once
    bracketed, regula falsi, the log misfit nearly straight there (the
    Illinois rule: an end kept twice has its value halved, so that neither
    end sticks). Three or four solves instead of ten; and no solve at a
    smoothing far below the one sought, each of which is the slowest. Each
    solve starts from the solution of the largest smoothing tried whose
    misfit is below the target (the nearest less smooth one, from which
    the solver climbs least), at first from nought.
    """
    target = noise**2 * d.size

    def misfit(result):
        r = operator(np.maximum(result.x, 0.0)) - d
        return float(r @ r)

    lo, hi = -8.0, 4.0
    best = None
    # log of misfit over target at the bracket's ends where tried, the end
    # the last regula falsi step moved, and the trials so far
    f_lo = f_hi = None
    moved = None
    trials = []
    for _ in range(_SEARCH_SOLVES):
        secant = f_lo is not None and f_hi is not None
        if secant:
            mid = lo - f_lo * (hi - lo) / (f_hi - f_lo)
        else:
            mid = _step(trials, lo, hi)
        result = solve(10.0**mid, start, bar)
        bar.update()
        got = misfit(result)
        f = math.log(max(got, 1e-300) / target)
        trials.append((mid, f))
        if got > target:
            hi, f_hi = mid, f
            if secant and moved == "hi":
                f_lo *= 0.5
        else:
            lo, best, start, f_lo = mid, result, result.x, f
            if secant and moved == "lo":
                f_hi *= 0.5
        moved = ("hi" if got > target else "lo") if secant else None
        if abs(got / target - 1.0) < 0.01:
            # within 1 %: the noise's own chi-square scatters by sqrt(2 / m)
            return 10.0**mid, result
        if best is None and hi - lo < 0.25:
            # no smoothing down to a factor of 1.8 above the least fits the
            # data to their noise: a roof no void there explains, and more
            # solves at vanishing smoothing (each the slowest) change nothing
            break
    if best is None:
        # even the least smoothing leaves more than the noise: take it
        return 10.0**mid, result
    return 10.0**lo, best


def _step(trials, lo, hi):
    """The next ``log10(mu)`` to try before the target is bracketed: along
    the slope of the last two trials' log misfit (1 per unit of ``ln(mu)``
    after one), or halving the bracket ``(lo, hi)`` where that leaves it."""
    middle = 0.5 * (lo + hi)
    if not trials:
        return middle
    x, f = trials[-1]
    slope = math.log(10.0)
    if len(trials) > 1 and trials[-2][0] != x:
        slope = (f - trials[-2][1]) / (x - trials[-2][0])
    if not slope > 0.0:
        return middle
    step = x - f / slope
    margin = 0.05 * (hi - lo)
    return step if lo + margin < step < hi - margin else middle


def _l_curve(solve, start, operator, d, rough, bar):
    """The smoothing at the corner of the L-curve: the largest curvature of
    ``(log misfit, log roughness)`` over ``mu`` from 1e-6 to 1e2."""
    mus = 10.0 ** np.linspace(-6.0, 2.0, _L_CURVE_POINTS)
    points, results = [], []
    for mu in mus[::-1]:
        result = solve(mu, start, bar)
        bar.update()
        start = result.x
        t = np.maximum(result.x, 0.0)
        r = operator(t) - d
        points.append(
            (math.log(max(float(r @ r), 1e-300)), math.log(max(rough(t), 1e-300)))
        )
        results.append(result)
    points, results = np.array(points[::-1]), results[::-1]
    x, y = points[:, 0], points[:, 1]
    dx, dy = np.gradient(x), np.gradient(y)
    ddx, ddy = np.gradient(dx), np.gradient(dy)
    curvature = (dx * ddy - dy * ddx) / np.maximum((dx**2 + dy**2) ** 1.5, 1e-300)
    k = int(np.argmax(np.abs(curvature[1:-1]))) + 1
    return float(mus[k]), results[k]
