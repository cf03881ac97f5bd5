"""Tests of the BMI of FiniteCellSubsidence, with CSDMS's bmi-tester among them."""

import math
import os
import pathlib
import shutil
import subprocess
import sys

import bmi_tester
import bmipy
import numpy as np
import pytest
from landlab import create_grid
from landlab.core import load_params
from numpy.testing import assert_array_equal

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.bmi import SAMPLE_CONFIG
from landlab_subsidence.bmi import VOID_INPUTS
from landlab_subsidence.bmi import BmiError
from landlab_subsidence.bmi import BmiNameError
from landlab_subsidence.bmi import BmiValueError
from landlab_subsidence.bmi import FiniteCellSubsidenceBmi

ENTRY_POINT = "landlab_subsidence.bmi:FiniteCellSubsidenceBmi"
OUTPUTS = (
    "topographic__elevation",
    "topographic__subsidence",
    "topographic__subsidence_increment",
    "topographic__horizontal_displacement_x",
    "topographic__horizontal_displacement_y",
)


def initialized(config=SAMPLE_CONFIG):
    model = FiniteCellSubsidenceBmi()
    model.initialize(str(config))
    return model


def value(model, name):
    return model.get_value(name, np.empty(model.get_grid_size(0)))


def panel(model):
    """Nodes of a 5 x 3 panel in the middle of the sample grid."""
    grid = model._base.grid
    return (np.abs(grid.x_of_node - 150.0) <= 20.0) & (
        np.abs(grid.y_of_node - 100.0) <= 10.0
    )


def test_sample_config_ships_with_the_package():
    assert SAMPLE_CONFIG.is_file()
    assert SAMPLE_CONFIG.parent.name == "data"
    config = load_params(str(SAMPLE_CONFIG))
    assert set(config) == {"grid", "clock", "finite_cell_subsidence"}


def test_bmi_tester_units_checks_are_active():
    # bmi-tester silently skips its unit checks when it cannot import
    # gimli.units (as with gimli-units 0.4); this keeps them running
    from bmi_tester.api import WITH_GIMLI_UNITS

    assert WITH_GIMLI_UNITS


