"""Tests of the generated reference tables, the page that holds them, and the README."""

import pathlib
import re

import pytest
from landlab import Component
from readme_reference import BEGIN
from readme_reference import END
from readme_reference import PAGE
from readme_reference import field_table
from readme_reference import init_parameters
from readme_reference import main
from readme_reference import parameter_table
from readme_reference import reference
from readme_reference import replace_reference
from readme_reference import shipped_components

from landlab_subsidence import FiniteCellSubsidence

ROOT = pathlib.Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
REFERENCE = ROOT / PAGE


def test_reference_page_is_in_step_with_the_code():
    text = REFERENCE.read_text()
    assert replace_reference(text, reference()) == text, (
        f"{PAGE}'s reference tables are stale: run "
        f"python tools/readme_reference.py --write {PAGE} (or make readme)"
    )


def test_reference_page_covers_every_shipped_component():
    text = REFERENCE.read_text()
    inside = text.split(BEGIN)[1].split(END)[0]
    for cls in shipped_components():
        assert f"## `{cls.__name__}`" in inside
        for name in cls._info:
            assert f"| `{name}` |" in inside


def test_readme_is_short_and_links_into_the_docs():
    text = README.read_text()
    assert len(text.splitlines()) <= 250
    headings = [line for line in text.splitlines() if line.startswith("## ")]
    for heading in (
        "## Install",
        "## Quick start: the command line",
        "## Quick start: Python",
        "## What it does",
        "## How to cite",
        "## Licence",
    ):
        assert heading in headings, heading
    # the picture is in the repository and made by its code
    assert "![" in text and "docs/subsidence.png" in text
    # every relative link leads to a file of the repository (as on GitHub)
    links = re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", text)
    assert "docs/guide/scenarios.md" in links and "LICENSE" in links
    for link in links:
        assert (ROOT / link).is_file(), link


def test_every_notebook_is_in_the_gallery():
    text = (ROOT / "docs" / "gallery.md").read_text()
    for notebook in sorted((ROOT / "notebooks").glob("*.ipynb")):
        assert f"{{doc}}`notebooks/{notebook.stem}`" in text, notebook.name


def test_shipped_components_are_the_packages_own():
    found = shipped_components()
    assert FiniteCellSubsidence in found
    assert Component not in found
    assert all(issubclass(cls, Component) for cls in found)
    assert [cls.__name__ for cls in found] == sorted(cls.__name__ for cls in found)


def test_init_parameters_of_the_component_follow_the_signature():
    rows = init_parameters(FiniteCellSubsidence)
    assert [row["name"] for row in rows] == [
        "grid",
        "cell_height",
        "subsidence_factor",
        "time_constant",
        "keep_indices",
        "surface_rule",
        "nodata_value",
        "horizontal_coefficient",
        "propagation_angle",
        "propagation_direction",
        "tan_beta",
        "slope_slip_coefficient",
        "medium",
    ]
    assert rows[0]["default"] == "required"
    assert rows[1]["default"] == "None"
    assert rows[3] == {
        "name": "time_constant",
        "type": "float or None",
        "default": "None",
        "description": (
            "Knothe's time constant c (1 / time). None (the default) makes the "
            "subsidence appear in the step its void opens."
        ),
    }


class _Documented:
    def __init__(self, grid, alpha=2, beta="x|y"):
        """Something.

        Parameters
        ----------
        grid : RasterModelGrid
            The grid,
            over two lines.
        alpha : int, optional
            A ``code`` word.
        beta : str, optional
            With a | pipe.

        Returns
        -------
        gamma : not a parameter
            Not read.
        """


def test_parameters_section_ends_at_the_next_section():
    rows = init_parameters(_Documented)
    assert [row["name"] for row in rows] == ["grid", "alpha", "beta"]
    assert rows[0]["description"] == "The grid, over two lines."
    assert rows[1]["type"] == "int"
    assert rows[2]["default"] == "'x|y'"


def test_parameter_table_cells_are_markdown_safe():
    table = parameter_table(_Documented).splitlines()
    assert table[3] == "| `alpha` | int | `2` | A `code` word. |"
    assert table[4] == "| `beta` | str | `'x\\|y'` | With a \\| pipe. |"
    assert all(line.count(" | ") == 3 for line in table[2:])


def test_field_table_has_a_row_per_field():
    table = field_table(FiniteCellSubsidence).splitlines()
    assert len(table) == 2 + len(FiniteCellSubsidence._info)
    assert table[3] == (
        "| `void__opening_rate` | node | in | yes | m/yr | float64 | Thickness of "
        "void opened underground per unit time (volume per plan area per time); "
        "rate * dt opens in a step |"
    )


class _Undocumented:
    def __init__(self, grid, alpha=1.0):
        """
        Parameters
        ----------
        grid : RasterModelGrid
            The grid.
        """


class _Unknown:
    def __init__(self, grid):
        """
        Parameters
        ----------
        grid : RasterModelGrid
            The grid.
        alpha : float
            Not a parameter.
        """


class _NoSection:
    def __init__(self, grid):
        """Make one."""


@pytest.mark.parametrize(
    "cls, match",
    [
        (_Undocumented, r"not documented: \['alpha'\]"),
        (_Unknown, r"not in the signature: \['alpha'\]"),
        (_NoSection, "_NoSection.__init__: docstring has no numpydoc Parameters"),
    ],
)
def test_init_parameters_refuses_a_docstring_that_disagrees(cls, match):
    with pytest.raises(ValueError, match=match):
        init_parameters(cls)


@pytest.mark.parametrize(
    "text",
    [
        "no markers",
        f"{BEGIN}\nno end",
        f"{END}\n{BEGIN}\n",
        f"{BEGIN}\n{END}\n{BEGIN}\n{END}\n",
    ],
)
def test_replace_reference_needs_each_marker_once_in_order(text):
    with pytest.raises(ValueError, match="must hold the line"):
        replace_reference(text, "new")


def test_replace_reference_keeps_the_rest():
    text = f"a\n{BEGIN}\nold\nolder\n{END}\nb\n"
    assert replace_reference(text, "new") == f"a\n{BEGIN}\nnew\n{END}\nb\n"


def test_main_prints_checks_and_writes(tmp_path, capsys):
    assert main([]) == 0
    assert capsys.readouterr().out == reference() + "\n"
    path = tmp_path / "doc.md"
    path.write_text(f"top\n{BEGIN}\nstale\n{END}\n")
    assert main(["--check", str(path)]) == 1
    assert "out of date" in capsys.readouterr().out
    assert path.read_text() == f"top\n{BEGIN}\nstale\n{END}\n"
    assert main(["--write", str(path)]) == 0
    assert path.read_text() == f"top\n{BEGIN}\n{reference()}\n{END}\n"
    assert main(["--check", str(path)]) == 0
