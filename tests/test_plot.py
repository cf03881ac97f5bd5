"""Tests of the plots (Agg backend, set in conftest.py)."""

import inspect
import math
import pathlib
import re
import typing
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr
from landlab import RasterModelGrid
from matplotlib.axes import Axes
from matplotlib.colors import to_rgba
from matplotlib.contour import ContourSet
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties
from matplotlib.quiver import Quiver
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence import plot
from landlab_subsidence.analysis.deformation import horizontal_strain
from landlab_subsidence.analysis.deformation import tilt
from landlab_subsidence.engine.section import vertical_section
from landlab_subsidence.plot import write_maps


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture
def mined():
    grid = RasterModelGrid((21, 31), xy_spacing=10.0)
    x, y = grid.x_of_node, grid.y_of_node
    grid.add_field("topographic__elevation", 50.0 + 0.05 * x + 0.02 * y, at="node")
    sub = FiniteCellSubsidence(grid, cell_height=2.0, keep_indices=True)
    void = np.where((np.abs(x - 150) <= 40) & (np.abs(y - 100) <= 30), 2.0, 0.0)
    sub.add_void(void, 10.0)
    sub.run_one_step(1.0)
    return grid, sub, void


def of_type(ax, kind):
    return [c for c in ax.collections if isinstance(c, kind)]


def test_subsidence_map_draws_the_levels_asked_for(mined):
    grid, _, _ = mined
    ax = plot.subsidence_map(grid, levels=5)
    (contours,) = of_type(ax, ContourSet)
    w = grid.at_node["topographic__subsidence"]
    # round levels, about as many as asked for, strictly inside (0, max)
    levels = contours.levels
    assert 4 <= levels.size <= 6 and 0 < levels[0] and levels[-1] < w.max()
    step = levels[1] - levels[0]
    assert_allclose(np.diff(levels), step, rtol=1e-9)
    mantissa = step / 10 ** np.floor(np.log10(step))
    assert any(np.isclose(mantissa, m) for m in (1, 2, 2.5, 5))
    ax = plot.subsidence_map(grid, levels=[0.1, 0.5, 1.0])
    (contours,) = of_type(ax, ContourSet)
    assert_array_equal(contours.levels, [0.1, 0.5, 1.0])
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"
    assert ax.figure.axes[-1].get_ylabel() == "subsidence (m)"  # the colorbar


def test_subsidence_map_hillshade_lights_slopes_facing_the_sun():
    grid = RasterModelGrid((10, 10), xy_spacing=1.0)
    # a ridge along y: its west face looks towards a western light
    z = -np.abs(grid.x_of_node - 4.5)
    ax = plot.subsidence_map(grid, 0.0, z, azimuth=270.0, altitude=30.0)
    (mesh,) = [c for c in ax.collections if c.get_array() is not None]
    shade = np.asarray(mesh.get_array()).reshape(10, 10)
    assert np.all(shade[:, :4] > shade[:, 6:])
    assert not of_type(ax, ContourSet)
    assert ax.get_title() == "Subsidence (none)"


@pytest.mark.parametrize("levels", [0, [1.0, 0.5], []])
def test_subsidence_map_bad_levels(mined, levels):
    grid, _, _ = mined
    with pytest.raises(ValueError, match="levels must"):
        plot.subsidence_map(grid, levels=levels)


def test_profile_along_a_row_shows_the_node_values(mined):
    grid, _, _ = mined
    row = 10
    y = grid.y_of_node.reshape(grid.shape)[row, 0]
    fig = plot.profile(grid, (0.0, y), (300.0, y), num=grid.shape[1])
    axes = fig.axes
    assert len(axes) == 4
    assert all(axes[0].get_shared_x_axes().joined(axes[0], ax) for ax in axes[1:])
    assert [ax.get_ylabel() for ax in axes] == [
        "subsidence (m)",
        "tilt (mm/m)",
        "strain (mm/m)",
        "horizontal\ndisplacement (m)",
    ]
    assert axes[-1].get_xlabel() == "distance along the line (m)"
    at_row = np.s_[row * grid.shape[1] : (row + 1) * grid.shape[1]]
    expected = [
        grid.at_node["topographic__subsidence"][at_row],
        tilt(grid, "topographic__subsidence")[at_row] * 1e3,
        horizontal_strain(
            grid,
            "topographic__horizontal_displacement_x",
            "topographic__horizontal_displacement_y",
        )[at_row]
        * 1e3,
        grid.at_node["topographic__horizontal_displacement_x"][at_row],
    ]
    for ax, values in zip(axes, expected, strict=True):
        line = ax.get_lines()[0]
        assert_allclose(line.get_xdata(), np.arange(31) * 10.0)
        assert_allclose(line.get_ydata(), values, rtol=1e-12, atol=1e-15)
    assert axes[0].yaxis_inverted()


