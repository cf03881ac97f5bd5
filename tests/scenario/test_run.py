"""Tests of the scenario runner's progress bar (scenario/run.py)."""

import importlib.util
import sys
import types
import warnings

import pytest
import tqdm.notebook
import tqdm.std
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
