"""Ensembles on a LocalCluster of two worker processes on loopback."""

import json

import numpy as np
import pytest
import xarray as xr
from scenario_support import small
from scenario_support import toml_text

from landlab_subsidence import cli
from landlab_subsidence.ensemble import member_scenario
from landlab_subsidence.ensemble import run_ensemble
from landlab_subsidence.scenario import run_scenario

MEMBERS = [
    {},
    {"subsidence.cell_height": 5.0},
    {"subsidence": {"subsidence_factor": 0.7}, "sources.p1.end": 4.0},
]


@pytest.fixture
def client(dask_client):
    return dask_client


def serial(spec, overrides, tmp_path, frames="final"):
    # the members' runs one after another into one folder
    ds = run_scenario(member_scenario(spec, overrides), output=tmp_path, overwrite=True)
    return ds.isel(time=-1) if frames == "final" else ds


def assert_member_is_the_serial_run(ensemble, member, expected):
    got = ensemble.sel(member=member)
    for name, variable in expected.data_vars.items():
        values = got[name].values
        if "time" in got[name].dims:
            # aligned on the union of the members' output times
            values = got[name].sel(time=expected.time).values
        assert np.array_equal(values, variable.values), name
    if "time" not in got.dims:
        assert float(got["time"]) == float(expected["time"])


def test_members_equal_their_serial_runs_exactly(client, tmp_path):
    ensemble = run_ensemble(small(), MEMBERS, client=client, percentiles=(10, 50, 90))
    assert ensemble.sizes["member"] == 3
    assert list(ensemble["error"].values) == ["", "", ""]
    for i, overrides in enumerate(MEMBERS):
        expected = serial(small(), overrides, tmp_path)
        assert_member_is_the_serial_run(ensemble, i, expected)
    # the overrides as coordinates, nested tables as dotted keys
    assert np.isnan(ensemble["subsidence.cell_height"].values[0])
    assert ensemble["subsidence.cell_height"].values[1] == 5.0
    assert ensemble["subsidence.subsidence_factor"].values[2] == 0.7
    assert json.loads(ensemble["overrides"].values[2]) == {
        "subsidence.subsidence_factor": 0.7,
        "sources.p1.end": 4.0,
    }
    # the summaries are the members' statistics at every node
    w = ensemble["topographic__subsidence"].values
    assert np.array_equal(ensemble["subsidence_mean"].values, w.mean(axis=0))
    assert np.array_equal(
        ensemble["subsidence_percentile"].values,
        np.percentile(w, [10, 50, 90], axis=0),
    )
    category = ensemble["subsidence__damage_category"].values
    for c in range(6):
        assert np.array_equal(
            ensemble["damage_probability"].isel(category=c).values,
            (category == c).mean(axis=0),
        )
    assert list(ensemble["category"].values) == ["0", "I", "II", "III", "IV", "V"]


def test_a_failed_member_is_reported_and_the_others_kept(client, tmp_path):
    members = [
        {"subsidence.cell_height": 5.0},
        # valid, but its panel lies off the grid: it fails in its worker
        {"sources.p1.x": [5000.0, 6000.0]},
        # not a valid scenario: it fails before it is submitted
        {"sources.p1.start": -1.0, "subsidence.subsidence_factor": 2.0},
        {},
    ]
    with pytest.warns(RuntimeWarning) as caught:
        ensemble = run_ensemble(small(), members, client=client)
    messages = [str(w.message) for w in caught]
    assert any("member 1" in m and "6000.0" in m and "outside" in m for m in messages)
    assert any("member 2" in m and "subsidence_factor" in m for m in messages)
    errors = ensemble["error"].values
    assert errors[0] == errors[3] == ""
    assert "ScenarioError" in errors[1] and "outside the grid" in errors[1]
    assert "ScenarioError" in errors[2] and "subsidence_factor" in errors[2]
    assert np.all(np.isnan(ensemble["topographic__subsidence"].sel(member=[1, 2])))
    for i in (0, 3):
        assert_member_is_the_serial_run(
            ensemble, i, serial(small(), members[i], tmp_path)
        )
    # the summaries are over the members that ran
    w = ensemble["topographic__subsidence"].sel(member=[0, 3]).values
    assert np.array_equal(ensemble["subsidence_mean"].values, w.mean(axis=0))
    assert ensemble.attrs["failed_members"] == 2


