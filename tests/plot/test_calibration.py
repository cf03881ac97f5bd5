"""Tests of the calibration figure (Agg backend, set in conftest.py)."""

import matplotlib.pyplot as plt
import numpy as np
import pytest
from numpy.testing import assert_array_equal
from plot_support import calibrated
from plot_support import check_known
from plot_support import check_look
from plot_support import drawn

from landlab_subsidence import plot
from landlab_subsidence.plot import calibration


def test_calibration_profiles_run_through_the_troughs_centre():
    grid, fit = calibrated()
    fig = calibration.calibration_profiles(grid, fit, band=5.0)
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
    fig = calibration.calibration_profiles(grid, fit, through=(42.0, 61.0))
    assert fig.axes[0].get_title() == "Section along x through (40, 60)"
    plt.close(fig)
    with pytest.raises(TypeError, match="fit must be a MediumFit"):
        calibration.calibration_profiles(grid, {"values": {}})
    with pytest.raises(ValueError, match="band must be positive"):
        calibration.calibration_profiles(grid, fit, band=0.0)


# --------------------------------------------------------------------------
# Every public function of landlab_subsidence.plot.calibration, and what it
# looks like.


# How to draw each public plot on (grid, component, void) and a folder: a new
# public function fails test_every_public_function_is_known until it is here.
RECIPES = {
    "calibration_profiles": [
        lambda m, d: calibration.calibration_profiles(*calibrated())
    ],
}


def test_every_public_function_is_known():
    check_known(calibration, RECIPES, {})
    # and landlab_subsidence.plot gives them all
    assert set(calibration.__all__) <= set(plot.__all__)
    for name in calibration.__all__:
        assert getattr(plot, name) is getattr(calibration, name), name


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
