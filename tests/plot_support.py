"""What the tests of the plots share: mined grids, a fit, and the look they hold.

Every public function of a plot module (and of
``landlab_subsidence.scenario.outputs``) is drawn by a recipe of its test
module, and :func:`check_look` holds what it draws to the same look.
"""

import inspect
import pathlib
import re
import typing

import matplotlib
import numpy as np
import xarray as xr
from landlab import RasterModelGrid
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties

from landlab_subsidence import FiniteCellSubsidence


def mined_panel():
    """(grid, component, void): a panel mined under a gently sloping surface."""
    grid = RasterModelGrid((21, 31), xy_spacing=10.0)
    x, y = grid.x_of_node, grid.y_of_node
    grid.add_field("topographic__elevation", 50.0 + 0.05 * x + 0.02 * y, at="node")
    sub = FiniteCellSubsidence(grid, cell_height=2.0, keep_indices=True)
    void = np.where((np.abs(x - 150) <= 40) & (np.abs(y - 100) <= 30), 2.0, 0.0)
    sub.add_void(void, 10.0)
    sub.run_one_step(1.0)
    return grid, sub, void


def far_mined_panel():
    """A mined panel on projected coordinates, where axes are tempted to offset."""
    grid = RasterModelGrid((21, 31), xy_spacing=10.0, xy_of_lower_left=(512e3, 56e5))
    x, y = grid.x_of_node - 512e3, grid.y_of_node - 56e5
    grid.add_field("topographic__elevation", 50.0 + 0.05 * x + 0.02 * y, at="node")
    sub = FiniteCellSubsidence(grid, cell_height=2.0, keep_indices=True)
    void = np.where((np.abs(x - 150) <= 40) & (np.abs(y - 100) <= 30), 2.0, 0.0)
    sub.add_void(void, 10.0)
    sub.run_one_step(1.0)
    return grid, sub, void


def of_type(ax, kind):
    return [c for c in ax.collections if isinstance(c, kind)]


def calibrated(times=None):
    """A fit to a point void's trough, surveyed at every third node."""
    from landlab_subsidence.calibrate import fit_medium

    grid = RasterModelGrid((31, 41), xy_spacing=10.0)
    grid.add_zeros("topographic__elevation", at="node")
    void = np.where((abs(grid.x_of_node - 150) < 60) & (abs(grid.y_of_node - 200) < 40),
                    1.0, 0.0)
    truth = RasterModelGrid(grid.shape, xy_spacing=10.0)
    truth.add_zeros("topographic__elevation", at="node")
    sub = FiniteCellSubsidence(truth, cell_height=5.0, subsidence_factor=0.8)
    sub.add_void(void, -100.0)
    sub.run_one_step(1.0)
    observed = np.full(grid.number_of_nodes, np.nan)
    observed[::3] = truth.at_node["topographic__subsidence"][::3]
    return grid, fit_medium(grid, void, -100.0, observed)


def frames(grid):
    """Three frames of a run over ``grid``, as run_scenario returns them."""
    t = np.array([0.0, 1.0, 2.0])
    w = grid.at_node["topographic__subsidence"].reshape(grid.shape)
    x = grid.x_of_node.reshape(grid.shape)[0]
    y = grid.y_of_node.reshape(grid.shape)[:, 0]
    return xr.Dataset(
        {"topographic__subsidence": (("time", "y", "x"), t[:, None, None] / 2 * w)},
        coords={"time": t, "y": y, "x": x},
    )


def middle_row(grid):
    y = float(grid.y_of_node.reshape(grid.shape)[10, 0])
    return (float(grid.x_of_node.min()), y), (float(grid.x_of_node.max()), y)


# "name (units)", the name in lower case (it may break over lines)
AXIS_LABEL = re.compile(r"[a-z][a-z ,\n-]* \([^()\s]+\)")


def public_functions(module):
    """The public functions ``module`` defines (not those it imports)."""
    return sorted(
        name
        for name, function in inspect.getmembers(module, inspect.isfunction)
        if function.__module__ == module.__name__ and not name.startswith("_")
    )


