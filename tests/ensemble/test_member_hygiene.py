"""An ensemble's members name the scenario's file, read its folder's files,
and leave nothing in ``$TMPDIR`` (issue 21).

A member's error named ``<scenario>`` (its scenario was validated as a
dict), and a plan named relative to the scenario's file was looked for in
the current directory; a worker killed while it ran a member left its
temporary folder, with a partial NetCDF file, in ``$TMPDIR``. None of these
start a cluster: the members are validated, or run, in this process.
"""

import subprocess
import sys

import pytest
from fuzz_support import plan_feature
from fuzz_support import plan_text
from fuzz_support import small_plan
from scenario_support import small
from scenario_support import write

from landlab_subsidence.ensemble import member_scenario
from landlab_subsidence.ensemble import run_ensemble
from landlab_subsidence.ensemble.run import MEMBER_PREFIX
from landlab_subsidence.ensemble.run import _run_member
from landlab_subsidence.ensemble.run import remove_members_left
from landlab_subsidence.scenario import ScenarioError


def test_a_members_error_names_the_scenario_file(tmp_path):
    path = write(tmp_path, small(), "panel.toml")
    with pytest.raises(ScenarioError) as err:
        member_scenario(path, {"subsidence.cell_height": -1.0})
    assert str(err.value) == (
        "panel.toml: [subsidence] cell_height must be a positive finite number, "
        "got -1.0"
    )


def test_every_member_failing_names_the_scenario_file(tmp_path):
    path = write(tmp_path, small(), "panel.toml")
    members = [{"time.dt": -1.0}, {"subsidence.cell_height": "high"}]
    with pytest.raises(RuntimeError) as err:
        with pytest.warns(RuntimeWarning, match="panel.toml"):
            run_ensemble(path, members)
    message = str(err.value)
    assert message.count("ScenarioError: panel.toml: [") == 2, message
    assert "<scenario>" not in message


def test_a_members_plan_is_read_from_the_scenario_folder(tmp_path, monkeypatch):
    (tmp_path / "plan.geojson").write_bytes(plan_text([plan_feature()]))
    path = write(tmp_path, small_plan(), "planned.toml")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    scenario = member_scenario(path, {"sources.plan.start": 1.5})
    assert scenario.name == "planned.toml"
    assert scenario.folder == tmp_path
    (source,) = scenario.spec["sources"].values()
    assert source["start"] == 1.5 and source["advance_rate"] == 60.0


def gone_pid():
    done = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)  # fmt: skip
    return int(done.stdout)


def test_a_killed_workers_folder_is_removed_a_live_ones_kept(tmp_path):
    dead = tmp_path / f"{MEMBER_PREFIX}{gone_pid()}-abc"
    live = tmp_path / f"{MEMBER_PREFIX}{__import__('os').getpid()}-def"
    other = tmp_path / "someone-else"
    for folder in (dead, live, other):
        folder.mkdir()
        (folder / "run.nc").write_bytes(b"CDF\x02 partial")
    assert remove_members_left(tmp_path) == [dead]
    assert not dead.exists() and live.exists() and other.exists()


def test_a_member_run_removes_a_killed_workers_folder(tmp_path, monkeypatch):
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    monkeypatch.setattr("tempfile.tempdir", None)  # $TMPDIR read again
    dead = tmp_path / f"{MEMBER_PREFIX}{gone_pid()}-abc"
    dead.mkdir()
    (dead / "small.nc").write_bytes(b"CDF\x02 partial")
    ds = _run_member(member_scenario(small(time__steps=2), {}), "final")
    assert float(ds["time"]) == 2.0
    assert list(tmp_path.iterdir()) == []  # the dead worker's, and its own, gone
