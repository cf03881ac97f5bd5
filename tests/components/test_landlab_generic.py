"""Landlab's generic component tests, run on the components this package ships.

Landlab holds each of its own components to a few generic checks
(``tests/components/test_components.py`` in landlab/landlab): ``_unit_agnostic``
is a bool; every ``_info`` entry has exactly the attributes Landlab reads, a
valid dtype and a valid grid location; a component builds from a 10 x 10
``RasterModelGrid`` alone (its input fields there, zeros of their declared
dtype and location, and no other argument) and then the grid holds every
required output field with the declared dtype; a field name several
components use has one doc string. The same checks, written for
:class:`FiniteCellSubsidence`, :class:`BedrockDrop` and
:class:`CoverSubsidence`, with two more on the outputs (their size, and
their units where the component made the field). ``test_contract.py`` holds
the package's own, stricter contract on top of these.
"""

import numpy as np
import pytest
from landlab import RasterModelGrid
from landlab.components import COMPONENTS as LANDLAB_COMPONENTS
from readme_reference import shipped_components

from landlab_subsidence import BedrockDrop
from landlab_subsidence import CoverSubsidence
from landlab_subsidence import FiniteCellSubsidence

#: The components the package ships, each checked as Landlab checks its own.
COMPONENTS = [BedrockDrop, CoverSubsidence, FiniteCellSubsidence]

#: The attributes Landlab reads of a field's ``_info`` entry: no more, no fewer.
ATTRIBUTES = {"doc", "mapping", "dtype", "intent", "optional", "units"}
#: The grid locations a field may live at.
LOCATIONS = {"grid", "node", "link", "patch", "corner", "face", "cell"}

each_component = pytest.mark.parametrize(
    "cls", COMPONENTS, ids=lambda cls: cls.__name__
)


def grid_with_inputs(cls, shape=(10, 10)):
    """A raster of ``shape`` holding every input field of ``cls``, all zeros.

    Inputs are the fields whose intent starts with ``in`` (``in`` and
    ``inout``), made where and of the type the component says
    (``var_loc``, ``var_type``); a field at the grid is a zero-dimensional
    array.
    """
    grid = RasterModelGrid(shape)
    for name, meta in cls._info.items():
        if meta["intent"].startswith("in"):
            at, dtype = cls.var_loc(name), cls.var_type(name)
            if at == "grid":
                grid.at_grid[name] = np.zeros((), dtype=dtype)
            else:
                grid.add_zeros(name, at=at, dtype=dtype)
    return grid


def required_outputs(cls):
    """The fields ``cls`` must create: intent ending in ``out``, not optional."""
    return {
        name: meta
        for name, meta in cls._info.items()
        if meta["intent"].endswith("out") and not meta["optional"]
    }


def test_the_list_is_every_shipped_component():
    """A component added to the package must be added here too."""
    assert COMPONENTS == shipped_components()


@each_component
def test_unit_agnostic_is_a_bool(cls):
    assert type(cls._unit_agnostic) is bool


@each_component
def test_output_fields_from_a_grid_alone(cls):
    """Landlab's ``test_component_output_fields``: no argument but the grid."""
    grid = grid_with_inputs(cls)
    inputs = {
        name for name, meta in cls._info.items() if meta["intent"].startswith("in")
    }
    cls(grid)
    outputs = required_outputs(cls)
    assert outputs, f"{cls.__name__} declares no required output"
    for name, meta in outputs.items():
        at = meta["mapping"]
        where = f"{cls.__name__}: {name} at {at}"
        assert name in grid[at], f"{where} is missing"
        field = grid[at][name]
        assert field.dtype == np.dtype(meta["dtype"]), (
            f"{where} has dtype {field.dtype}, not {np.dtype(meta['dtype'])}"
        )
        assert field.shape == (grid.number_of_elements(at),), where
        if name not in inputs:  # the component made it: with its units
            assert grid.field_units(name, at=at) == meta["units"], where


@each_component
def test_the_inputs_alone_are_no_outputs(cls):
    """The grid the checks start from holds the inputs and none of the outputs
    the component must make itself (or the check above would prove nothing)."""
    grid = grid_with_inputs(cls)
    made = {
        name for name, meta in required_outputs(cls).items() if meta["intent"] == "out"
    }
    for name in made:
        assert name not in grid[cls._info[name]["mapping"]], name


def test_the_grid_alone_holds_the_declared_inputs():
    grid = grid_with_inputs(CoverSubsidence)
    assert set(grid.at_node) == {
        "bedrock__elevation",
        "topographic__elevation",
        "void__opening_rate",
        "void__roof_elevation",
    }
    assert all(grid.at_node[name].dtype == np.float64 for name in grid.at_node)


@each_component
def test_info_attributes_are_exactly_landlabs(cls):
    """Landlab's ``test_component_info_missing_attrs`` and ``..._unknown_attrs``."""
    assert cls._info, f"{cls.__name__} declares no fields"
    for name, meta in cls._info.items():
        missing, unknown = ATTRIBUTES - set(meta), set(meta) - ATTRIBUTES
        assert not missing, f"{cls.__name__}: {name} lacks {sorted(missing)}"
        assert not unknown, f"{cls.__name__}: {name} has {sorted(unknown)}"


@each_component
def test_info_dtypes_are_numpy_dtypes(cls):
    for name, meta in cls._info.items():
        try:
            np.dtype(meta["dtype"])
        except TypeError:
            pytest.fail(f"{cls.__name__}: {name} has dtype {meta['dtype']!r}")


@each_component
def test_info_locations_are_grid_locations(cls):
    for name, meta in cls._info.items():
        assert meta["mapping"] in LOCATIONS, f"{cls.__name__}: {name}"


def _declarations():
    """Each field name, with every (component, _info entry) that declares it:
    Landlab's components and ours."""
    found = {}
    for comp in [*LANDLAB_COMPONENTS, *COMPONENTS]:
        for name, meta in comp._info.items():
            found.setdefault(name, []).append((comp.__name__, meta))
    return found


@each_component
def test_shared_fields_keep_one_doc_units_and_location(cls):
    """Landlab's ``test_consistent_doc_names``, for our fields: a name that
    other components (Landlab's, or ours) also declare has the same doc
    string with them all, and the same units and location."""
    declared = _declarations()
    for name, meta in cls._info.items():
        for other, theirs in declared[name]:
            where = f"{cls.__name__}.{name} against {other}"
            assert meta["doc"] == theirs["doc"], where
            assert meta["units"] == theirs["units"], where
            assert meta["mapping"] == theirs["mapping"], where


def test_the_shared_field_check_has_something_to_compare():
    landlab = {name for comp in LANDLAB_COMPONENTS for name in comp._info}
    assert set(FiniteCellSubsidence._info) & landlab == {"topographic__elevation"}
    # and ours share fields among themselves
    assert "bedrock__elevation" in set(BedrockDrop._info) & set(CoverSubsidence._info)
