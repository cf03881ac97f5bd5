"""Pictures of subsidence, deformation indices, damage, sections and fits.

Plots on matplotlib and Landlab's ``imshow_grid``, all with the same look
(axes named with their units, a centred title, plain coordinates):

* maps: subsidence contoured over the hillshaded land surface
  (:func:`subsidence_map`), the shaded land surface coloured by elevation
  with the subsidence contoured over it (:func:`topography_map`), arrows of
  horizontal surface displacement (:func:`displacement_quiver`), damage
  categories with a legend (:func:`damage_category_map`, saved to a file by
  :func:`save_damage_category_map`);
* profiles: subsidence, tilt, strain and horizontal displacement along a line
  (:func:`profile`) or through the deepest point (:func:`deepest_profile`);
* subsidence against time at chosen points of a run
  (:func:`subsidence_history`);
* the displacement vectors of the medium in a vertical section
  (:func:`section_plot`, like the paper's Fig. 14);
* a calibration's observed against modelled subsidence along the trough's
  main sections (:func:`calibration_profiles`, saved by
  :func:`save_calibration_profiles`).

Each draws on the Axes it is given (or on new ones) and returns them; the
profiles and :func:`calibration_profiles` return their Figure.
:func:`write_maps` and :func:`write_history` write a scenario run's PNG
files.
"""

from __future__ import annotations

import math
import pathlib
from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from landlab import RasterModelGrid
from landlab.plot import imshow_grid
from matplotlib.axes import Axes
from matplotlib.colors import LightSource
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from landlab_subsidence._checks import finite_at_node
from landlab_subsidence.analysis.deformation import CATEGORY_LABELS
from landlab_subsidence.analysis.deformation import deformation_fields
from landlab_subsidence.analysis.deformation import horizontal_strain
from landlab_subsidence.analysis.deformation import tilt
from landlab_subsidence.calibrate import MediumFit
from landlab_subsidence.engine.section import sample_line

__all__ = [
    "CATEGORY_COLORS",
    "MAP_KINDS",
    "calibration_profiles",
    "damage_category_map",
    "deepest_profile",
    "displacement_quiver",
    "map_path",
    "profile",
    "round_levels",
    "save_calibration_profiles",
    "save_damage_category_map",
    "section_plot",
    "subsidence_history",
    "subsidence_map",
    "topography_map",
    "write_history",
    "write_maps",
]

#: The PNG files a scenario run draws, ``<name>_<kind>.png``: those of
#: :func:`write_maps`, then that of :func:`write_history`.
MAP_KINDS = ("subsidence", "topography", "profile", "damage", "history")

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

    Returns
    -------
    matplotlib Axes
        Its ``ContourSet`` is in ``ax.collections``; no contours are drawn
        where nothing subsides.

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
    plt.sca(ax)
    imshow_grid(
        grid, shade.reshape(-1), cmap="gray", vmin=0.0, vmax=1.0, allow_colorbar=False
    )
    _map_labels(ax, grid)
    units = _units(grid, subsidence, "m")
    if w.max() > 0.0 and values.size:
        x = grid.x_of_node.reshape(grid.shape)
        y = grid.y_of_node.reshape(grid.shape)
        contours = ax.contour(x, y, w, levels=values, cmap=cmap, linewidths=1.2)
        ax.clabel(contours, fmt="%g", fontsize=7)
        ax.figure.colorbar(contours, ax=ax, label=f"subsidence ({units})", shrink=0.8)
        ax.set_title("Subsidence")
    else:
        ax.set_title("Subsidence (none)")
    return ax