def test_bmi_tester_passes_all_stages(tmp_path):
    bmi_test = pathlib.Path(sys.executable).parent / "bmi-test"
    assert bmi_test.is_file(), f"bmi-test is not installed next to {sys.executable}"
    stage = tmp_path / "stage"
    stage.mkdir()
    shutil.copy(SAMPLE_CONFIG, stage / SAMPLE_CONFIG.name)
    # bmi-tester runs pytest on its own test files; an empty ini keeps this
    # project's pytest options and conftest out of that run
    ini = tmp_path / "pytest.ini"
    ini.write_text("[pytest]\n")
    env = dict(os.environ)
    env["PYTEST_ADDOPTS"] = f"-c {ini} --rootdir={tmp_path} -p no:cacheprovider -ra"
    result = subprocess.run(
        [
            str(bmi_test),
            ENTRY_POINT,
            f"--config-file={SAMPLE_CONFIG.name}",
            f"--root-dir={stage}",
        ],
        cwd=stage,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    report = result.stdout + result.stderr
    assert result.returncode == 0, report
    assert "All tests passed" in report, report
    # the bootstrap stage and each numbered stage end in a summary of their own
    tests = pathlib.Path(bmi_tester.__file__).parent
    stages = 1 + len(list((tests / "_tests").glob("stage_*")))
    assert stages >= 4  # bmi-tester 0.5.10: bootstrap, stages 1, 2, 3
    summaries = [line for line in result.stdout.splitlines() if " in " in line]
    summaries = [
        line for line in summaries if line.startswith("=") and "passed" in line
    ]
    assert len(summaries) == stages, report
    assert not any("failed" in line or "error" in line for line in summaries), report
    # the unit checks ran rather than being skipped
    assert "gimli.units is not installed" not in report


def test_is_a_bmi_with_the_void_inputs():
    model = initialized()
    assert isinstance(model, bmipy.Bmi)
    names = model.get_input_var_names()
    assert isinstance(names, tuple)
    assert set(VOID_INPUTS) <= set(names)
    assert "topographic__elevation" in names
    assert not set(VOID_INPUTS) & set(model.get_output_var_names())
    assert model.get_input_var_name_count() == len(names)
    assert model.get_output_var_name_count() == len(model.get_output_var_names())
    for name in VOID_INPUTS:
        assert model.get_var_location(name) == "node"
        assert model.get_var_grid(name) == 0
        assert model.get_var_type(name) == "float64"
        assert model.get_var_nbytes(name) == 8 * model.get_grid_size(0)
    assert model.get_var_units("void__opening_rate") == "m/yr"
    assert model.get_var_units("void__roof_elevation") == "m"


def test_initialize_creates_missing_void_fields_with_no_void_open():
    model = initialized()
    assert_array_equal(value(model, "void__opening_rate"), 0.0)
    assert np.all(np.isnan(value(model, "void__roof_elevation")))
    model.update()
    assert_array_equal(value(model, "topographic__subsidence"), 0.0)


def test_initialize_keeps_void_fields_the_config_creates(tmp_path):
    config = SAMPLE_CONFIG.read_text().replace(
        "          # void__opening_rate",
        "          void__opening_rate:\n"
        "            constant:\n"
        "              - value: 0.25\n"
        "          void__roof_elevation:\n"
        "            constant:\n"
        "              - value: 50.0\n"
        "          # void__opening_rate",
    )
    path = tmp_path / "config.yaml"
    path.write_text(config)
    model = initialized(path)
    assert_array_equal(value(model, "void__opening_rate"), 0.25)
    assert_array_equal(value(model, "void__roof_elevation"), 50.0)
    model.update()
    budget = model._base.volume_budget
    area = model.get_grid_size(0) * 100.0
    assert budget["void"] == pytest.approx(0.25 * area, rel=1e-14)


def test_set_value_writes_the_void_inputs():
    model = initialized()
    n = model.get_grid_size(0)
    rate = np.linspace(0.0, 1.0, n)
    model.set_value("void__opening_rate", rate)
    assert_array_equal(value(model, "void__opening_rate"), rate)
    assert_array_equal(model._base.grid.at_node["void__opening_rate"], rate)
    # a (rows, columns) array is taken in row-major node order
    shape = model.get_grid_shape(0, np.empty(2, dtype=int))
    roof = np.arange(n, dtype=float).reshape(shape)
    model.set_value("void__roof_elevation", roof)
    assert_array_equal(value(model, "void__roof_elevation"), roof.reshape(-1))


def test_set_value_refuses_an_output_only_variable():
    model = initialized()
    with pytest.raises(KeyError, match="topographic__subsidence is not an input"):
        model.set_value("topographic__subsidence", np.ones(model.get_grid_size(0)))
    assert_array_equal(value(model, "topographic__subsidence"), 0.0)


def test_driven_run_matches_the_same_run_done_directly():
    # through the BMI: a panel opens for two years, then stops
    model = initialized()
    inside = panel(model)
    z0 = value(model, "topographic__elevation")
    rate = np.where(inside, 0.8, 0.0)
    roof = np.where(inside, z0 - 60.0, np.nan)
    model.set_value("void__roof_elevation", roof)
    for step in range(5):
        model.set_value("void__opening_rate", rate if step < 2 else 0.0 * rate)
        model.update()
    assert model.get_current_time() == 5.0
    through_bmi = {name: value(model, name) for name in OUTPUTS}

    # directly, from the same configuration
    config = load_params(str(SAMPLE_CONFIG))
    grid = create_grid(str(SAMPLE_CONFIG), section="grid")
    sub = FiniteCellSubsidence(grid, **config["finite_cell_subsidence"])
    grid.add_field("void__roof_elevation", roof.copy(), at="node")
    grid.add_zeros("void__opening_rate", at="node")
    for step in range(5):
        grid.at_node["void__opening_rate"][:] = rate if step < 2 else 0.0
        sub.run_one_step(config["clock"]["step"])

    assert through_bmi["topographic__subsidence"].max() > 0.5
    assert np.any(through_bmi["topographic__horizontal_displacement_x"] != 0.0)
    for name in OUTPUTS:
        assert_array_equal(through_bmi[name], grid.at_node[name], err_msg=name)
    assert model._base.volume_budget == sub.volume_budget
    # two years of 0.8 m over the panel's 15 nodes of 100 m2
    assert sub.volume_budget["void"] == pytest.approx(2 * 0.8 * 15 * 100.0, rel=1e-14)


def test_rate_without_a_roof_is_refused_and_nothing_is_lost():
    model = initialized()
    mid = model.get_grid_size(0) // 2
    model.set_value_at_indices("void__opening_rate", [mid], np.array([1.0]))
    with pytest.raises(ValueError, match="void__roof_elevation"):
        model.update()
    assert model.get_current_time() == 0.0
    assert_array_equal(value(model, "topographic__subsidence"), 0.0)
    assert value(model, "void__opening_rate")[mid] == 1.0
    z = value(model, "topographic__elevation")
    model.set_value_at_indices("void__roof_elevation", [mid], z[[mid]] - 20.0)
    model.update()
    assert model.get_current_time() == 1.0
    assert model._base.volume_budget["void"] == pytest.approx(100.0, rel=1e-14)


def test_update_until_steps_the_clock_and_the_component():
    model = initialized()
    mid = model.get_grid_size(0) // 2
    z = value(model, "topographic__elevation")
    model.set_value_at_indices("void__opening_rate", [mid], np.array([1.0]))
    model.set_value_at_indices("void__roof_elevation", [mid], z[[mid]] - 20.0)
    model.update_until(2.5)
    assert model.get_current_time() == pytest.approx(2.5, abs=1e-12)
    # 2.5 years of 1 m over one node's 100 m2
    assert model._base.volume_budget["void"] == pytest.approx(250.0, rel=1e-13)


def test_update_past_the_end_time_is_refused_and_changes_nothing():
    model = FiniteCellSubsidenceBmi()
    model.initialize(str(SAMPLE_CONFIG))
    for _ in range(10):
        model.update()
    assert model.get_current_time() == model.get_end_time() == 10.0
    n = model.get_grid_size(0)
    before = model.get_value("topographic__elevation", np.empty(n))
    with pytest.raises(RuntimeError, match="would end after the end time 10.0"):
        model.update()
    assert model.get_current_time() == 10.0
    after = model.get_value("topographic__elevation", np.empty(n))
    np.testing.assert_array_equal(after, before)


def test_update_until_stops_exactly_at_the_time_asked():
    model = FiniteCellSubsidenceBmi()
    model.initialize(str(SAMPLE_CONFIG))
    n = model.get_grid_size(0)
    z = model.get_value("topographic__elevation", np.empty(n))
    model.set_value_at_indices("void__opening_rate", [n // 2], np.array([1.0]))
    model.set_value_at_indices("void__roof_elevation", [n // 2], z[[n // 2]] - 40.0)
    model.update_until(3.7)
    assert model.get_current_time() == 3.7
    # the void opened is the rate over the time run, fractional step included
    w = model.get_value("topographic__subsidence", np.empty(n))
    budget = model._base.volume_budget
    assert budget["void"] == pytest.approx(3.7 * 100.0, rel=1e-12)
    assert w.sum() > 0.0
    with pytest.raises(ValueError, match="after the end time 10.0"):
        model.update_until(20.0)
    with pytest.raises(ValueError, match="before the current time 3.7"):
        model.update_until(1.0)
    assert model.get_current_time() == 3.7
    model.update_until(10.0)
    assert model.get_current_time() == 10.0


def test_missing_or_malformed_configuration_is_named(tmp_path):
    model = FiniteCellSubsidenceBmi()
    with pytest.raises(FileNotFoundError, match="no such file 'missing.yaml'"):
        model.initialize("missing.yaml")
    broken = tmp_path / "broken.yaml"
    broken.write_text("grid: [unclosed\n")
    with pytest.raises(ValueError, match="broken.yaml"):
        model.initialize(str(broken))
    no_clock = tmp_path / "no_clock.yaml"
    text = SAMPLE_CONFIG.read_text()
    no_clock.write_text(text.split("clock:")[0])
    with pytest.raises(ValueError, match="no 'clock' section"):
        model.initialize(str(no_clock))


def test_documented_bmi_test_command_runs_from_the_repository_root():
    root = pathlib.Path(__file__).parents[1]
    readme = (root / "docs" / "guide" / "coupling.md").read_text()
    command = ".venv/bin/bmi-test " + readme.split(".venv/bin/bmi-test ", 1)[1]
    command = command.split("```", 1)[0]
    # as written, with the interpreter of this suite's environment
    command = command.replace(
        ".venv/bin/bmi-test", str(pathlib.Path(sys.executable).parent / "bmi-test")
    )
    result = subprocess.run(
        ["bash", "-c", command], cwd=root, capture_output=True, text=True, timeout=300
    )
    report = result.stdout + result.stderr
    assert result.returncode == 0, report
    assert "All tests passed" in report, report


# -- misuse: a clear BmiError naming what was wrong, and nothing changed -----------
@pytest.mark.parametrize(
    "call",
    [
        lambda m: m.update(),
        lambda m: m.update_until(1.0),
        lambda m: m.get_current_time(),
        lambda m: m.get_end_time(),
        lambda m: m.get_time_step(),
        lambda m: m.get_grid_size(0),
        lambda m: m.get_var_units("topographic__elevation"),
        lambda m: m.get_value("topographic__elevation", np.empty(3)),
        lambda m: m.set_value("void__opening_rate", np.zeros(3)),
        lambda m: m.finalize(),
    ],
)
def test_calls_before_initialize_are_refused(call):
    model = FiniteCellSubsidenceBmi()
    with pytest.raises(BmiError, match="not initialized; call initialize"):
        call(model)
    # the names need no model
    assert "void__opening_rate" in model.get_input_var_names()


@pytest.mark.parametrize(
    "old, new, message",
    [
        ("step: 1.0", "step: 0", "clock step must be positive, got 0.0"),
        ("step: 1.0", "step: -1.0", "clock step must be positive, got -1.0"),
        ("step: 1.0", "step: .nan", "clock step must be finite"),
        ("step: 1.0", "step: ten", "clock step must be a number, got 'ten'"),
        ("stop: 10.0", "stop: -5.0", r"clock stop \(-5.0\) must not be before start"),
        ("start: 0.0", "start: 20.0", r"clock stop \(10.0\) must not be before start"),
    ],
)
def test_a_bad_clock_is_refused_before_anything_is_made(tmp_path, old, new, message):
    text = SAMPLE_CONFIG.read_text()
    assert old in text
    path = tmp_path / "config.yaml"
    path.write_text(text.replace(old, new))
    model = FiniteCellSubsidenceBmi()
    with pytest.raises(BmiValueError, match=message) as err:
        model.initialize(str(path))
    assert isinstance(err.value, ValueError) and "config.yaml" in str(err.value)
    assert model._base is None and model._clock is None
    # a model already running keeps running on its own clock
    model = initialized()
    model.update()
    with pytest.raises(BmiValueError, match=message):
        model.initialize(str(path))
    assert model.get_current_time() == 1.0 and model.get_time_step() == 1.0


def test_an_unknown_variable_name_is_named():
    model = initialized()
    n = model.get_grid_size(0)
    for call in (
        lambda: model.get_value("no_such_field", np.empty(n)),
        lambda: model.get_var_units("no_such_field"),
        lambda: model.get_var_type("no_such_field"),
        lambda: model.get_value_ptr("no_such_field"),
        lambda: model.set_value("no_such_field", np.zeros(n)),
        lambda: model.set_value_at_indices("no_such_field", [0], np.zeros(1)),
    ):
        with pytest.raises(BmiNameError, match="unknown variable 'no_such_field'"):
            call()
    # a KeyError too (as Landlab's wrapper raised), its message not quoted
    with pytest.raises(KeyError) as err:
        model.get_var_grid("no_such_field")
    assert str(err.value).startswith("get_var_grid: unknown variable 'no_such_field'")


def test_a_destination_that_would_lose_values_is_refused():
    model = initialized()
    n = model.get_grid_size(0)
    dest = np.full(n, 7, dtype=np.int32)
    with pytest.raises(BmiValueError, match="dtype int32 cannot hold"):
        model.get_value("topographic__elevation", dest)
    assert_array_equal(dest, 7)
    with pytest.raises(BmiValueError, match="dtype int32 cannot hold"):
        model.get_value_at_indices("topographic__elevation", dest[:2], [0, 1])
    with pytest.raises(BmiValueError, match="must have 651 items"):
        model.get_value("topographic__elevation", np.empty(n - 1))
    # the integer flags fit in floats
    flags = model.get_value("boundary_condition_flag", np.empty(n))
    assert flags[0] == 1.0


@pytest.mark.parametrize("index", [-1, 651, 10**6])
def test_an_index_out_of_range_is_refused_not_wrapped(index):
    model = initialized()
    n = model.get_grid_size(0)
    assert n == 651
    with pytest.raises(BmiValueError, match=f"index {index} of void__opening_rate"):
        model.set_value_at_indices("void__opening_rate", [index], np.array([1.0]))
    assert_array_equal(value(model, "void__opening_rate"), 0.0)
    with pytest.raises(BmiValueError, match="out of range"):
        model.get_value_at_indices("void__opening_rate", np.empty(1), [index])
    with pytest.raises(BmiValueError, match="2 indices but 1 values"):
        model.set_value_at_indices("void__opening_rate", [0, 1], np.array([1.0]))
    with pytest.raises(BmiValueError, match="takes 651 values, got 3"):
        model.set_value("void__opening_rate", np.ones(3))
    assert_array_equal(value(model, "void__opening_rate"), 0.0)


def test_nothing_runs_after_finalize_until_initialized_again():
    model = initialized()
    model.update()
    model.finalize()
    model.finalize()  # twice is harmless
    for call in (
        model.update,
        lambda: model.update_until(2.0),
        lambda: model.set_value("void__opening_rate", np.zeros(651)),
        model.get_current_time,
    ):
        with pytest.raises(BmiError, match="the model is finalized"):
            call()
    model.initialize(str(SAMPLE_CONFIG))
    model.update()
    assert model.get_current_time() == 1.0


def test_update_frac_takes_a_fraction_of_a_step():
    model = initialized()
    for frac in (0.0, -0.5, 1.5, math.nan):
        with pytest.raises(BmiValueError, match="frac"):
            model.update_frac(frac)
    assert model.get_current_time() == 0.0
    model.update_frac(0.5)
    assert model.get_current_time() == 0.5 and model.get_time_step() == 1.0


def test_update_until_refuses_what_is_not_a_time():
    model = initialized()
    for then in (math.nan, math.inf, "5", None):
        with pytest.raises(BmiValueError, match="update_until: then must be"):
            model.update_until(then)
    assert model.get_current_time() == 0.0
    model.update_until(np.float64(2.0))
    model.update_until(3)
    assert model.get_current_time() == 3.0
    model.update_until(10.0)
    with pytest.raises(BmiError, match="would end after the end time") as err:
        model.update()
    assert isinstance(err.value, RuntimeError)