def drawn(recipe, mined, folder, monkeypatch):
    """The figures a recipe draws: those it returns and those it saves."""
    saved = []
    real_savefig = Figure.savefig

    def keep(fig, *args, **kwargs):
        saved.append(fig)
        return real_savefig(fig, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", keep)
    back = recipe(mined, folder)
    monkeypatch.setattr(Figure, "savefig", real_savefig)
    if isinstance(back, Axes):
        return [back.figure]
    if isinstance(back, Figure):
        return [back]
    written = [back] if isinstance(back, pathlib.Path) else back
    assert len(saved) == len(written) and all(p.stat().st_size for p in written)
    return saved


def font_points(size):
    return FontProperties(size=size).get_size_in_points()


def check_look(fig):
    """Axes named with units, a centred title at the top, the same fonts."""
    fig.canvas.draw()  # ticks, offsets and shared-axis labels as printed
    title_size = font_points(matplotlib.rcParams["axes.titlesize"])
    label_size = font_points(matplotlib.rcParams["axes.labelsize"])
    colorbars = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]
    panels = [ax for ax in fig.axes if ax not in colorbars]
    for ax in colorbars:
        label = ax.yaxis.label if ax.get_ylabel() else ax.xaxis.label
        assert AXIS_LABEL.fullmatch(label.get_text()), label.get_text()
        assert label.get_fontsize() == label_size
    for ax in panels:
        ticks_shown = any(t.label1.get_visible() for t in ax.xaxis.get_major_ticks())
        labels = [ax.yaxis.label] + ([ax.xaxis.label] if ticks_shown else [])
        for label in labels:
            assert AXIS_LABEL.fullmatch(label.get_text()), repr(label.get_text())
            assert label.get_fontsize() == label_size
        # coordinates in full: no offset or scale ("1e6") over an axis
        for axis in (ax.xaxis, ax.yaxis):
            assert axis.get_offset_text().get_text() == ""
        assert ax.get_title(loc="left") == ax.get_title(loc="right") == ""
    top = min(panels, key=lambda ax: -ax.get_position().y1)
    title = top.title
    assert title.get_text()[:1].isupper(), title.get_text()
    assert title.get_fontsize() == title_size
    if fig._suptitle is not None:
        assert fig._suptitle.get_fontsize() == title_size


def check_known(module, recipes, helpers):
    """Every public function of ``module`` has a recipe (or draws nothing)."""
    names = public_functions(module)
    assert set(names) <= set(module.__all__)
    unknown = set(names) - set(recipes) - set(helpers)
    assert not unknown, f"add a recipe to RECIPES (or HELPERS) for {unknown}"
    assert set(recipes) | set(helpers) <= set(names)
    # what draws says so in its type hints; what writes files, returns them
    for name in recipes:
        returns = typing.get_type_hints(getattr(module, name))["return"]
        assert returns in (Axes, Figure, pathlib.Path, list[pathlib.Path]), name


def axes_pixels(ax, margin=3):
    """The picture inside ``ax`` as drawn: RGB floats, its first row the top.

    The figure is drawn first; ``margin`` pixels are left off each side (the
    spines).
    """
    fig = ax.figure
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba())[..., :3] / 255.0
    box = ax.get_window_extent()
    height = rgba.shape[0]
    top, bottom = height - int(np.ceil(box.y1)), height - int(np.floor(box.y0))
    left, right = int(np.ceil(box.x0)), int(np.floor(box.x1))
    return rgba[top + margin : bottom - margin, left + margin : right - margin]


def top_and_bottom(ax, share=0.2, keep=None):
    """The median colour of the top and of the bottom ``share`` of ``ax``'s picture.

    ``keep``, a function of an (n, 3) array of colours, picks the pixels to
    take the median of (all by default).
    """
    pixels = axes_pixels(ax)
    rows = max(1, int(share * pixels.shape[0]))
    colours = []
    for band in (pixels[:rows], pixels[-rows:]):
        band = band.reshape(-1, 3)
        if keep is not None:
            band = band[keep(band)]
        assert band.size, "no pixels to compare"
        colours.append(np.median(band, axis=0))
    return tuple(colours)


def shown_tick_labels(axis):
    """The tick labels ``axis`` draws (those of ticks inside its view), drawn."""
    axis.get_figure(root=True).canvas.draw()
    low, high = sorted(axis.get_view_interval())
    tolerance = 1e-9 * max(abs(low), abs(high), 1.0)
    return [
        label
        for value, label in zip(
            axis.get_majorticklocs(), axis.get_majorticklabels(), strict=True
        )
        if low - tolerance <= value <= high + tolerance and label.get_text()
    ]


def overlapping(texts):
    """The pairs of drawn texts whose bounding boxes overlap."""
    boxes = [text.get_window_extent() for text in texts]
    return [
        (texts[i].get_text(), texts[j].get_text())
        for i in range(len(boxes))
        for j in range(i + 1, len(boxes))
        if boxes[i].overlaps(boxes[j])
    ]
