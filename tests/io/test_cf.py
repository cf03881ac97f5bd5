"""Tests of the CF metadata helpers."""

import pytest
from landlab import RasterModelGrid
from pyproj import CRS

from landlab_subsidence.fields import FIELDS
from landlab_subsidence.io.cf import cf_units
from landlab_subsidence.io.cf import grid_mapping_attrs
from landlab_subsidence.io.cf import node_coords


@pytest.mark.parametrize("code", ["EPSG:32613", "EPSG:2180", "EPSG:27700"])
def test_grid_mapping_holds_the_crs(code):
    attrs = grid_mapping_attrs(code)
    assert CRS.from_cf(attrs) == CRS(code)
    assert CRS.from_wkt(attrs["spatial_ref"]) == CRS(code)


def test_every_field_has_a_cf_unit():
    units = {cf_units(meta["units"]) for meta in FIELDS.values()}
    assert units == {"m", "m/yr", "1", "1/m", "m**2"}


def test_node_coords_are_the_nodes():
    grid = RasterModelGrid((3, 2), xy_spacing=4.0, xy_of_lower_left=(1.0, 2.0))
    coords = node_coords(grid)
    assert coords["y"][1].tolist() == [2.0, 6.0, 10.0]
    assert coords["x"][1].tolist() == [1.0, 5.0]
    assert coords["y"][2]["axis"] == "Y"