def test_profile_on_given_axes_and_along_a_diagonal(mined):
    grid, _, _ = mined
    fig, axes = plt.subplots(2, 2)
    back = plot.profile(grid, (300.0, 200.0), (0.0, 0.0), axes=axes.ravel())
    assert back is fig
    u = axes.ravel()[3].get_lines()[0].get_ydata()
    d = axes.ravel()[3].get_lines()[0].get_xdata()
    assert d[-1] == pytest.approx(math.hypot(300, 200), rel=1e-14)
    # walking from the far corner towards the panel the ground moves with us,
    # past it against us
    assert u[d < 100].max() > 0 and u[d > 260].min() < 0
    with pytest.raises(ValueError, match="axes must hold four Axes"):
        plot.profile(grid, (0.0, 0.0), (10.0, 0.0), axes=axes.ravel()[:3])


def test_quiver_draws_one_arrow_per_picked_node(mined):
    grid, _, _ = mined
    ax = plot.displacement_quiver(grid, stride=4)
    (arrows,) = of_type(ax, Quiver)
    assert arrows.N == math.ceil(21 / 4) * math.ceil(31 / 4)
    ux = grid.at_node["topographic__horizontal_displacement_x"].reshape(grid.shape)
    uy = grid.at_node["topographic__horizontal_displacement_y"].reshape(grid.shape)
    assert_array_equal(arrows.U, ux[::4, ::4].reshape(-1))
    assert_array_equal(arrows.V, uy[::4, ::4].reshape(-1))
    # the longest arrow spans 0.9 of the 40 m between arrows
    assert arrows.scale == pytest.approx(np.hypot(ux, uy)[::4, ::4].max() / 36.0)
    assert ax.figure.axes[-1].get_ylabel() == "subsidence (m)"
    default = plot.displacement_quiver(grid, background=None)
    # about 25 arrows along the longer axis: 31 nodes, every second one
    assert of_type(default, Quiver)[0].N == 11 * 16
    with pytest.raises(ValueError, match="stride must be a positive integer"):
        plot.displacement_quiver(grid, stride=0)


def test_section_plot_arrows(mined):
    grid, sub, void = mined
    ds = sub.section(void, 10.0, row=10)
    ax = plot.section_plot(ds, step=(2, 3), min_fraction=0.01)
    (arrows,) = of_type(ax, Quiver)
    w = ds["vertical_displacement"].values
    u = ds["horizontal_displacement"].values
    largest = np.nanmax(np.hypot(u, w))
    count, picked_w = 0, []
    for i in range(0, w.shape[0], 2):
        cells = np.flatnonzero(np.isfinite(w[i]))[::3]
        keep = cells[np.hypot(u[i, cells], w[i, cells]) >= 0.01 * largest]
        count += keep.size
        picked_w.extend(w[i, keep])
    assert arrows.N == count
    assert_array_equal(arrows.V, -np.array(picked_w))  # the medium moves down
    assert_array_equal(arrows.get_array(), picked_w)
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "elevation (m)"
    (surface,) = ax.get_lines()
    assert_array_equal(surface.get_ydata(), ds["surface_elevation"].values)
    assert ax.get_title() == "Vertical section along row 10 (y = 100.0)"


def test_section_plot_of_a_line_section(mined):
    grid, sub, void = mined
    ds = sub.line_section(void, 10.0, (0.0, 0.0), (300.0, 200.0))
    ax = plot.section_plot(ds)
    assert ax.get_xlabel() == "distance along the line (m)"
    assert ax.get_title() == "Vertical section from (0.0, 0.0) to (300.0, 200.0)"
    assert of_type(ax, Quiver)[0].N > 0


