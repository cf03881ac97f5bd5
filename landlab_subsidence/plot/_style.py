"""The look the plots share: their Axes, labels with units, plain map coordinates.

Private helpers of the :mod:`landlab_subsidence.plot` modules.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from matplotlib.axes import Axes


def _axes(ax):
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 5))
    elif not isinstance(ax, Axes):
        raise TypeError(f"ax must be a matplotlib Axes, got {type(ax).__name__}")
    return ax


def _units(grid, value, default):
    if isinstance(value, str) and value in grid.at_node:
        units = grid.at_node.units.get(value)
        if units not in (None, "?", "-"):
            return str(units)
    return default


def _label(name):
    """A field name as a short label: ``topographic__subsidence`` -> subsidence."""
    return name.split("__")[-1].replace("_", " ")


def _map_labels(ax, grid):
    units = _length_units(grid)
    ax.set_xlabel(f"x ({units})")
    ax.set_ylabel(f"y ({units})")
    # projected coordinates in full (no "1e6" offset above the axis)
    ax.ticklabel_format(axis="both", style="plain", useOffset=False)


def _length_units(grid):
    units = str(grid.axis_units[1])
    return "m" if units == "-" else units
