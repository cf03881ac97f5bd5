"""Tests of the scenario runner (scenario/run.py): its progress bar, its Ctrl-C."""

import importlib.util
import os
import signal
import sys
import types
import warnings

import pytest
import tqdm.notebook
import tqdm.std
import xarray as xr
from scenario_support import small

from landlab_subsidence.progress import bar_class
from landlab_subsidence.scenario import run as run_module
from landlab_subsidence.scenario import run_scenario


class Clock:
    """A clock for tqdm that moves only when told to."""

    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


@pytest.fixture
def clock(monkeypatch):
    clock = Clock()
    # tqdm reads the time through tqdm.std.time; no monitor thread
    monkeypatch.setattr(tqdm.std, "time", clock)
    monkeypatch.setattr(tqdm.std.tqdm, "monitor_interval", 0)
    return clock


def live_bar():
    (bar,) = list(tqdm.std.tqdm._instances)
    return bar


def test_the_bar_clock_starts_after_the_kernels_load(
    clock, monkeypatch, capsys, tmp_path
):
    events = []

    def slow_load():
        # as the first load in a process (or a compilation) would be
        events.append("load")
        clock.now += 100.0

    seen = []

    def one_second_steps(model, step):
        events.append(step)
        clock.now += 1.0
        bar = live_bar()
        seen.append((bar.n, bar.format_dict["elapsed"]))

    monkeypatch.setattr(run_module, "warm_up", slow_load)
    run_scenario(
        small(), output=tmp_path, progress=True, callback=one_second_steps
    )
    assert events == ["load", 1, 2, 3, 4, 5, 6]
    # at step k, k - 1 steps are counted and k seconds have gone by: the
    # 100 s load is not in the bar's time, so its rate is a step's own
    assert seen == [(k - 1, float(k)) for k in range(1, 7)]
    assert "6/6" in capsys.readouterr().err


def test_no_progress_no_load(monkeypatch, tmp_path):
    loads = []
    monkeypatch.setattr(run_module, "warm_up", lambda: loads.append(1))
    run_scenario(small(), output=tmp_path, progress=False)
    assert loads == []


@pytest.fixture
def kernel(monkeypatch):
    """Look like a Jupyter kernel, as tqdm.auto tells one."""
    monkeypatch.setitem(
        sys.modules, "ipykernel.zmqshell", types.ModuleType("ipykernel.zmqshell")
    )


def widgets(monkeypatch, present):
    real = importlib.util.find_spec

    def find_spec(name, *args, **kwargs):
        if name == "ipywidgets":
            return object() if present else None
        return real(name, *args, **kwargs)

    monkeypatch.setattr(importlib.util, "find_spec", find_spec)


@pytest.mark.parametrize("present", [True, False])
def test_a_plain_terminal_gets_the_text_bar(monkeypatch, present):
    monkeypatch.delitem(sys.modules, "ipykernel.zmqshell", raising=False)
    widgets(monkeypatch, present)
    assert bar_class() is tqdm.std.tqdm


def test_a_kernel_with_ipywidgets_gets_the_widget(monkeypatch, kernel):
    widgets(monkeypatch, True)
    assert bar_class() is tqdm.notebook.tqdm


def test_a_kernel_without_ipywidgets_gets_the_text_bar_and_no_warning(
    monkeypatch, kernel, tmp_path, capsys
):
    widgets(monkeypatch, False)
    assert bar_class() is tqdm.std.tqdm
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run_scenario(small(), output=tmp_path, progress=True)
    assert [w for w in caught if issubclass(w.category, tqdm.std.TqdmWarning)] == []
    assert "6/6" in capsys.readouterr().err


@pytest.fixture
def python_sigint():
    # Python's own SIGINT handler, as in a command's main thread
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def test_a_ctrl_c_a_library_swallowed_stops_the_run_at_the_next_step(
    tmp_path, python_sigint
):
    steps = []

    def swallowing(model, step):
        steps.append(step)
        if step == 3:
            try:
                os.kill(os.getpid(), signal.SIGINT)
            except KeyboardInterrupt:
                pass  # as C code that clears what it called raised

    with pytest.raises(KeyboardInterrupt):
        run_scenario(small(), output=tmp_path, callback=swallowing)
    # step 3 made its frame, step 4 was not begun
    assert steps == [1, 2, 3]
    assert xr.load_dataset(tmp_path / "small.nc").sizes["time"] == 4
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    # and the run resumes from it to the file of a run that went through
    resumed = run_scenario(small(), output=tmp_path, resume=True)
    whole = run_scenario(small(), output=tmp_path / "whole")
    assert resumed.identical(whole)


def test_a_run_told_to_ignore_sigint_still_ignores_it(tmp_path):
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:

        def interrupt(model, step):
            if step == 2:
                os.kill(os.getpid(), signal.SIGINT)

        ds = run_scenario(small(), output=tmp_path, callback=interrupt)
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)
    assert ds.sizes["time"] == 7
