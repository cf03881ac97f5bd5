"""Calibration: a fit's observed against modelled subsidence.

:func:`calibration_profiles` draws them along the trough's main sections and
against each other, for a fit of
:func:`~landlab_subsidence.calibrate.fit_medium`.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from landlab import RasterModelGrid
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from landlab_subsidence._checks import finite_at_node
from landlab_subsidence.calibrate import MediumFit
from landlab_subsidence.plot._style import _fit_x_ticks
from landlab_subsidence.plot._style import _length_units

__all__ = [
    "calibration_profiles",
]


def calibration_profiles(
    grid: RasterModelGrid,
    fit: MediumFit,
    band: float | None = None,
    through: tuple[float, float] | None = None,
    axes: Sequence[Axes] | None = None,
) -> Figure:
    """Observed against modelled subsidence along the trough's main sections.

    Three panels: the fitted model's subsidence along the row and along the
    column through the trough's centre (the node nearest the centroid of the
    modelled subsidence; over a panel, the panel's middle), each with the
    observations within ``band`` of that line and the model at each of
    them, and every observation's modelled against its observed value with
    the line of equality. For a time series the sections are at the last
    time observed, with the observations made then.

    Parameters
    ----------
    grid : RasterModelGrid
        The grid the fit was made on.
    fit : MediumFit
        What :func:`~landlab_subsidence.calibrate.fit_medium` returned.
    band : float, optional
        Half-width of the band of observations drawn on a section; three
        node spacings by default.
    through : (float, float), optional
        ``(x, y)`` the sections run through instead (at the nearest node).
    axes : sequence of three matplotlib Axes, optional

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> from landlab_subsidence.calibrate import fit_medium
    >>> grid = RasterModelGrid((30, 30), xy_spacing=10.0)
    >>> _ = grid.add_zeros("topographic__elevation", at="node")
    >>> void = np.where(abs(grid.x_of_node - 145) + abs(grid.y_of_node - 145) < 60,
    ...                 1.0, 0.0)
    >>> observed = np.full(grid.number_of_nodes, np.nan)
    >>> observed[::4] = 0.5 * np.exp(-((grid.x_of_node[::4] - 145) ** 2
    ...                                 + (grid.y_of_node[::4] - 145) ** 2) / 4e3)
    >>> fit = fit_medium(grid, void, -60.0, observed)
    >>> fig = calibration_profiles(grid, fit)
    >>> [(ax.get_xlabel(), ax.get_ylabel()) for ax in fig.axes]
    ... # doctest: +NORMALIZE_WHITESPACE
    [('x (m)', 'subsidence (m)'), ('y (m)', 'subsidence (m)'),
     ('observed subsidence (m)', 'modelled subsidence (m)')]
    >>> plt.close(fig)
    """
    if not isinstance(fit, MediumFit):
        raise TypeError(f"fit must be a MediumFit, got {type(fit).__name__}")
    w = finite_at_node(grid, fit.subsidence, "fit.subsidence")
    band = 3.0 * grid.dx if band is None else float(band)
    if not band > 0.0:
        raise ValueError(f"band must be positive, got {band}")
    if axes is None:
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.5), constrained_layout=True)
    else:
        axes = list(axes)
        if len(axes) != 3:
            raise ValueError(f"axes must hold three Axes, got {len(axes)}")
        fig = axes[0].figure
    units = _length_units(grid)
    if through is None:
        weight = np.clip(w, 0.0, None)
        if not weight.sum() > 0.0:
            weight = np.ones_like(w)
        through = (
            np.average(grid.x_of_node, weights=weight),
            np.average(grid.y_of_node, weights=weight),
        )
    node = int(grid.find_nearest_node(tuple(map(float, through))))
    row, col = divmod(node, grid.shape[1])
    x0, y0 = float(grid.x_of_node[node]), float(grid.y_of_node[node])
    last = None if fit.time is None else float(np.max(fit.time))
    now = np.ones(fit.observed.size, bool) if last is None else fit.time == last
    when = "" if last is None else f", at {last:g} yr"
    sections = (
        (
            "x",
            grid.x_of_node.reshape(grid.shape)[row],
            w.reshape(grid.shape)[row],
            fit.x,
            np.abs(fit.y - y0),
        ),
        (
            "y",
            grid.y_of_node.reshape(grid.shape)[:, col],
            w.reshape(grid.shape)[:, col],
            fit.y,
            np.abs(fit.x - x0),
        ),
    )
    for ax, (along, position, modelled, at, off) in zip(axes, sections, strict=False):
        near = now & (off <= band)
        ax.plot(position, modelled, color="tab:blue", label="modelled on the line")
        ax.plot(
            at[near],
            fit.observed[near],
            "o",
            color="tab:red",
            markersize=4,
            label=f"observed within {band:g} {units}",
        )
        # off the line the trough differs: the model at each point too
        ax.plot(
            at[near],
            fit.modelled[near],
            "x",
            color="tab:blue",
            markersize=4,
            label="modelled there",
        )
        ax.axhline(0.0, color="0.6", linewidth=0.6)
        ax.set_xlabel(f"{along} ({units})")
        ax.set_ylabel(f"subsidence ({units})")
        # projected coordinates in full, their labels apart
        ax.ticklabel_format(axis="x", style="plain", useOffset=False)
        _fit_x_ticks(ax)
        ax.yaxis.set_inverted(True)  # the ground goes down
        ax.legend(fontsize=8)
        ax.set_title(f"Section along {along} through ({x0:g}, {y0:g}){when}")
    ax = axes[2]
    ax.plot(fit.observed, fit.modelled, ".", color="tab:red", markersize=4)
    ends = [
        min(fit.observed.min(), fit.modelled.min(), 0.0),
        max(fit.observed.max(), fit.modelled.max()),
    ]
    ax.plot(ends, ends, color="0.4", linewidth=0.8, label="modelled = observed")
    ax.set_xlabel(f"observed subsidence ({units})")
    ax.set_ylabel(f"modelled subsidence ({units})")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=8)
    ax.set_title(
        f"All {fit.observed.size} observations: rms residual {fit.rms:.3g} {units}"
    )
    return fig
