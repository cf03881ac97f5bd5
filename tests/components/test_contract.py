"""Landlab's component contract, asserted of every component the package ships.

What Landlab's own suite asserts of its built-in components, asserted here of
ours (found by walking the package, so components added later are covered):
``_unit_agnostic`` is a bool; each ``_info`` entry has exactly the keys
Landlab reads, with valid values; on a zero-filled 10 x 10 raster the
component constructs with its defaults and creates every required output with
the declared dtype; a field name that Landlab's components also use keeps
Landlab's doc string, units and location; ``_cite_as`` is valid BibTeX that a
BibTeX style can render. Parameters can also come from a YAML file through
``Component.from_path``.
"""

import pathlib

import numpy as np
import pytest
from landlab import RasterModelGrid
from landlab.components import COMPONENTS as LANDLAB_COMPONENTS
from pybtex.database import parse_string
from pybtex.style.formatting.plain import Style
from readme_reference import shipped_components

from landlab_subsidence import FiniteCellSubsidence

INFO_KEYS = {"dtype", "intent", "optional", "units", "mapping", "doc"}
LOCATIONS = {"grid", "node", "link", "patch", "corner", "face", "cell"}
INTENTS = {"in", "out", "inout"}
DATA = pathlib.Path(__file__).parents[1] / "data"

OURS = shipped_components()


def check_bibtex(text):
    """Parse BibTeX strictly and render it with the plain style; return the keys.

    pybtex raises on a syntax error or a repeated key, and its plain style
    (BibTeX's ``plain.bst``) on an entry that lacks a field its type
    requires. Text outside ``@type{...}`` is a comment to BibTeX, so text
    with no entry at all parses: that is refused here.
    """
    data = parse_string(text, "bibtex")
    if not data.entries:
        raise ValueError("no BibTeX entry")
    rendered = list(Style().format_entries(data.entries.values()))
    assert all(entry.text.render_as("text").strip() for entry in rendered)
    return list(data.entries)


# Parameters a component cannot do without (Landlab's own suite builds its
# components with defaults only; a block to drop has no sensible default).
REQUIRED_ARGUMENTS = {"BedrockDrop": {"x": (2.0, 6.0), "y": (2.0, 6.0)}}


def zero_raster(cls):
    """A 10 x 10 raster with every input field of ``cls`` there, all zeros."""
    grid = RasterModelGrid((10, 10))
    for name, meta in cls._info.items():
        if "in" in meta["intent"]:
            if meta["mapping"] == "grid":
                grid.at_grid[name] = np.zeros((), dtype=meta["dtype"])
            else:
                grid.add_zeros(name, at=meta["mapping"], dtype=meta["dtype"])
    return grid


def test_discovery_finds_the_shipped_components():
    assert FiniteCellSubsidence in OURS
    assert all(cls.__module__.startswith("landlab_subsidence.") for cls in OURS)


@pytest.mark.parametrize("cls", OURS, ids=lambda cls: cls.__name__)
def test_unit_agnostic_is_a_bool(cls):
    assert type(cls._unit_agnostic) is bool


@pytest.mark.parametrize("cls", OURS, ids=lambda cls: cls.__name__)
def test_name_is_the_class_name(cls):
    assert cls.name == cls.__name__


@pytest.mark.parametrize("cls", OURS, ids=lambda cls: cls.__name__)
def test_info_entries_have_exactly_landlabs_keys_with_valid_values(cls):
    assert cls._info, f"{cls.__name__} declares no fields"
    for name, meta in cls._info.items():
        assert set(meta) == INFO_KEYS, f"{cls.__name__}: {name}"
        np.dtype(meta["dtype"])  # raises TypeError if not a dtype
        assert meta["intent"] in INTENTS, f"{cls.__name__}: {name}"
        assert type(meta["optional"]) is bool, f"{cls.__name__}: {name}"
        assert isinstance(meta["units"], str), f"{cls.__name__}: {name}"
        assert meta["mapping"] in LOCATIONS, f"{cls.__name__}: {name}"
        assert isinstance(meta["doc"], str) and meta["doc"].strip()
        # Landlab's names are object__quantity
        assert "__" in name.strip("_"), f"{cls.__name__}: {name}"