def topography_map(
    grid: RasterModelGrid,
    topography="topographic__elevation",
    subsidence="topographic__subsidence",
    levels: int = 6,
    ax: Axes | None = None,
    cmap: str = "terrain",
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

    Returns
    -------
    matplotlib Axes
        Its subsidence ``ContourSet`` (if anything subsided) is in
        ``ax.collections``; the colorbar gives the elevation.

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
    half = 0.5 * grid.dx
    x0, y0 = grid.x_of_node.min() - half, grid.y_of_node.min() - half
    x1, y1 = grid.x_of_node.max() + half, grid.y_of_node.max() + half
    ax.imshow(rgb[::-1], origin="lower", extent=(x0, x1, y0, y1))
    mappable = plt.cm.ScalarMappable(
        cmap=colours, norm=plt.Normalize(float(z.min()), float(z.max()))
    )
    ax.figure.colorbar(
        mappable, ax=ax, label=f"elevation ({_units(grid, topography, 'm')})",
        shrink=0.8,
    )
    values = round_levels(float(w.max()), int(levels))
    if values.size:
        x = grid.x_of_node.reshape(grid.shape)
        y = grid.y_of_node.reshape(grid.shape)
        contours = ax.contour(x, y, w, levels=values, colors="k", linewidths=0.8)
        units = _units(grid, subsidence, "m")
        ax.clabel(contours, fmt=f"%g {units}", fontsize=7)
    _map_labels(ax, grid)
    ax.set_title("Land surface and subsidence")
    return ax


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

    Four panels over a shared distance axis: the subsidence, the tilt and the
    principal horizontal strain (in mm/m, the units of the damage table) of
    :mod:`landlab_subsidence.analysis.deformation`, and the horizontal displacement
    along the line (positive from ``start`` to ``end``). The indices are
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
    ['subsidence (m)', 'tilt (mm/m)', 'strain (mm/m)', 'horizontal\\ndisplacement (m)']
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
    panels = (
        ("w", f"subsidence ({units})", "tab:blue"),
        ("tilt", "tilt (mm/m)", "tab:orange"),
        ("strain", "strain (mm/m)", "tab:green"),
        ("u", f"horizontal\ndisplacement ({units})", "tab:purple"),
    )
    for ax, (key, label, color) in zip(axes, panels, strict=True):
        ax.plot(distance, sampled[key], color=color)
        ax.axhline(0.0, color="0.6", linewidth=0.6)
        ax.set_ylabel(label)
    axes[0].invert_yaxis()  # subsidence is positive down
    axes[-1].set_xlabel(f"distance along the line ({_length_units(grid)})")
    axes[0].set_title(f"Profile from {tuple(start)} to {tuple(end)}")
    return fig


def displacement_quiver(
    grid: RasterModelGrid,
    ux="topographic__horizontal_displacement_x",
    uy="topographic__horizontal_displacement_y",
    stride: int | None = None,
    background="topographic__subsidence",
    ax: Axes | None = None,
    scale: float | None = None,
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
    if scale is None and largest > 0.0:
        scale = largest / (0.9 * stride * grid.dx)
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
    return ax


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
        As :func:`landlab_subsidence.engine.section.vertical_section`,
        :func:`~landlab_subsidence.engine.section.line_section` or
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
    >>> import numpy as np
    >>> from landlab_subsidence.engine.section import vertical_section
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
    ax.set_title(_section_title(section.attrs))
    return ax


def _section_title(attrs):
    if "section" in attrs:
        return f"Vertical section along {attrs['section']}"
    if "start" in attrs and "end" in attrs:
        start, end = (tuple(float(v) for v in attrs[k]) for k in ("start", "end"))
        return f"Vertical section from {start} to {end}"
    return "Vertical section"


def damage_category_map(
    grid: RasterModelGrid,
    categories="subsidence__damage_category",
    ax: Axes | None = None,
    title: str = "Damage category",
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

    Returns
    -------
    matplotlib Axes
        The legend lists the categories present, in order.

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
    return ax


def save_damage_category_map(
    grid: RasterModelGrid,
    path,
    categories="subsidence__damage_category",
    dpi: int = 100,
    title: str = "Damage category",
) -> pathlib.Path:
    """Draw :func:`damage_category_map` on a new figure and save it.

    Parameters
    ----------
    grid : RasterModelGrid
    path : str or path
        File to write; its extension sets the format (``.png``, ``.pdf``...).
    categories : array at node or field name
    dpi : int, optional
    title : str, optional

    Returns
    -------
    pathlib.Path
        The file written.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((4, 4))
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = save_damage_category_map(grid, pathlib.Path(folder) / "d.png",
    ...                                     np.zeros(16))
    ...     path.stat().st_size > 0
    True
    """
    path = pathlib.Path(path)
    fig, ax = plt.subplots(figsize=(7, 5))
    try:
        damage_category_map(grid, categories, ax=ax, title=title)
        fig.savefig(path, dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)
    return path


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
        raise ValueError(
            f"topographic__subsidence must be (time, y, x), got {w.dims}"
        )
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
        ("x", grid.x_of_node.reshape(grid.shape)[row], w.reshape(grid.shape)[row],
         fit.x, np.abs(fit.y - y0)),
        ("y", grid.y_of_node.reshape(grid.shape)[:, col],
         w.reshape(grid.shape)[:, col], fit.y, np.abs(fit.x - x0)),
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
        ax.yaxis.set_inverted(True)  # the ground goes down
        ax.legend(fontsize=8)
        ax.set_title(f"Section along {along} through ({x0:g}, {y0:g}){when}")
    ax = axes[2]
    ax.plot(fit.observed, fit.modelled, ".", color="tab:red", markersize=4)
    ends = [min(fit.observed.min(), fit.modelled.min(), 0.0),
            max(fit.observed.max(), fit.modelled.max())]
    ax.plot(ends, ends, color="0.4", linewidth=0.8, label="modelled = observed")
    ax.set_xlabel(f"observed subsidence ({units})")
    ax.set_ylabel(f"modelled subsidence ({units})")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=8)
    ax.set_title(
        f"All {fit.observed.size} observations: rms residual {fit.rms:.3g} {units}"
    )
    return fig


def save_calibration_profiles(
    grid: RasterModelGrid,
    fit: MediumFit,
    path,
    title: str | None = None,
    band: float | None = None,
    through: tuple[float, float] | None = None,
    dpi: int = 120,
) -> pathlib.Path:
    """Draw :func:`calibration_profiles` into a PNG file; return its path.

    The figure's title is ``title`` (if given) and the fitted values with
    their standard errors; ``band`` and ``through`` as for
    :func:`calibration_profiles`.

    Examples
    --------
    >>> import tempfile
    >>> from landlab import RasterModelGrid
    >>> from landlab_subsidence.calibrate import fit_medium
    >>> grid = RasterModelGrid((20, 20), xy_spacing=10.0)
    >>> _ = grid.add_zeros("topographic__elevation", at="node")
    >>> void = np.where(abs(grid.x_of_node - 95) + abs(grid.y_of_node - 95) < 40,
    ...                 1.0, 0.0)
    >>> observed = np.full(grid.number_of_nodes, np.nan)
    >>> observed[::3] = 0.3 * np.exp(-((grid.x_of_node[::3] - 95) ** 2
    ...                                 + (grid.y_of_node[::3] - 95) ** 2) / 2e3)
    >>> fit = fit_medium(grid, void, -40.0, observed)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = save_calibration_profiles(grid, fit, f"{folder}/fit.png")
    ...     path.stat().st_size > 0
    True
    """
    path = pathlib.Path(path)
    fig = calibration_profiles(grid, fit, band=band, through=through)
    try:
        lines = fit.summary().splitlines()
        values = "; ".join(" ".join(line.split()) for line in lines)
        fig.suptitle(f"{title}: {values}" if title else values)
        fig.savefig(path, dpi=dpi)
    finally:
        plt.close(fig)
    return path


def round_levels(largest: float, about: int = 8) -> np.ndarray:
    """Round contour levels strictly between zero and ``largest``.

    About ``about`` of them, 1, 2, 2.5 or 5 times a power of ten apart. A
    level within a millionth of ``largest`` is left out: on the flat floor of
    a trough (2 m of void, ``q = 0.9``: 1.8 m) it would trace round-off.

    Examples
    --------
    >>> round_levels(2.372, 8)
    array([0.25, 0.5 , 0.75, 1.  , 1.25, 1.5 , 1.75, 2.  , 2.25])
    >>> round_levels(0.9 * 2.0, 8)
    array([0.2, 0.4, 0.6, 0.8, 1. , 1.2, 1.4, 1.6])
    >>> round_levels(0.0)
    array([], dtype=float64)
    """
    if not largest > 0.0:
        return np.array([], dtype=float)
    about = max(int(about), 1)
    power = 10.0 ** math.floor(math.log10(largest / (about + 1)))
    # the round step whose count of levels below `largest` is nearest `about`
    steps = [m * power * f for f in (1.0, 10.0) for m in (1.0, 2.0, 2.5, 5.0)]
    step = min(steps, key=lambda d: abs(math.ceil(largest / d) - 1 - about))
    values = np.round(step * np.arange(1, math.ceil(largest / step)), 12)
    return values[values < largest * (1.0 - 1e-6)]


def map_path(folder, name: str, kind: str) -> pathlib.Path:
    """The file a scenario run draws its ``kind`` of map into (:data:`MAP_KINDS`).

    Examples
    --------
    >>> map_path("output", "default", "damage").as_posix()
    'output/default_damage.png'
    """
    return pathlib.Path(folder) / f"{name}_{kind}.png"


def _time_label(time, title):
    parts = [title] if title else []
    if time is not None:
        parts.append(f"after {time:g} yr")
    return ", ".join(parts)


# --------------------------------------------------------------------------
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


def write_maps(
    grid: RasterModelGrid,
    folder,
    name: str,
    time: float | None = None,
    title: str | None = None,
) -> list[pathlib.Path]:
    """Draw PNG maps of the subsidence, the topography and the damage category.

    And the profile through the deepest point (:func:`deepest_profile`).

    The subsidence is contoured over the hillshaded final land surface; the
    topography map colours the final land surface over its hillshade with the
    subsidence contoured on it, so that the trough shows whatever the relief;
    the damage map gives each node's mining-area category. Every map has its
    axes in the grid's units and a title with the time.

    Parameters
    ----------
    grid : RasterModelGrid
    folder : path
        Where to write ``<name>_subsidence.png``, ``<name>_topography.png``,
        ``<name>_profile.png`` and ``<name>_damage.png`` (the mining-area
        damage category of the cumulative movement).
    name : str
    time : float, optional
        Model time of the maps (years), for their titles.
    title : str, optional
        The scenario's title, for their titles.

    Returns
    -------
    list of pathlib.Path
        The files written.

    Examples
    --------
    >>> import tempfile
    >>> from landlab import RasterModelGrid
    >>> from landlab_subsidence import FiniteCellSubsidence
    >>> grid = RasterModelGrid((3, 4))
    >>> _ = grid.add_zeros("topographic__elevation", at="node")
    >>> _ = FiniteCellSubsidence(grid)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     paths = write_maps(grid, folder, "demo")
    ...     sizes = [p.stat().st_size for p in paths]
    >>> [p.name.split("_")[1] for p in paths]
    ['subsidence.png', 'topography.png', 'profile.png', 'damage.png']
    >>> min(sizes) > 0
    True
    """
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    when = _time_label(time, title)
    written = []
    fig, ax = plt.subplots(figsize=(7, 5))
    subsidence_map(grid, ax=ax)
    ax.set_title(f"Subsidence, {when}" if when else "Subsidence")
    written.append(map_path(folder, name, "subsidence"))
    fig.savefig(written[-1], dpi=100, bbox_inches="tight")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 5))
    topography_map(grid, ax=ax)
    heading = ax.get_title()
    ax.set_title(f"{heading}, {when}" if when else heading)
    written.append(map_path(folder, name, "topography"))
    fig.savefig(written[-1], dpi=100, bbox_inches="tight")
    plt.close(fig)
    fig = deepest_profile(grid)
    if when:
        fig.suptitle(when)
    written.append(map_path(folder, name, "profile"))
    fig.savefig(written[-1], dpi=100, bbox_inches="tight")
    plt.close(fig)

    categories = deformation_fields(grid)["subsidence__damage_category"]
    written.append(
        save_damage_category_map(
            grid,
            map_path(folder, name, "damage"),
            categories,
            title=f"Damage category, {when}" if when else "Damage category",
        )
    )
    return written


def write_history(
    ds: xr.Dataset, folder, name: str, title: str | None = None
) -> pathlib.Path:
    """Draw ``<name>_history.png``: :func:`subsidence_history` of a run.

    Examples
    --------
    >>> import tempfile, xarray as xr
    >>> t = np.arange(3.0)
    >>> ds = xr.Dataset(
    ...     {"topographic__subsidence": (("time", "y", "x"), np.ones((3, 2, 2)))},
    ...     coords={"time": t, "y": [0.0, 1.0], "x": [0.0, 1.0]},
    ... )
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = write_history(ds, folder, "demo")
    ...     path.name, path.stat().st_size > 0
    ('demo_history.png', True)
    """
    fig, ax = plt.subplots(figsize=(7, 4))
    try:
        subsidence_history(ds, ax=ax)
        if title:
            ax.set_title(f"Subsidence against time, {title}")
        path = map_path(folder, name, "history")
        fig.savefig(path, dpi=100, bbox_inches="tight")
    finally:
        plt.close(fig)
    return path