def test_every_frame_kept_and_other_output_times_aligned(client, tmp_path):
    members = [{}, {"time.steps": 3}]
    ensemble = run_ensemble(small(), members, client=client, frames="all")
    for i, overrides in enumerate(members):
        expected = serial(small(), overrides, tmp_path, frames="all")
        assert_member_is_the_serial_run(ensemble, i, expected)
    short = ensemble["topographic__subsidence"].sel(member=1, time=5.0)
    assert np.all(np.isnan(short))


def test_every_member_failing_is_an_error(client):
    with (
        pytest.raises(RuntimeError, match="every member of the ensemble failed"),
        pytest.warns(RuntimeWarning),
    ):
        run_ensemble(small(), [{"subsidence.cell_height": -1.0}], client=client)


@pytest.mark.parametrize(
    "members, kwargs, error, match",
    [
        ({"subsidence.cell_height": 5.0}, {}, TypeError, "members must be a list"),
        ([], {}, ValueError, "members is empty"),
        ([5.0], {}, TypeError, r"members\[0\] must be a mapping"),
        ([{"subsidence..cell_height": 1}], {}, ValueError, "not a dotted key"),
        ([{}, {"time.dt.x": 1}], {}, ValueError, r"members\[1\]: override 'time.dt.x'"),
        ([{}], {"percentiles": [50, 120]}, ValueError, "percentiles must be numbers"),
        ([{}], {"frames": "some"}, ValueError, "frames must be 'final' or 'all'"),
        ([{}], {"client": 3}, TypeError, "client must be a distributed.Client"),
    ],
)
def test_bad_input_is_named_before_anything_runs(members, kwargs, error, match):
    with pytest.raises(error, match=match):
        run_ensemble(small(), members, **kwargs)


def test_cli_ensemble_on_an_existing_cluster(client, tmp_path, capsys):
    scenario = tmp_path / "small.toml"
    scenario.write_text(toml_text(small()))
    members = tmp_path / "members.toml"
    members.write_text(
        "[sample]\nrule = \"latin_hypercube\"\nsize = 3\nseed = 4\n"
        "[sample.ranges]\n\"subsidence.subsidence_factor\" = [0.6, 0.9]\n"
    )
    out = tmp_path / "ensemble.nc"
    address = client.scheduler.address
    status = cli.main(
        ["ensemble", str(scenario), str(members), "--scheduler", address,
         "--output", str(out)]
    )  # fmt: skip
    assert status == 0
    printed = capsys.readouterr().out
    assert "3 members, 3 ran" in printed and str(out) in printed
    ensemble = xr.load_dataset(out)
    q = ensemble["subsidence.subsidence_factor"].values
    # a Latin hypercube: one member in each third of the range
    assert sorted(np.floor((q - 0.6) / 0.1).astype(int)) == [0, 1, 2]
    for i in range(3):
        overrides = {"subsidence.subsidence_factor": float(q[i])}
        expected = serial(str(scenario), overrides, tmp_path)
        assert_member_is_the_serial_run(ensemble, i, expected)
    assert ensemble["damage_probability"].sum("category").values == pytest.approx(1.0)


def test_cli_ensemble_reports_bad_members_file(tmp_path, capsys):
    scenario = tmp_path / "small.toml"
    scenario.write_text(toml_text(small()))
    members = tmp_path / "members.toml"
    members.write_text(
        '[sample]\nrule = "grid"\nsize = 3\n[sample.ranges]\na.b = [1]\n'
    )
    status = cli.main(["ensemble", str(scenario), str(members)])
    assert status == 2
    assert "members.toml: the grid rule takes neither size nor seed" in (
        capsys.readouterr().err
    )
