"""Tests of the documentation's own extensions (docs/_ext), without Sphinx."""

import pathlib
import sys

import pytest

DOCS = pathlib.Path(__file__).resolve().parents[2] / "docs"
sys.path.insert(0, str(DOCS / "_ext"))

import inventories  # noqa: E402
import scenario_reference  # noqa: E402
from pydantic import BaseModel  # noqa: E402

from landlab_subsidence.scenario import schema  # noqa: E402


def models(root):
    """Every model reachable from ``root`` through its fields' annotations."""
    found, todo = [], [root]
    while todo:
        model = todo.pop()
        if model in found:
            continue
        found.append(model)
        for field in model.model_fields.values():
            todo += scenario_reference._models_of(field.annotation)
    return found


def test_the_scenario_reference_names_every_key_of_every_table():
    text = scenario_reference.reference_markdown()
    reached = models(schema._Scenario) + [schema._Plan]
    assert schema._Longwall in reached and schema._Plane in reached
    for model in reached:
        for key, field in model.model_fields.items():
            if scenario_reference._is_table(field.annotation):
                continue  # a table of its own: its section, not a row
            if scenario_reference._is_dict(field.annotation):
                continue
            assert f"| `{key}` |" in text, (model.__name__, key)


def test_the_scenario_reference_follows_the_models():
    # a default or a bound changed in the schema changes the page
    rows = {
        (t["name"], t["selector"]): dict((k, (a, d)) for k, a, d in t["keys"])
        for t in scenario_reference.tables()
    }
    assert rows[("time", None)]["dt"] == ("number (> 0)", "required")
    assert rows[("output", None)]["every"] == ("integer (>= 1)", "1")
    default = schema._Output.model_fields["folder"].default
    assert rows[("output", None)]["folder"][1] == f'"{default}"'
    kinds = [s for (name, s) in rows if name == "sources.NAME"]
    assert 'type = "longwall"' in kinds and "file = ... (a GIS layer)" in kinds


class _Small(BaseModel):
    flag: bool = True
    size: int


def test_tables_of_a_small_model():
    (table,) = scenario_reference.tables(_Small)
    assert table["keys"] == [
        ("flag", "true or false", "true"),
        ("size", "integer", "required"),
    ]


def test_the_inventories_are_readable_and_hold_their_objects(tmp_path):
    sphobjinv = pytest.importorskip("sphobjinv")
    mapping = inventories.write_inventories(tmp_path)
    assert set(mapping) == set(inventories.OBJECTS)
    for project, (root, path) in mapping.items():
        assert root.startswith("https://") and root.endswith("/")
        inventory = sphobjinv.Inventory(path)
        names = {obj.name for obj in inventory.objects}
        assert names == {name for name, _, _ in inventories.OBJECTS[project][1]}
