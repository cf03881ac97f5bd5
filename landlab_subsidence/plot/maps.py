"""Maps: subsidence over hillshade, the shaded land surface, arrows, damage.

The subsidence contoured over the hillshaded land surface
(:func:`subsidence_map`) at round levels (:func:`round_levels`), the shaded
land surface coloured by elevation with the subsidence contoured over it
(:func:`topography_map`), arrows of horizontal surface displacement
(:func:`displacement_quiver`) and damage categories with a legend
(:func:`damage_category_map`). Each draws on the Axes it is given (or on new
ones) and returns them.

Every map is north up: row 0 of a Landlab raster, its south edge, is drawn
at the bottom (``imshow`` with ``origin="lower"`` and the cells' extent, or
Landlab's ``pcolormesh`` at the nodes' coordinates). Every map has a scale
bar and a caption under it that names the CRS of its coordinates (``crs``;
without one, the grid's own), what its background is and its contour
interval. Projected coordinates (six digits or more in metres) are shown in
kilometres, and contour labels are placed inline, none over another.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from landlab import RasterModelGrid
from landlab.plot import imshow_grid
from matplotlib.axes import Axes
from matplotlib.colors import LightSource
from matplotlib.colors import ListedColormap
from matplotlib.patches import Patch

from landlab_subsidence._checks import finite_at_node
from landlab_subsidence.analysis.deformation import CATEGORY_LABELS
from landlab_subsidence.plot._style import _axes
from landlab_subsidence.plot._style import _georeference
from landlab_subsidence.plot._style import _label
from landlab_subsidence.plot._style import _map_labels
from landlab_subsidence.plot._style import _units

__all__ = [
    "CATEGORY_COLORS",
    "damage_category_map",
    "displacement_quiver",
    "round_levels",
    "subsidence_map",
    "topography_map",
]


#: Colours of damage categories 0 to V.
CATEGORY_COLORS = ("#e8f1e4", "#fee08b", "#fdae61", "#f46d43", "#d73027", "#7f0000")


# Arrows per axis that a quiver plot draws by default.
_ARROWS = 25


def subsidence_map(
    grid: RasterModelGrid,
    subsidence="topographic__subsidence",
    topography="topographic__elevation",
    levels: int | Sequence[float] = 8,
    ax: Axes | None = None,
    azimuth: float = 315.0,
    altitude: float = 45.0,
    vertical_exaggeration: float = 1.0,
    cmap: str = "viridis",
    crs=None,
    what: str = "subsidence",
) -> Axes:
    """Contours of subsidence over the hillshaded land surface.

    Parameters
    ----------
    grid : RasterModelGrid
    subsidence : float, array at node, or field name
        Subsidence (positive down).
    topography : float, array at node, or field name
        Land surface to shade.
    levels : int or sequence of float, optional
        About how many contour levels: round numbers (1, 2, 2.5 or 5 times a
        power of ten apart) strictly between zero and the largest subsidence;
        or the levels themselves (increasing).
    ax : matplotlib Axes, optional
        Where to draw; new Axes by default.
    azimuth, altitude : float, optional
        Direction of the light, degrees clockwise from north and above the
        horizon.
    vertical_exaggeration : float, optional
        Exaggeration of the relief in the hillshade.
    cmap : str, optional
        Colormap of the contour lines.
    crs : pyproj.CRS or str, optional
        The CRS of the grid's coordinates, named under the map.
    what : str, optional
        What is contoured, for the colorbar and the caption (another
        quantity drawn the same way: an inferred void's thickness).

    Returns
    -------
    matplotlib Axes
        The hillshade, interpolated bilinearly between the nodes, is its
        image (``ax.images[0]``), north up; its ``ContourSet`` is in
        ``ax.collections``; no contours are drawn where nothing subsides.
        The caption under it names the CRS, the hillshade and the contour
        interval.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((20, 30), xy_spacing=10.0)
    >>> z = grid.add_field("topographic__elevation", 0.1 * grid.x_of_node, at="node")
    >>> w = np.exp(-((grid.x_of_node - 150) ** 2 + (grid.y_of_node - 100) ** 2) / 2e3)
    >>> ax = subsidence_map(grid, w, levels=4)
    >>> [c.levels for c in ax.collections if hasattr(c, "levels")]
    [array([0.2, 0.4, 0.6, 0.8])]
    >>> plt.close("all")
    """
    w = finite_at_node(grid, subsidence, "subsidence").reshape(grid.shape)
    z = finite_at_node(grid, topography, "topography").reshape(grid.shape)
    if isinstance(levels, int | np.integer) and not isinstance(levels, bool):
        if levels < 1:
            raise ValueError(f"levels must be at least 1, got {levels}")
        values = round_levels(float(w.max()), int(levels))
    else:
        values = np.asarray(levels, dtype=float)
        if values.ndim != 1 or values.size == 0 or np.any(np.diff(values) <= 0):
            raise ValueError(
                f"levels must be an int or increasing numbers, got {levels!r}"
            )
    ax = _axes(ax)
    # matplotlib's LightSource takes row 0 as the top (north) of the image;
    # here row 0 is the south edge, hence the negative dy.
    shade = LightSource(azdeg=azimuth, altdeg=altitude).hillshade(
        z, vert_exag=vertical_exaggeration, dx=grid.dx, dy=-grid.dy
    )
    # smooth between the nodes, not a block of grey per cell; row 0 (south)
    # at the bottom
    ax.imshow(
        shade,
        cmap="gray",
        vmin=0.0,
        vmax=1.0,
        origin="lower",
        extent=_extent(grid),
        interpolation="bilinear",
    )
    _map_labels(ax, grid)
    units = _units(grid, subsidence, "m")
    notes = [f"grey: the land surface hillshaded, lit from {_bearing(azimuth)}"]
    if w.max() > 0.0 and values.size:
        x = grid.x_of_node.reshape(grid.shape)
        y = grid.y_of_node.reshape(grid.shape)
        contours = ax.contour(x, y, w, levels=values, cmap=cmap, linewidths=1.2)
        ax.figure.colorbar(contours, ax=ax, label=f"{what} ({units})", shrink=0.8)
        _label_contours(ax, contours, grid, w, "%g")
        notes.append(f"contours: {what} {_interval(values, units)}")
        ax.set_title("Subsidence")
    else:
        ax.set_title("Subsidence (none)")
    _georeference(ax, grid, crs, notes)
    return ax


def topography_map(
    grid: RasterModelGrid,
    topography="topographic__elevation",
    subsidence="topographic__subsidence",
    levels: int = 6,
    ax: Axes | None = None,
    cmap: str = "terrain",
    crs=None,
) -> Axes:
    """The land surface, coloured by elevation and shaded, with subsidence contours.

    So that a trough shows whatever the relief: a metre or two of subsidence
    is lost in the colours of tens of metres of relief, not in its contours.

    Parameters
    ----------
    grid : RasterModelGrid
    topography : float, array at node, or field name
        Land surface (the final one, after subsidence).
    subsidence : float, array at node, or field name
        Subsidence (positive down), contoured in black at round levels.
    levels : int, optional
        About how many contour levels (as :func:`round_levels` gives them).
    ax : matplotlib Axes, optional
    cmap : str, optional
        Colormap of the elevation.
    crs : pyproj.CRS or str, optional
        The CRS of the grid's coordinates, named under the map.

    Returns
    -------
    matplotlib Axes
        Its subsidence ``ContourSet`` (if anything subsided) is in
        ``ax.collections``; the colorbar gives the elevation; the caption
        names the CRS, the shading and the contour interval.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((20, 30), xy_spacing=10.0)
    >>> z = 50.0 + 0.2 * grid.x_of_node
    >>> w = np.exp(-((grid.x_of_node - 150) ** 2 + (grid.y_of_node - 100) ** 2) / 2e3)
    >>> ax = topography_map(grid, z, w, levels=4)
    >>> [c.levels for c in ax.collections if hasattr(c, "levels")]
    [array([0.2, 0.4, 0.6, 0.8])]
    >>> ax.figure.axes[-1].get_ylabel()
    'elevation (m)'
    >>> plt.close("all")
    """
    z = finite_at_node(grid, topography, "topography").reshape(grid.shape)
    w = finite_at_node(grid, subsidence, "subsidence").reshape(grid.shape)
    if isinstance(levels, bool) or not isinstance(levels, int | np.integer):
        raise ValueError(f"levels must be an int, got {levels!r}")
    if levels < 1:
        raise ValueError(f"levels must be at least 1, got {levels}")
    ax = _axes(ax)
    colours = plt.get_cmap(cmap)
    # LightSource takes row 0 as the top (north); here row 0 is the south edge
    rgb = LightSource(azdeg=315.0, altdeg=45.0).shade(
        z, cmap=colours, blend_mode="soft", dx=grid.dx, dy=-grid.dy
    )
    # row 0, the south edge, at the bottom
    ax.imshow(rgb, origin="lower", extent=_extent(grid), interpolation="bilinear")
    mappable = plt.cm.ScalarMappable(
        cmap=colours, norm=plt.Normalize(float(z.min()), float(z.max()))
    )
    ax.figure.colorbar(
        mappable,
        ax=ax,
        label=f"elevation ({_units(grid, topography, 'm')})",
        shrink=0.8,
    )
    _map_labels(ax, grid)
    values = round_levels(float(w.max()), int(levels))
    x = grid.x_of_node.reshape(grid.shape)
    y = grid.y_of_node.reshape(grid.shape)
    notes = [f"colours: elevation, hillshaded, lit from {_bearing(315.0)}"]
    if values.size:
        contours = ax.contour(x, y, w, levels=values, colors="k", linewidths=0.8)
        units = _units(grid, subsidence, "m")
        _label_contours(ax, contours, grid, w, f"%g {units}")
        notes.append(f"black lines: subsidence {_interval(values, units)}")
    ax.set_title("Land surface and subsidence")
    _georeference(ax, grid, crs, notes)
    return ax


def displacement_quiver(
    grid: RasterModelGrid,
    ux="topographic__horizontal_displacement_x",
    uy="topographic__horizontal_displacement_y",
    stride: int | None = None,
    background="topographic__subsidence",
    ax: Axes | None = None,
    scale: float | None = None,
    crs=None,
) -> Axes:
    """Arrows of the horizontal displacement of the land surface.

    Parameters
    ----------
    grid : RasterModelGrid
    ux, uy : float, array at node, or field name
        Horizontal displacement.
    stride : int, optional
        Draw an arrow at every ``stride``-th node along each axis, from the
        first; by default about 25 arrows along the longer axis.
    background : float, array at node, field name, or None
        Shown under the arrows (subsidence by default); None for nothing.
    ax : matplotlib Axes, optional
    scale : float, optional
        Displacement per unit of map length of the arrows; by default the
        longest arrow spans 0.9 of the distance between arrows.
    crs : pyproj.CRS or str, optional
        The CRS of the grid's coordinates, named under the map.

    Returns
    -------
    matplotlib Axes
        Its ``Quiver`` is in ``ax.collections``.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((10, 10))
    >>> ax = displacement_quiver(grid, grid.x_of_node, 0.0, stride=3, background=None)
    >>> [c.N for c in ax.collections if hasattr(c, "N")]
    [16]
    >>> plt.close("all")
    """
    u = finite_at_node(grid, ux, "ux").reshape(grid.shape)
    v = finite_at_node(grid, uy, "uy").reshape(grid.shape)
    if stride is None:
        stride = max(1, math.ceil(max(grid.shape) / _ARROWS))
    if (
        isinstance(stride, bool)
        or not isinstance(stride, int | np.integer)
        or stride < 1
    ):
        raise ValueError(f"stride must be a positive integer, got {stride!r}")
    back = None
    if background is not None:
        back = finite_at_node(grid, background, "background")
    ax = _axes(ax)
    if back is not None:
        plt.sca(ax)
        imshow_grid(
            grid,
            back,
            cmap="Blues",
            var_name=_label(background) if isinstance(background, str) else None,
            var_units=_units(grid, background, None),
            shrink=0.8,
        )
    _map_labels(ax, grid)
    pick = np.s_[::stride, ::stride]
    x = grid.x_of_node.reshape(grid.shape)[pick]
    y = grid.y_of_node.reshape(grid.shape)[pick]
    u, v = u[pick], v[pick]
    largest = float(np.hypot(u, v).max())
    if scale is None:
        # nothing moved: any scale draws the arrows of zero length
        scale = largest / (0.9 * stride * grid.dx) if largest > 0.0 else 1.0
    arrows = ax.quiver(
        x, y, u, v, angles="xy", scale_units="xy", scale=scale, color="k", width=0.003
    )
    if largest > 0.0:
        units = _units(grid, ux, "m")
        # inside the lower right corner, on white: above the axes it would
        # run into the centred title
        key = ax.quiverkey(
            arrows,
            0.92,
            0.04,
            largest,
            f"{largest:.3g} {units}",
            labelpos="W",
            coordinates="axes",
            fontproperties={"size": "small"},
        )
        key.text.set_bbox({"facecolor": "white", "edgecolor": "none", "alpha": 0.8})
    ax.set_aspect("equal")
    ax.set_title("Horizontal displacement")
    notes = ["arrows: where the ground moves, drawn to the key's length"]
    if back is not None and isinstance(background, str):
        notes.append(f"blue: {_label(background)}")
    _georeference(ax, grid, crs, notes)
    return ax


def damage_category_map(
    grid: RasterModelGrid,
    categories="subsidence__damage_category",
    ax: Axes | None = None,
    title: str = "Damage category",
    crs=None,
) -> Axes:
    """Map of mining-area damage categories 0 to V, with a legend.

    Parameters
    ----------
    grid : RasterModelGrid
    categories : array at node or field name
        Categories 0 to 5 (as
        :func:`landlab_subsidence.analysis.deformation.damage_category`
        gives them).
    ax : matplotlib Axes, optional
    title : str, optional
    crs : pyproj.CRS or str, optional
        The CRS of the grid's coordinates, named under the map.

    Returns
    -------
    matplotlib Axes
        The legend lists the categories present, in order; the caption says
        what they mean.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((4, 4))
    >>> cats = np.array([0] * 8 + [2] * 4 + [5] * 4)
    >>> ax = damage_category_map(grid, cats)
    >>> [t.get_text() for t in ax.get_legend().get_texts()]
    ['0', 'II', 'V']
    >>> plt.close("all")
    """
    values = finite_at_node(grid, categories, "categories")
    if np.any((values < 0) | (values > 5) | (values != np.round(values))):
        raise ValueError("categories must be whole numbers from 0 to 5")
    values = values.astype(np.int8)
    ax = _axes(ax)
    plt.sca(ax)
    imshow_grid(
        grid,
        values,
        cmap=ListedColormap(CATEGORY_COLORS),
        vmin=-0.5,
        vmax=5.5,
        allow_colorbar=False,
    )
    _map_labels(ax, grid)
    present = np.unique(values)
    handles = [
        Patch(facecolor=CATEGORY_COLORS[k], edgecolor="0.3", label=CATEGORY_LABELS[k])
        for k in present
    ]
    ax.legend(
        handles=handles,
        title="category",
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        borderaxespad=0.0,
    )
    ax.set_title(title)
    _georeference(
        ax,
        grid,
        crs,
        [
            "category: the damage buildings may take, 0 (none) to V (the worst),",
            "from the worst of the ground's tilt, bending and stretching",
        ],
    )
    return ax


# Points of the contour labels' font.
_LABEL_SIZE = 7.0


def _label_contours(ax, contours, grid, values, fmt):
    """Label ``contours`` inline, as many levels as fit, no two labels colliding.

    Every level gets a label, placed by matplotlib (upright, where its line
    is straightest) without breaking the lines first; those whose boxes, a
    few pixels wider, meet one kept before are left out (where the lines
    bunch, at the steep edge of a trough, most of them), and the rest are
    placed again inline, each on a pale box so that it reads over the lines
    beside it. A map of a trough with one steep and one gentle side (a
    longwall's) so gets its labels along the gentle one.

    Parameters
    ----------
    ax : matplotlib Axes
        Sized as it will be drawn (its colorbar already beside it).
    contours : matplotlib ContourSet
    grid : RasterModelGrid
    values : ndarray of float, shape ``grid.shape``
        What is contoured.
    fmt : str
        Format of a label.

    Returns
    -------
    list of matplotlib Text
        The labels (also ``contours.labelTexts``).
    """
    levels = np.asarray(contours.levels, dtype=float)
    if levels.size == 0:
        return []
    fig = ax.get_figure(root=True)
    ax.apply_aspect()
    # black: the lines' own colours may be lost on the hillshade
    options = {"fmt": fmt, "fontsize": _LABEL_SIZE, "colors": "k"}
    # the highest levels first: the trough's floor is where a reader looks
    chosen = list(levels[::-1])
    texts = contours.clabel(chosen, inline=False, **options)
    renderer = _renderer(fig)
    kept, boxes = [], []
    for text in texts:
        if renderer is not None:
            box = text.get_window_extent(renderer).padded(2.0)
            if any(box.overlaps(other) for other in boxes):
                continue
            boxes.append(box)
        kept.append(text.get_position())
    for text in texts:
        text.remove()
    contours.labelTexts.clear()
    contours.labelCValues.clear()
    if not kept:
        return []
    labels = contours.clabel(
        chosen, inline=True, inline_spacing=3, manual=kept, **options
    )
    for label in labels:
        label.set_bbox(
            {"facecolor": "white", "edgecolor": "none", "alpha": 0.6, "pad": 0.4}
        )
    return labels


def _bearing(azimuth: float) -> str:
    """A compass direction in words: ``315`` is "the north-west (315°)"."""
    names = (
        "north",
        "north-east",
        "east",
        "south-east",
        "south",
        "south-west",
        "west",
        "north-west",
    )
    name = names[round((azimuth % 360.0) / 45.0) % 8]
    return f"the {name} ({azimuth % 360.0:g}°)"


def _interval(levels, units: str) -> str:
    """How far apart contour ``levels`` are: "every 0.25 m", or the levels."""
    levels = np.asarray(levels, dtype=float)
    steps = np.diff(levels)
    if levels.size > 1 and np.allclose(steps, steps[0], rtol=1e-9):
        text = f"every {steps[0]:g} {units}"
        if np.isclose(levels[0], steps[0]):
            return text
        return f"{text} from {levels[0]:g} {units}"
    return "at " + ", ".join(f"{v:g}" for v in levels) + f" {units}"


def _renderer(fig):
    """The renderer ``fig`` is drawn with, if its canvas gives one."""
    get = getattr(fig.canvas, "get_renderer", None)
    return get() if get is not None else None


def _extent(grid):
    """(left, right, bottom, top) of the cells around the nodes, for ``imshow``.

    With ``origin="lower"`` the image's row 0, the grid's south edge, is drawn
    at the bottom, each pixel centred on its node.
    """
    x0, y0 = grid.xy_of_lower_left
    nrows, ncols = grid.shape
    return (
        x0 - 0.5 * grid.dx,
        x0 + (ncols - 0.5) * grid.dx,
        y0 - 0.5 * grid.dy,
        y0 + (nrows - 0.5) * grid.dy,
    )


#: Subsidence below this (a nanometre, in metres) is given no contour levels.
SMALLEST_CONTOURED = 1e-9


def round_levels(largest: float, about: int = 8) -> np.ndarray:
    """Round contour levels strictly between zero and ``largest``.

    About ``about`` of them, 1, 2, 2.5 or 5 times a power of ten apart. A
    level within a millionth of ``largest`` is left out: on the flat floor of
    a trough (2 m of void, ``q = 0.9``: 1.8 m) it would trace round-off.
    Below :data:`SMALLEST_CONTOURED` (a nanometre, in metres) there are no
    levels: such subsidence is round-off, and levels that small would not
    be told apart from each other (nor could they be drawn).

    Examples
    --------
    >>> round_levels(2.372, 8)
    array([0.25, 0.5 , 0.75, 1.  , 1.25, 1.5 , 1.75, 2.  , 2.25])
    >>> round_levels(0.9 * 2.0, 8)
    array([0.2, 0.4, 0.6, 0.8, 1. , 1.2, 1.4, 1.6])
    >>> round_levels(0.0)
    array([], dtype=float64)
    >>> round_levels(1e-300)  # subsidence_factor = 1e-300: nothing to contour
    array([], dtype=float64)
    """
    if not SMALLEST_CONTOURED <= largest < math.inf:  # also NaN
        return np.array([], dtype=float)
    about = max(int(about), 1)
    power = 10.0 ** math.floor(math.log10(largest / (about + 1)))
    # the round step whose count of levels below `largest` is nearest `about`
    steps = [m * power * f for f in (1.0, 10.0) for m in (1.0, 2.0, 2.5, 5.0)]
    step = min(steps, key=lambda d: abs(math.ceil(largest / d) - 1 - about))
    # round numbers to 12 significant digits (not decimals: a level below
    # 1e-12 would round to 0)
    values = np.array(
        [float(f"{k * step:.12g}") for k in range(1, math.ceil(largest / step))],
        dtype=float,
    )
    return values[values < largest * (1.0 - 1e-6)]
