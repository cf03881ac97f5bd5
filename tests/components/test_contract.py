"""The package's own component contract, on top of Landlab's generic checks.

Landlab's generic component checks (``_unit_agnostic``, ``_info``'s
attributes, dtypes and locations, the outputs made from a 10 x 10 grid alone,
one doc string a field name) are in ``test_landlab_generic.py``. Here, of
every component the package ships (found by walking the package, so
components added later are covered): its name is its class's; each ``_info``
entry's values are valid beyond what Landlab checks (intent, optional, units,
doc, an ``object__quantity`` name); ``_cite_as`` is valid BibTeX that a
BibTeX style can render. Parameters can also come from a YAML file through
``Component.from_path``.
"""

import pathlib

import pytest
from landlab import RasterModelGrid
from pybtex.database import parse_string
from pybtex.style.formatting.plain import Style
from readme_reference import shipped_components

from landlab_subsidence import FiniteCellSubsidence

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


def test_discovery_finds_the_shipped_components():
    assert FiniteCellSubsidence in OURS
    assert all(cls.__module__.startswith("landlab_subsidence.") for cls in OURS)


@pytest.mark.parametrize("cls", OURS, ids=lambda cls: cls.__name__)
def test_name_is_the_class_name(cls):
    assert cls.name == cls.__name__


@pytest.mark.parametrize("cls", OURS, ids=lambda cls: cls.__name__)
def test_info_values_are_valid(cls):
    """What Landlab's generic checks leave out (``test_landlab_generic.py``
    checks the attributes, dtypes and locations)."""
    for name, meta in cls._info.items():
        assert meta["intent"] in INTENTS, f"{cls.__name__}: {name}"
        assert type(meta["optional"]) is bool, f"{cls.__name__}: {name}"
        assert isinstance(meta["units"], str), f"{cls.__name__}: {name}"
        assert isinstance(meta["doc"], str) and meta["doc"].strip()
        # Landlab's names are object__quantity
        assert "__" in name.strip("_"), f"{cls.__name__}: {name}"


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