@pytest.mark.parametrize("cls", OURS, ids=lambda cls: cls.__name__)
def test_required_outputs_created_on_a_zero_raster(cls):
    grid = zero_raster(cls)
    cls(grid, **REQUIRED_ARGUMENTS.get(cls.__name__, {}))
    for name, meta in cls._info.items():
        if "out" in meta["intent"] and not meta["optional"]:
            assert name in grid[meta["mapping"]], f"{cls.__name__}: no {name}"
            field = grid[meta["mapping"]][name]
            assert field.dtype == np.dtype(meta["dtype"]), f"{cls.__name__}: {name}"
            assert field.size == grid.number_of_elements(meta["mapping"])


def test_zero_raster_has_the_inputs_and_no_outputs():
    grid = zero_raster(FiniteCellSubsidence)
    assert set(grid.at_node) == {
        "topographic__elevation",
        "void__opening_rate",
        "void__roof_elevation",
    }


def _landlab_fields():
    fields = {}
    for comp in LANDLAB_COMPONENTS:
        for name, meta in comp._info.items():
            fields.setdefault(name, []).append((comp.__name__, meta))
    return fields


@pytest.mark.parametrize("cls", OURS, ids=lambda cls: cls.__name__)
def test_fields_shared_with_landlab_keep_its_doc_units_and_location(cls):
    landlab = _landlab_fields()
    ours = {n: m for comp in OURS for n, m in comp._info.items()}
    for name, meta in cls._info.items():
        for other, theirs in landlab.get(name, []):
            where = f"{cls.__name__}.{name} against {other}"
            assert meta["doc"] == theirs["doc"], where
            assert meta["units"] == theirs["units"], where
            assert meta["mapping"] == theirs["mapping"], where
        # and our components agree with one another
        assert meta["doc"] == ours[name]["doc"], name


def test_the_shared_field_check_has_something_to_compare():
    shared = set(FiniteCellSubsidence._info) & set(_landlab_fields())
    assert shared == {"topographic__elevation"}


@pytest.mark.parametrize("cls", OURS, ids=lambda cls: cls.__name__)
def test_cite_as_is_valid_bibtex(cls):
    assert cls.cite_as.strip(), f"{cls.__name__} has no _cite_as"
    check_bibtex(cls.cite_as)


def test_finite_cell_subsidence_cites_the_paper_and_litwiniszyn():
    assert check_bibtex(FiniteCellSubsidence.cite_as) == [
        "finitecells",
        "litwiniszyn1956",
    ]


@pytest.mark.parametrize(
    "text, error",
    [
        ("@misc{a, title = {x}", "premature end"),
        ("@misc{a, title = {x}}\n@misc{a, title = {y}}", "repeated"),
        ("no entry here", "no BibTeX entry"),
        ("@article{a, title = {x}, author = {B, C}, year = {1999}}", "journal"),
        ("@misc{a, title = {x}}\n@misc b, title = {y}}", "'{' expected"),
    ],
)
def test_check_bibtex_rejects(text, error):
    with pytest.raises(Exception, match=error):
        check_bibtex(text)


def test_from_path_reads_parameters_from_a_yaml_file():
    grid = RasterModelGrid((5, 5))
    grid.add_zeros("topographic__elevation", at="node")
    sub = FiniteCellSubsidence.from_path(grid, str(DATA / "parameters.yaml"))
    assert sub.cell_height == 2.5
    assert sub.subsidence_factor == 0.85
    assert sub.time_constant == 0.001  # written 1e-3: Landlab's loader reads floats


def test_from_path_reads_yaml_text():
    grid = RasterModelGrid((5, 5))
    grid.add_zeros("topographic__elevation", at="node")
    sub = FiniteCellSubsidence.from_path(grid, "cell_height: 4.0\n")
    assert sub.cell_height == 4.0
    assert sub.subsidence_factor == 1.0
    assert sub.time_constant is None


@pytest.mark.parametrize(
    "text, error, match",
    [
        ("cell_hieght: 2.0\n", TypeError, "cell_hieght"),
        ("cell_height: -2.0\n", ValueError, "cell_height must be a positive"),
        ("subsidence_factor: 1.5\n", ValueError, r"subsidence_factor must be in"),
        ("time_constant: fast\n", TypeError, "time_constant must be a real number"),
    ],
)
def test_from_path_bad_parameters_name_the_parameter(text, error, match):
    grid = RasterModelGrid((5, 5))
    grid.add_zeros("topographic__elevation", at="node")
    with pytest.raises(error, match=match):
        FiniteCellSubsidence.from_path(grid, text)
    # nothing was added to the grid before the error
    assert set(grid.at_node) == {"topographic__elevation"}
