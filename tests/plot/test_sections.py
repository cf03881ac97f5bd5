"""Tests of the section plots (Agg backend, set in conftest.py)."""

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.quiver import Quiver
from numpy.testing import assert_array_equal
from plot_support import check_known
from plot_support import check_look
from plot_support import drawn
from plot_support import middle_row
from plot_support import of_type
from plot_support import overlapping
from plot_support import shown_tick_labels

from landlab_subsidence import plot
from landlab_subsidence.datasets.section import vertical_section
from landlab_subsidence.plot import sections


def test_section_plot_arrows(mined):
    grid, sub, void = mined
    ds = sub.section(void, 10.0, row=10)
    ax = sections.section_plot(ds, step=(2, 3), min_fraction=0.01)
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
    ax = sections.section_plot(ds)
    assert ax.get_xlabel() == "distance along the line (m)"
    assert ax.get_title() == "Vertical section from (0.0, 0.0) to (300.0, 200.0)"
    assert of_type(ax, Quiver)[0].N > 0


def test_section_plot_bad_input():
    with pytest.raises(TypeError, match="section must be an xarray Dataset"):
        sections.section_plot({"vertical_displacement": 1})
    void = np.zeros((3, 3))
    void[1, 1] = 1.0
    ds = vertical_section(np.zeros((3, 3)), void, -2.0, 1.0, row=1)
    with pytest.raises(ValueError, match=r"lacks the variable\(s\)"):
        sections.section_plot(ds.drop_vars("horizontal_displacement"))
    with pytest.raises(ValueError, match="step must be a positive integer"):
        sections.section_plot(ds, step=(1, 0))
    with pytest.raises(ValueError, match="min_fraction must be in"):
        sections.section_plot(ds, min_fraction=1.0)


# --------------------------------------------------------------------------
# Every public function of landlab_subsidence.plot.sections, and what it looks
# like.


# How to draw each public plot on (grid, component, void) and a folder: a new
# public function fails test_every_public_function_is_known until it is here.
RECIPES = {
    "section_plot": [
        lambda m, d: sections.section_plot(m[1].section(m[2], 10.0, row=10)),
        lambda m, d: sections.section_plot(m[1].section(m[2], 10.0, column=15)),
        lambda m, d: sections.section_plot(
            m[1].line_section(m[2], 10.0, *middle_row(m[0]))
        ),
    ],
}


def test_every_public_function_is_known():
    check_known(sections, RECIPES, {})
    # and landlab_subsidence.plot gives them all
    assert set(sections.__all__) <= set(plot.__all__)
    for name in sections.__all__:
        assert getattr(plot, name) is getattr(sections, name), name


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


@pytest.mark.parametrize("size", [(7, 5), (4, 3)])
@pytest.mark.parametrize("where", [{"row": 10}, {"column": 15}])
def test_projected_coordinates_have_tick_labels_apart(far_mined, where, size):
    """Along y of a UTM grid (5 600 000 m) too, the x labels do not collide."""
    _, sub, void = far_mined
    _, ax = plt.subplots(figsize=size)
    sections.section_plot(sub.section(void, 10.0, **where), ax=ax)
    labels = shown_tick_labels(ax.xaxis)
    assert len(labels) >= 2
    assert not overlapping(labels)
