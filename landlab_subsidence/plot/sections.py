"""Sections: the displacement vectors of the medium in a vertical section.

:func:`section_plot` draws a section as
:mod:`landlab_subsidence.datasets.section` gives it, like the paper's Fig. 14.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from matplotlib.axes import Axes

from landlab_subsidence.plot._style import _axes
from landlab_subsidence.plot._style import _fit_x_ticks

__all__ = [
    "section_plot",
]


def section_plot(
    section: xr.Dataset,
    ax: Axes | None = None,
    step: int | tuple[int, int] | None = None,
    scale: float | None = None,
    min_fraction: float = 1.0e-3,
) -> Axes:
    """Displacement vectors of the medium in a vertical section (paper Fig. 14).

    Parameters
    ----------
    section : xarray.Dataset
        As :func:`landlab_subsidence.datasets.section.vertical_section`,
        :func:`~landlab_subsidence.datasets.section.line_section` or
        :meth:`FiniteCellSubsidence.section` return it.
    ax : matplotlib Axes, optional
    step : int or (int, int), optional
        Draw every ``step``-th plate and, within each, every ``step``-th
        cell (a pair gives the two separately); by default about 20 plates
        and 40 cells across.
    scale : float, optional
        Displacement per unit of section length of the arrows; by default the
        longest arrow spans 0.9 of the height between the plates drawn.
    min_fraction : float, optional
        Cells whose displacement is smaller than this fraction of the largest
        are not drawn (the binomial tails reach far with tiny values).

    Returns
    -------
    matplotlib Axes
        An arrow (its ``Quiver`` in ``ax.collections``) at every cell drawn,
        pointing the way the medium moves (down and towards the void),
        coloured by the downward displacement; the land surface as a line.
        Arrows point in the data's directions, true on the screen only if the
        Axes' aspect is equal.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> import numpy as np
    >>> from landlab_subsidence.datasets.section import vertical_section
    >>> void = np.zeros((5, 9))
    >>> void[:, 4] = 1.0
    >>> ds = vertical_section(np.zeros((5, 9)), void, -4.0, 1.0, row=2)
    >>> ax = section_plot(ds, step=1)
    >>> [c.N for c in ax.collections if hasattr(c, "N")]  # 1 + 2 + 3 + 4 + 5 cells
    [15]
    >>> plt.close("all")
    """
    if not isinstance(section, xr.Dataset):
        raise TypeError(
            f"section must be an xarray Dataset, got {type(section).__name__}"
        )
    needed = ("vertical_displacement", "horizontal_displacement")
    missing = [name for name in needed if name not in section]
    if missing:
        raise ValueError(f"section lacks the variable(s) {missing}")
    dims = section["vertical_displacement"].dims
    if len(dims) != 2 or dims[0] != "z":
        raise ValueError(f"section variables must have dims ('z', h), got {dims}")
    if not 0.0 <= min_fraction < 1.0:
        raise ValueError(f"min_fraction must be in [0, 1), got {min_fraction}")
    h_dim = dims[1]
    w = section["vertical_displacement"].values
    u = section["horizontal_displacement"].values
    h = section[h_dim].values
    z = section["z"].values
    finite = np.isfinite(w)
    if step is None:
        plate_step = max(1, math.ceil(z.size / 20))
        cell_step = max(1, math.ceil(finite.sum(axis=1).max(initial=0) / 40))
    else:
        plate_step, cell_step = np.broadcast_to(np.asarray(step, dtype=object), 2)
    for value in (plate_step, cell_step):
        if isinstance(value, bool) or not isinstance(value, int | np.integer):
            raise ValueError(f"step must be a positive integer or a pair, got {step!r}")
        if value < 1:
            raise ValueError(f"step must be a positive integer or a pair, got {step!r}")

    magnitude = np.where(finite, np.hypot(np.nan_to_num(u), np.nan_to_num(w)), 0.0)
    shown = finite & (magnitude >= min_fraction * magnitude.max(initial=0.0))
    shown &= magnitude > 0.0
    rows, cols = [], []
    for i in range(0, z.size, plate_step):
        cells = np.flatnonzero(finite[i])[::cell_step]
        cells = cells[shown[i, cells]]
        rows.append(np.full(cells.size, i))
        cols.append(cells)
    rows = np.concatenate(rows)
    cols = np.concatenate(cols)
    du, dw = u[rows, cols], w[rows, cols]

    ax = _axes(ax)
    plate_height = abs(float(z[1] - z[0])) if z.size > 1 else 1.0
    largest = float(np.hypot(du, dw).max(initial=0.0))
    if scale is None and largest > 0.0:
        scale = largest / (0.9 * plate_step * plate_height)
    arrows = ax.quiver(
        h[cols],
        z[rows],
        du,
        -dw,
        dw,
        angles="xy",
        scale_units="xy",
        scale=scale,
        cmap="viridis_r",
        width=0.004,
    )
    units = section["z"].attrs.get("units", "m")
    ax.figure.colorbar(
        arrows, ax=ax, label=f"downward displacement ({units})", shrink=0.8
    )
    if "surface_elevation" in section:
        ax.plot(
            h,
            section["surface_elevation"].values,
            color="saddlebrown",
            label="land surface",
        )
    along = "distance along the line" if h_dim == "distance" else h_dim
    ax.set_xlabel(f"{along} ({units})")
    ax.set_ylabel(f"elevation ({units})")
    ax.ticklabel_format(axis="both", style="plain", useOffset=False)
    _fit_x_ticks(ax)  # projected coordinates run together otherwise
    ax.set_title(_section_title(section.attrs))
    return ax


def _section_title(attrs):
    if "section" in attrs:
        return f"Vertical section along {attrs['section']}"
    if "start" in attrs and "end" in attrs:
        start, end = (tuple(float(v) for v in attrs[k]) for k in ("start", "end"))
        return f"Vertical section from {start} to {end}"
    return "Vertical section"
