"""Profiles: the movement along a line, and subsidence against time.

Subsidence, tilt, strain and horizontal displacement along a line
(:func:`profile`) or through the deepest point (:func:`deepest_profile`),
each returning its Figure; subsidence against time at chosen points of a
run (:func:`subsidence_history`), returning its Axes.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from landlab import RasterModelGrid
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from landlab_subsidence._checks import finite_at_node
from landlab_subsidence.analysis.deformation import horizontal_strain
from landlab_subsidence.analysis.deformation import tilt
from landlab_subsidence.datasets.section import sample_line
from landlab_subsidence.plot._style import _axes
from landlab_subsidence.plot._style import _length_units
from landlab_subsidence.plot._style import _units

__all__ = [
    "deepest_profile",
    "profile",
    "subsidence_history",
]


def profile(
    grid: RasterModelGrid,
    start: tuple[float, float],
    end: tuple[float, float],
    subsidence="topographic__subsidence",
    ux="topographic__horizontal_displacement_x",
    uy="topographic__horizontal_displacement_y",
    num: int | None = None,
    axes: Sequence[Axes] | None = None,
) -> Figure:
    """Subsidence, tilt, strain and horizontal displacement along a line.

    Four panels over a shared distance axis: the subsidence (positive down),
    the tilt (a magnitude) and the principal horizontal strain (extension
    positive), in mm/m, the units of the damage table, of
    :mod:`landlab_subsidence.analysis.deformation`, and the component of the
    horizontal displacement along the line (positive from ``start`` to
    ``end``). Each panel says its sign convention in its upper left corner
    (its text, ``ax.texts``), the subsidence's in its label. The indices are
    computed on the whole grid and, like the rest, sampled bilinearly along
    the line.

    Parameters
    ----------
    grid : RasterModelGrid
    start, end : tuple of float
        ``(x, y)`` of the ends of the line, inside the grid.
    subsidence, ux, uy : float, array at node, or field name
        Subsidence and horizontal displacement, in metres.
    num : int, optional
        Number of points; one every half node spacing by default.
    axes : sequence of four matplotlib Axes, optional
        Where to draw; a new Figure by default.

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((5, 11), xy_spacing=10.0)
    >>> w = 0.01 * grid.x_of_node
    >>> fig = profile(grid, (0.0, 20.0), (100.0, 20.0), w, 0.0, 0.0)
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['subsidence,\\npositive down (m)', 'tilt (mm/m)', 'strain (mm/m)',
     'horizontal\\ndisplacement\\nalong the line (m)']
    >>> fig.axes[1].texts[0].get_text()
    'a magnitude: never negative'
    >>> plt.close(fig)
    """
    w = finite_at_node(grid, subsidence, "subsidence")
    along, transverse = finite_at_node(grid, ux, "ux"), finite_at_node(grid, uy, "uy")
    fields = {
        "w": w,
        "tilt": tilt(grid, w) * 1e3,
        "strain": horizontal_strain(grid, along, transverse) * 1e3,
    }
    sampled = {}
    for name, values in (*fields.items(), ("ux", along), ("uy", transverse)):
        distance, x, y, sampled[name] = sample_line(
            values.reshape(grid.shape), start, end, num, grid.dx, grid.xy_of_lower_left
        )
    length = distance[-1]
    cos, sin = (end[0] - start[0]) / length, (end[1] - start[1]) / length
    sampled["u"] = sampled["ux"] * cos + sampled["uy"] * sin

    if axes is None:
        fig, axes = plt.subplots(4, 1, sharex=True, figsize=(7, 8))
    else:
        axes = list(axes)
        if len(axes) != 4:
            raise ValueError(f"axes must hold four Axes, got {len(axes)}")
        fig = axes[0].figure
        for ax in axes[1:]:
            ax.sharex(axes[0])
    units = _units(grid, subsidence, "m")
    along_units = _units(grid, ux, "m")
    towards = f"({end[0]:g}, {end[1]:g})"
    # each panel's sign convention, in words in its upper left corner
    # (the first panel's in its label: up there is its zero line)
    panels = (
        ("w", f"subsidence,\npositive down ({units})", "tab:blue", ""),
        (
            "tilt",
            "tilt (mm/m)",
            "tab:orange",
            "a magnitude: never negative",
        ),
        (
            "strain",
            "strain (mm/m)",
            "tab:green",
            "positive stretched, negative squeezed",
        ),
        # the component along the line, not x's or y's
        (
            "u",
            f"horizontal\ndisplacement\nalong the line ({along_units})",
            "tab:purple",
            f"positive towards the line's end {towards}",
        ),
    )
    for ax, (key, label, color, sign) in zip(axes, panels, strict=True):
        ax.plot(distance, sampled[key], color=color)
        ax.axhline(0.0, color="0.6", linewidth=0.6)
        ax.set_ylabel(label)
        if sign:
            # in headroom over the curve, so that it hides none of it
            low, high = ax.get_ylim()
            ax.set_ylim(low, high + 0.3 * (high - low))
            ax.text(
                0.01,
                0.96,
                sign,
                transform=ax.transAxes,
                ha="left",
                va="top",
                fontsize="small",
                color="0.25",
                bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.7},
            )
    axes[0].invert_yaxis()  # subsidence is positive down
    axes[-1].set_xlabel(f"distance along the line ({_length_units(grid)})")
    axes[0].set_title(f"Profile from {tuple(start)} to {tuple(end)}")
    return fig


def deepest_profile(
    grid: RasterModelGrid,
    subsidence="topographic__subsidence",
    ux="topographic__horizontal_displacement_x",
    uy="topographic__horizontal_displacement_y",
    along: str = "x",
    axes: Sequence[Axes] | None = None,
) -> Figure:
    """:func:`profile` across the whole grid through the point that subsided most.

    Parameters
    ----------
    grid : RasterModelGrid
    subsidence, ux, uy : float, array at node, or field name
        As for :func:`profile`.
    along : {"x", "y"}, optional
        The line runs along the row (``"x"``) or the column (``"y"``) of the
        node of largest subsidence.
    axes : sequence of four matplotlib Axes, optional

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((20, 30), xy_spacing=10.0)
    >>> w = np.exp(-((grid.x_of_node - 150) ** 2 + (grid.y_of_node - 80) ** 2) / 2e3)
    >>> fig = deepest_profile(grid, w, 0.0, 0.0)
    >>> fig.axes[0].get_title()
    'Profile along x through the deepest point (150, 80)'
    >>> plt.close("all")
    """
    if along not in ("x", "y"):
        raise ValueError(f"along must be 'x' or 'y', got {along!r}")
    w = finite_at_node(grid, subsidence, "subsidence")
    node = int(np.argmax(w))
    x, y = float(grid.x_of_node[node]), float(grid.y_of_node[node])
    x0, x1 = float(grid.x_of_node.min()), float(grid.x_of_node.max())
    y0, y1 = float(grid.y_of_node.min()), float(grid.y_of_node.max())
    start, end = ((x0, y), (x1, y)) if along == "x" else ((x, y0), (x, y1))
    fig = profile(grid, start, end, w, ux, uy, axes=axes)
    fig.axes[0].set_title(
        f"Profile along {along} through the deepest point ({x:g}, {y:g})"
    )
    return fig


def subsidence_history(
    ds: xr.Dataset,
    points: Sequence[tuple[float, float]] | None = None,
    ax: Axes | None = None,
) -> Axes:
    """Subsidence against time at chosen points, from a run's frames.

    Parameters
    ----------
    ds : xarray.Dataset
        Frames with ``topographic__subsidence`` along ``time``, ``y``, ``x``
        (what :func:`~landlab_subsidence.scenario.run_scenario` returns).
    points : sequence of (x, y), optional
        Where to follow the subsidence (at the nearest node). By default the
        node that subsided most in the end, and the nodes of its row whose
        final subsidence is nearest a half and a tenth of it, where the
        trough's edge and any lag of Knothe's time function show.
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib Axes
        One line per point.

    Examples
    --------
    >>> import xarray as xr
    >>> t = np.arange(5.0)
    >>> w = (1 - np.exp(-0.5 * t))[:, None, None] * np.ones((5, 3, 4))
    >>> ds = xr.Dataset(
    ...     {"topographic__subsidence": (("time", "y", "x"), w)},
    ...     coords={"time": t, "y": [0.0, 10.0, 20.0], "x": [0.0, 10.0, 20.0, 30.0]},
    ... )
    >>> ax = subsidence_history(ds, points=[(10.0, 10.0)])
    >>> ax.get_xlabel(), ax.get_ylabel(), len(ax.get_lines())
    ('time (yr)', 'subsidence (m)', 1)
    >>> plt.close("all")
    """
    if "topographic__subsidence" not in ds:
        raise ValueError("ds has no topographic__subsidence to follow")
    w = ds["topographic__subsidence"]
    if w.dims != ("time", "y", "x"):
        raise ValueError(f"topographic__subsidence must be (time, y, x), got {w.dims}")
    final = w.isel(time=-1).values
    if points is None:
        i, j = np.unravel_index(int(np.argmax(final)), final.shape)
        row = final[i]
        points = [(float(ds.x[j]), float(ds.y[i]))]
        if row[j] > 0.0:
            for share in (0.5, 0.1):
                k = int(np.argmin(np.abs(row - share * row[j])))
                points.append((float(ds.x[k]), float(ds.y[i])))
    ax = _axes(ax)
    units = w.attrs.get("units", "m")
    for x, y in points:
        here = w.sel(x=x, y=y, method="nearest")
        ax.plot(
            ds["time"].values,
            here.values,
            marker=".",
            label=f"({float(here.x):g}, {float(here.y):g})",
        )
    ax.set_xlabel(f"time ({ds['time'].attrs.get('units', 'yr')})")
    ax.set_ylabel(f"subsidence ({units})")
    ax.yaxis.set_inverted(True)  # the ground goes down
    ax.legend(title="x, y", fontsize=8)
    ax.set_title("Subsidence against time")
    return ax