def test_section_plot_bad_input():
    with pytest.raises(TypeError, match="section must be an xarray Dataset"):
        plot.section_plot({"vertical_displacement": 1})
    void = np.zeros((3, 3))
    void[1, 1] = 1.0
    ds = vertical_section(np.zeros((3, 3)), void, -2.0, 1.0, row=1)
    with pytest.raises(ValueError, match=r"lacks the variable\(s\)"):
        plot.section_plot(ds.drop_vars("horizontal_displacement"))
    with pytest.raises(ValueError, match="step must be a positive integer"):
        plot.section_plot(ds, step=(1, 0))
    with pytest.raises(ValueError, match="min_fraction must be in"):
        plot.section_plot(ds, min_fraction=1.0)


def test_damage_map_legend_lists_the_categories_present(mined):
    grid, _, _ = mined
    ax = plot.damage_category_map(grid)
    cats = grid.at_node["subsidence__damage_category"]
    present = np.unique(cats)
    assert present.size >= 3
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == [("0", "I", "II", "III", "IV", "V")[k] for k in present]
    (mesh,) = [c for c in ax.collections if c.get_array() is not None]
    colors = mesh.to_rgba(np.asarray(mesh.get_array()).reshape(-1))
    for node in (0, int(np.argmax(cats))):
        assert_allclose(colors[node], to_rgba(plot.CATEGORY_COLORS[cats[node]]))


def test_damage_map_bad_categories():
    grid = RasterModelGrid((3, 3))
    for bad in (np.full(9, 6), np.full(9, 1.5), np.full(9, -1)):
        with pytest.raises(ValueError, match="whole numbers from 0 to 5"):
            plot.damage_category_map(grid, bad)
    with pytest.raises(TypeError, match="ax must be a matplotlib Axes"):
        plot.damage_category_map(grid, np.zeros(9), ax="left")


