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


# -- the components' API pages (docs/_ext/component_api.py) ------------------


def test_a_components_page_shows_its_constructor_not_landlabs_new():
    import component_api

    from landlab_subsidence import CoverSubsidence
    from landlab_subsidence import FiniteCellSubsidence

    signature = component_api.constructor_signature(FiniteCellSubsidence)
    assert signature.startswith("(grid, cell_height=None, subsidence_factor=1.0,")
    assert signature.endswith("slope_slip_coefficient=None, medium=None)")
    assert "args" not in signature and "self" not in signature
    # the Parameters of __init__ join the class's docstring only where the
    # class has none of its own (numpydoc refuses a section twice)
    assert component_api._has_parameters(CoverSubsidence.__doc__.splitlines())
    assert not component_api._has_parameters(FiniteCellSubsidence.__doc__.splitlines())
    init = component_api.init_docstring_lines(FiniteCellSubsidence)
    assert init[:2] == ["Parameters", "----------"]


def test_the_fields_table_is_a_table_of_every_field():
    import component_api
    from docutils.core import publish_doctree
    from docutils.nodes import bullet_list
    from docutils.nodes import row
    from docutils.nodes import table

    from landlab_subsidence import FiniteCellSubsidence

    text = "\n".join(component_api.fields_table(FiniteCellSubsidence))
    # the rubric and list-table are Sphinx's and docutils': render the table
    doctree = publish_doctree(
        text.split("\n", 2)[2], settings_overrides={"report_level": 2, "halt_level": 2}
    )
    (found,) = list(doctree.findall(table))
    rows = list(found.findall(row))
    assert len(rows) == 1 + len(FiniteCellSubsidence._info)
    cells = [[c.astext() for c in r.children] for r in rows]
    assert cells[0][0] == "field" and cells[0][-1] == "description"
    assert [c[0] for c in cells[1:]] == list(FiniteCellSubsidence._info)
    tilt = cells[1 + list(FiniteCellSubsidence._info).index("topographic__tilt")]
    # a unit "-" is the text "-", not a bullet list
    assert tilt[4] == "-" and not list(found.findall(bullet_list))


# -- the site's style sheet (docs/_static/site.css) ---------------------------


def _css_rules(text):
    """{selector: {property: value}} of a plain style sheet (no @-rules)."""
    import re

    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    rules = {}
    for selectors, body in re.findall(r"([^{}]+)\{([^}]*)\}", text):
        declarations = dict(
            (k.strip(), v.strip())
            for k, v in (d.split(":", 1) for d in body.split(";") if d.strip())
        )
        for selector in selectors.split(","):
            rules.setdefault(" ".join(selector.split()), {}).update(declarations)
    return rules


def test_the_site_wraps_tables_and_code_at_a_laptops_width():
    import ast

    # conf.py is read, not imported (importing it stands in for __main__)
    conf = ast.parse((DOCS / "conf.py").read_text())
    values = {
        target.id: node.value
        for node in conf.body
        if isinstance(node, ast.Assign)
        for target in node.targets
        if isinstance(target, ast.Name)
    }
    assert ast.literal_eval(values["html_css_files"]) == ["site.css"]
    assert ast.literal_eval(values["html_static_path"]) == ["_static"]
    rules = _css_rules((DOCS / "_static" / "site.css").read_text())
    # the name and description columns may break a word, keeping a width
    for column in ("first-child", "last-child"):
        cell = rules[f"table.docutils td:{column}"]
        assert cell["overflow-wrap"] == "anywhere" and cell["min-width"] == "10em"
        assert rules[f"table.docutils td:{column} span.pre"]["white-space"] == "normal"
    for block in ("div.highlight pre", "div.cell_output pre"):
        assert rules[block]["white-space"] == "pre-wrap"
