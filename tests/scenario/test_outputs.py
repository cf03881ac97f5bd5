"""Tests of a scenario run's PNG files (Agg backend, set in conftest.py)."""

import re
import tempfile

import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr
from landlab import RasterModelGrid
from matplotlib.contour import ContourSet
from plot_support import calibrated
from plot_support import check_known
from plot_support import check_look
from plot_support import drawn
from plot_support import frames
from plot_support import mined_panel
from plot_support import of_type

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.calibrate import VoidInversion
from landlab_subsidence.scenario import outputs
from landlab_subsidence.scenario.outputs import write_maps


def test_save_damage_map_writes_a_png_and_closes_its_figure(mined, tmp_path):
    grid, _, _ = mined
    before = plt.get_fignums()
    path = outputs.save_damage_category_map(grid, tmp_path / "damage.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert plt.get_fignums() == before


def test_save_calibration_profiles_writes_a_png_and_closes_its_figure(tmp_path):
    grid, fit = calibrated()
    plt.close("all")
    path = outputs.save_calibration_profiles(grid, fit, tmp_path / "fit.png", title="t")
    assert path.stat().st_size > 0
    assert plt.get_fignums() == []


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


# --------------------------------------------------------------------------
# Every public function of landlab_subsidence.scenario.outputs, and what it
# draws.


# How to draw each public writer on (grid, component, void) and a folder: a new
# public function fails test_every_public_function_is_known until it is here.
RECIPES = {
    "save_damage_category_map": [
        lambda m, d: outputs.save_damage_category_map(m[0], d / "d.png")
    ],
    "write_maps": [lambda m, d: outputs.write_maps(m[0], d, "m", 2.0, "a test")],
    "write_history": [lambda m, d: outputs.write_history(frames(m[0]), d, "m")],
    "save_calibration_profiles": [
        lambda m, d: outputs.save_calibration_profiles(*calibrated(), d / "c.png")
    ],
    "save_inversion_figure": [
        lambda m, d: outputs.save_inversion_figure(m[0], inverted(m), d / "i.png")
    ],
}

# Public functions that draw nothing.
HELPERS = {
    "map_path": lambda: outputs.map_path("output", "m", "damage"),
    "inside": lambda: outputs.inside("output", "m.nc"),
    "temporary_path": lambda: outputs.temporary_path("output/m_damage.png"),
    "inferred_paths": lambda: outputs.inferred_paths("output", "m"),
    "write_inversion": lambda: write_an_inversion(tempfile.mkdtemp()),
}


def write_an_inversion(folder):
    mined = mined_panel()
    paths = outputs.inferred_paths(folder, "m")
    return outputs.write_inversion(paths, mined[0], inverted(mined))


def inverted(mined):
    """An inversion's result for the mined panel: its void, fitted exactly."""
    grid, _, void = mined
    w = grid.at_node["topographic__subsidence"]
    return VoidInversion(
        thickness=void, modelled=w, residuals=np.zeros_like(w), rms=0.0,
        smoothing=1e-4, smoothing_rule="given", chi_square=None,
        volume=float(void.sum()) * grid.dx * grid.dy, converged=True,
    )  # fmt: skip


def test_an_inversion_is_written_as_a_geotiff_and_a_netcdf_file(mined, tmp_path):
    found = inverted(mined)
    paths = outputs.inferred_paths(tmp_path, "m")
    before = plt.get_fignums()
    written = outputs.write_inversion(paths, mined[0], found, title="a test")
    assert plt.get_fignums() == before
    assert written == [paths["tif"], paths["nc"]]
    ds = xr.load_dataset(paths["nc"])
    np.testing.assert_array_equal(
        ds["void__thickness"].values.reshape(-1), found.thickness
    )
    assert ds.attrs["smoothing_rule"] == "given"


def test_every_public_function_is_known():
    check_known(outputs, RECIPES, HELPERS)


def test_helpers_draw_nothing():
    for name, call in HELPERS.items():
        before = plt.get_fignums()
        call()
        assert plt.get_fignums() == before, name


@pytest.mark.parametrize("name", sorted(RECIPES))
def test_every_plot_names_its_axes_with_units(name, far_mined, tmp_path, monkeypatch):
    for recipe in RECIPES[name]:
        figures = drawn(recipe, far_mined, tmp_path, monkeypatch)
        assert figures
        for fig in figures:
            check_look(fig)
        plt.close("all")