def test_save_damage_map_writes_a_png_and_closes_its_figure(mined, tmp_path):
    grid, _, _ = mined
    before = plt.get_fignums()
    path = plot.save_damage_category_map(grid, tmp_path / "damage.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert plt.get_fignums() == before


def test_the_readme_picture_script_runs(tmp_path):
    import runpy

    script = runpy.run_path(str(Path(__file__).parents[1] / "docs" / "make_figure.py"))
    path = script["main"](tmp_path / "deformation.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_write_maps(tmp_path):
    grid = RasterModelGrid((4, 5), xy_spacing=2.0, xy_of_lower_left=(10.0, 20.0))
    grid.add_zeros("topographic__elevation", at="node")
    FiniteCellSubsidence(grid)
    paths = write_maps(grid, tmp_path, "m")
    assert [p.name for p in paths] == [
        "m_subsidence.png",
        "m_topography.png",
        "m_profile.png",
        "m_damage.png",
    ]
    assert all(p.read_bytes()[:4] == b"\x89PNG" for p in paths)


def test_maps_label_their_axes_with_units_and_their_time(tmp_path, mined):
    grid, _, _ = mined
    import matplotlib

    written = []
    real_savefig = matplotlib.figure.Figure.savefig

    def keep(fig, path, *args, **kwargs):
        written.append(fig)
        return real_savefig(fig, path, *args, **kwargs)

    matplotlib.figure.Figure.savefig = keep
    try:
        write_maps(grid, tmp_path, "m", time=3.0, title="test run")
    finally:
        matplotlib.figure.Figure.savefig = real_savefig
    assert len(written) == 4
    maps = [written[k] for k in (0, 1, 3)]
    for fig in maps:
        ax = fig.axes[0]
        assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"
        assert ax.get_title().endswith("test run, after 3 yr")
        # plain coordinates, no offset label
        assert not ax.xaxis.get_major_formatter().get_useOffset()
        assert not ax.yaxis.get_major_formatter().get_useOffset()
    # the topography map shows the trough: subsidence contours over it
    assert of_type(written[1].axes[0], ContourSet)
    # the profile: every panel's quantity with its units, distance in metres
    profile = written[2]
    assert profile._suptitle.get_text() == "test run, after 3 yr"
    assert all(re.search(r"\(.+\)$", ax.get_ylabel()) for ax in profile.axes)
    assert profile.axes[-1].get_xlabel() == "distance along the line (m)"


def test_deepest_profile_runs_through_the_largest_subsidence(mined):
    grid, _, _ = mined
    w = grid.at_node["topographic__subsidence"]
    node = int(np.argmax(w))
    fig = plot.deepest_profile(grid, along="y")
    x, y = grid.x_of_node[node], grid.y_of_node[node]
    assert fig.axes[0].get_title() == (
        f"Profile along y through the deepest point ({x:g}, {y:g})"
    )
    (line,) = fig.axes[0].get_lines()[:1]
    assert np.max(line.get_ydata()) == pytest.approx(w.max(), rel=1e-12)
    with pytest.raises(ValueError, match="along must be"):
        plot.deepest_profile(grid, along="z")
    plt.close("all")


def test_subsidence_history_follows_the_nodes_through_time():
    t = np.arange(6.0)
    shape = (4, 9)
    x = np.arange(9) * 10.0
    lag = 1 - np.exp(-0.5 * t)
    trough = np.exp(-(((x - 40.0) / 20.0) ** 2))
    w = lag[:, None, None] * np.broadcast_to(trough, shape)[None]
    ds = xr.Dataset(
        {"topographic__subsidence": (("time", "y", "x"), w, {"units": "m"})},
        coords={"time": t, "y": np.arange(4) * 10.0, "x": x},
    )
    ax = plot.subsidence_history(ds)
    lines = ax.get_lines()
    # the deepest node, and those nearest a half and a tenth of it
    assert len(lines) == 3
    assert_allclose(lines[0].get_ydata(), lag, rtol=1e-12)
    assert lines[0].get_label() == "(40, 0)"
    finals = [line.get_ydata()[-1] for line in lines]
    assert finals[0] > finals[1] > finals[2]
    assert ax.get_xlabel() == "time (yr)" and ax.get_ylabel() == "subsidence (m)"
    with pytest.raises(ValueError, match="no topographic__subsidence"):
        plot.subsidence_history(xr.Dataset())
    plt.close("all")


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


def test_calibration_profiles_run_through_the_troughs_centre(tmp_path):
    grid, fit = calibrated()
    fig = plot.calibration_profiles(grid, fit, band=5.0)
    along_x, along_y, scatter = fig.axes
    # through the trough's centroid: the panel's middle, (150, 200)
    x0, y0 = 150.0, 200.0
    assert along_x.get_title() == f"Section along x through ({x0:g}, {y0:g})"
    assert along_y.get_title() == f"Section along y through ({x0:g}, {y0:g})"
    assert scatter.get_title().startswith(
        f"All {fit.observed.size} observations: rms residual"
    )
    assert [(ax.get_xlabel(), ax.get_ylabel()) for ax in fig.axes] == [
        ("x (m)", "subsidence (m)"),
        ("y (m)", "subsidence (m)"),
        ("observed subsidence (m)", "modelled subsidence (m)"),
    ]
    line, observed, modelled = along_x.get_lines()[:3]
    row = grid.y_of_node == y0
    assert_array_equal(line.get_ydata(), fit.subsidence[row])
    # the observations on the row, band 5 m: exactly those at y = y0
    on_row = np.abs(fit.y - y0) <= 5.0
    assert_array_equal(observed.get_xdata(), fit.x[on_row])
    assert_array_equal(observed.get_ydata(), fit.observed[on_row])
    assert_array_equal(modelled.get_ydata(), fit.modelled[on_row])
    assert along_x.yaxis.get_inverted()
    plt.close(fig)
    path = plot.save_calibration_profiles(grid, fit, tmp_path / "fit.png", title="t")
    assert path.stat().st_size > 0
    assert plt.get_fignums() == []
    fig = plot.calibration_profiles(grid, fit, through=(42.0, 61.0))
    assert fig.axes[0].get_title() == "Section along x through (40, 60)"
    plt.close(fig)
    with pytest.raises(TypeError, match="fit must be a MediumFit"):
        plot.calibration_profiles(grid, {"values": {}})
    with pytest.raises(ValueError, match="band must be positive"):
        plot.calibration_profiles(grid, fit, band=0.0)


# --------------------------------------------------------------------------
# Every public function of landlab_subsidence.plot, and what it looks like.


@pytest.fixture
def far_mined():
    """A mined panel on projected coordinates, where axes are tempted to offset."""
    grid = RasterModelGrid((21, 31), xy_spacing=10.0, xy_of_lower_left=(512e3, 56e5))
    x, y = grid.x_of_node - 512e3, grid.y_of_node - 56e5
    grid.add_field("topographic__elevation", 50.0 + 0.05 * x + 0.02 * y, at="node")
    sub = FiniteCellSubsidence(grid, cell_height=2.0, keep_indices=True)
    void = np.where((np.abs(x - 150) <= 40) & (np.abs(y - 100) <= 30), 2.0, 0.0)
    sub.add_void(void, 10.0)
    sub.run_one_step(1.0)
    return grid, sub, void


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


# How to draw each public plot on (grid, component, void) and a folder: a new
# public function fails test_every_public_function_is_known until it is here.
RECIPES = {
    "subsidence_map": [lambda m, d: plot.subsidence_map(m[0])],
    "topography_map": [lambda m, d: plot.topography_map(m[0])],
    "profile": [lambda m, d: plot.profile(m[0], *middle_row(m[0]))],
    "deepest_profile": [
        lambda m, d: plot.deepest_profile(m[0]),
        lambda m, d: plot.deepest_profile(m[0], along="y"),
    ],
    "displacement_quiver": [lambda m, d: plot.displacement_quiver(m[0])],
    "section_plot": [
        lambda m, d: plot.section_plot(m[1].section(m[2], 10.0, row=10)),
        lambda m, d: plot.section_plot(m[1].section(m[2], 10.0, column=15)),
        lambda m, d: plot.section_plot(
            m[1].line_section(m[2], 10.0, *middle_row(m[0]))
        ),
    ],
    "damage_category_map": [lambda m, d: plot.damage_category_map(m[0])],
    "subsidence_history": [lambda m, d: plot.subsidence_history(frames(m[0]))],
    "save_damage_category_map": [
        lambda m, d: plot.save_damage_category_map(m[0], d / "d.png")
    ],
    "write_maps": [lambda m, d: plot.write_maps(m[0], d, "m", 2.0, "a test")],
    "write_history": [lambda m, d: plot.write_history(frames(m[0]), d, "m")],
    "calibration_profiles": [lambda m, d: plot.calibration_profiles(*calibrated())],
    "save_calibration_profiles": [
        lambda m, d: plot.save_calibration_profiles(*calibrated(), d / "c.png")
    ],
}

# Public functions that draw nothing.
HELPERS = {
    "round_levels": lambda: plot.round_levels(2.0),
    "map_path": lambda: plot.map_path("output", "m", "damage"),
}

# "name (units)", the name in lower case (it may break over lines)
AXIS_LABEL = re.compile(r"[a-z][a-z ,\n-]* \([^()\s]+\)")


def public_functions():
    return sorted(
        name
        for name, function in inspect.getmembers(plot, inspect.isfunction)
        if function.__module__ == plot.__name__ and not name.startswith("_")
    )


def test_every_public_function_is_known():
    names = public_functions()
    assert set(names) <= set(plot.__all__)
    unknown = set(names) - set(RECIPES) - set(HELPERS)
    assert not unknown, f"add a recipe to RECIPES (or HELPERS) for {unknown}"
    assert set(RECIPES) | set(HELPERS) <= set(names)
    # what draws says so in its type hints; what writes files, returns them
    for name in RECIPES:
        returns = typing.get_type_hints(getattr(plot, name))["return"]
        assert returns in (Axes, Figure, pathlib.Path, list[pathlib.Path]), name


def test_helpers_draw_nothing():
    for name, call in HELPERS.items():
        before = plt.get_fignums()
        call()
        assert plt.get_fignums() == before, name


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


@pytest.mark.parametrize("name", sorted(RECIPES))
def test_every_plot_names_its_axes_with_units(
    name, far_mined, tmp_path, monkeypatch
):
    for recipe in RECIPES[name]:
        figures = drawn(recipe, far_mined, tmp_path, monkeypatch)
        assert figures
        for fig in figures:
            check_look(fig)
        plt.close("all")
