"""Tests of the mining void sources and the schedule."""

import math

import numpy as np
import pytest
from landlab import RasterModelGrid
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.engine import propagate
from landlab_subsidence.sources import Longwall
from landlab_subsidence.sources import Panel
from landlab_subsidence.sources import RoomAndPillar
from landlab_subsidence.sources import Schedule
from landlab_subsidence.sources import Seam
from landlab_subsidence.sources import Void
from landlab_subsidence.sources.geometry import polygon_fractions
from landlab_subsidence.sources.geometry import rectangle


def make_grid(shape=(30, 40), spacing=10.0, z=0.0):
    grid = RasterModelGrid(shape, xy_spacing=spacing)
    grid.add_full("topographic__elevation", z, at="node")
    return grid


SEAM = Seam(roof_elevation=-100.0, thickness=2.5)


# -- seams ----------------------------------------------------------------------
def test_seam_values_from_number_array_field_and_callable():
    grid = make_grid((3, 4))
    roof = -50.0 - grid.x_of_node
    grid.add_field("seam_roof", roof, at="node")
    for value in (roof, "seam_roof", lambda x, y: -50.0 - x):
        assert_array_equal(Seam(value, 1.0).roof_at(grid), roof)
    assert_array_equal(Seam(-7.0, 1.0).roof_at(grid), -7.0)
    assert_array_equal(Seam(-7.0, 3.0).thickness_at(grid), 3.0)


def test_inclined_seam_plane():
    grid = make_grid((5, 6))
    seam = Seam.inclined(-100.0, dip=30.0, dip_direction=90.0, thickness=2.0, y=20.0)
    expected = -100.0 - math.tan(math.radians(30.0)) * (grid.y_of_node - 20.0)
    assert_allclose(seam.roof_at(grid), expected, rtol=1e-15, atol=1e-12)
    assert seam.describe()["dip"] == 30.0


@pytest.mark.parametrize(
    "roof, thickness, error, match",
    [
        ("a", 1.0, None, None),
        (True, 1.0, TypeError, "roof_elevation must be"),
        (np.nan, 1.0, ValueError, "finite"),
        (-10.0, 0.0, ValueError, "thickness must be positive"),
        (-10.0, -1.0, ValueError, "thickness must be positive"),
        (-10.0, "abc", None, None),
    ],
)
def test_seam_rejects_bad_values(roof, thickness, error, match):
    if error is None:
        Seam(roof, thickness)  # field names are resolved on a grid, later
        return
    with pytest.raises(error, match=match):
        Seam(roof, thickness)


def test_seam_field_errors_on_grid():
    grid = make_grid((3, 3))
    with pytest.raises(ValueError, match="no field 'nope'"):
        Seam("nope", 1.0).roof_at(grid)
    with pytest.raises(ValueError, match="one value per node"):
        Seam(np.zeros(4), 1.0).roof_at(grid)
    grid.add_zeros("thin", at="node")
    with pytest.raises(ValueError, match="thickness must be positive"):
        Seam(-5.0, "thin").thickness_at(grid)


# -- panels ---------------------------------------------------------------------
def test_panel_volume_is_area_times_thickness_whatever_the_edges():
    grid = make_grid()
    panel = Panel(SEAM, x=(103.0, 287.5), y=(51.0, 123.0))
    total = panel.total(grid)
    assert total.volume(grid) == pytest.approx(184.5 * 72.0 * 2.5, rel=1e-13)
    assert_array_equal(total.roof_elevation, -100.0)


def test_polygon_panel_volume():
    grid = make_grid()
    poly = [(50, 50), (250, 80), (300, 200), (120, 260)]
    panel = Panel(SEAM, polygon=poly, extraction_ratio=0.8)
    assert panel.total(grid).volume(grid) == pytest.approx(
        panel.area * 2.5 * 0.8, rel=1e-13
    )
    assert_allclose(
        panel.total(grid).thickness,
        2.0 * polygon_fractions(grid, poly),
        rtol=1e-15,
    )


def test_panel_uniform_schedule_adds_up():
    grid = make_grid()
    panel = Panel(SEAM, x=(100, 300), y=(100, 200), start=1.0, end=4.0)
    total = panel.total(grid).thickness
    edges = [0.0, 0.5, 1.7, 2.0, 3.3, 4.0, 6.0]
    parts = [
        panel.void(grid, a, b).thickness
        for a, b in zip(edges[:-1], edges[1:], strict=True)
    ]
    assert_allclose(np.sum(parts, axis=0), total, rtol=1e-14)
    assert_array_equal(parts[0], 0.0)  # before start
    assert_array_equal(parts[-1], 0.0)  # after end
    assert_allclose(parts[2], total * 0.3 / 3.0, rtol=1e-13)


def test_instant_panel_opens_in_the_interval_holding_start():
    grid = make_grid()
    panel = Panel(SEAM, x=(100, 300), y=(100, 200), start=2.0)
    assert panel.end == panel.start == 2.0
    assert_array_equal(panel.void(grid, 0.0, 2.0).thickness, 0.0)
    assert panel.void(grid, 2.0, 3.0).volume(grid) == pytest.approx(200 * 100 * 2.5)
    assert_array_equal(panel.void(grid, 2.5, 3.0).thickness, 0.0)


def test_room_and_pillar_takes_the_extraction_ratio():
    grid = make_grid()
    full = Panel(SEAM, x=(100, 300), y=(100, 200)).total(grid).thickness
    rp = RoomAndPillar(SEAM, x=(100, 300), y=(100, 200), extraction_ratio=0.55)
    assert_allclose(rp.total(grid).thickness, 0.55 * full, rtol=1e-15)
    with pytest.raises(ValueError, match="below 1"):
        RoomAndPillar(SEAM, x=(100, 300), y=(100, 200), extraction_ratio=1.0)


def test_panel_follows_seam_thickness_field():
    grid = make_grid()
    thickness = 1.0 + grid.x_of_node / 100.0
    grid.add_field("seam__thickness", thickness, at="node")
    panel = Panel(Seam(-100.0, "seam__thickness"), x=(95, 305), y=(95, 205))
    void = panel.total(grid)
    inside = void.thickness > 0
    assert_allclose(void.thickness[inside], thickness[inside], rtol=1e-15)


# -- longwall -------------------------------------------------------------------
def test_longwall_opens_behind_the_face():
    grid = make_grid()
    lw = Longwall(SEAM, x=(100, 300), y=(100, 200), advance_rate=40.0, start=1.0)
    assert lw.end == 6.0
    assert lw.length == 200.0
    for t in (1.0, 2.3, 4.0, 6.0):
        opened = lw.void(grid, 0.0, t).thickness
        face = 100.0 + lw.face_position(t)
        if face == 100.0:
            assert_array_equal(opened, 0.0)
            continue
        expected = 2.5 * polygon_fractions(grid, rectangle((100, face), (100, 200)))
        assert_allclose(opened, expected, rtol=1e-13, atol=1e-13)


def test_longwall_steps_add_up_to_the_panel():
    grid = make_grid()
    lw = Longwall(SEAM, x=(100, 300), y=(100, 200), advance_rate=7.0)
    total = Panel(SEAM, x=(100, 300), y=(100, 200)).total(grid).thickness
    steps = np.arange(0.0, 40.0, 0.7)
    parts = [
        lw.void(grid, a, b).thickness
        for a, b in zip(steps[:-1], steps[1:], strict=True)
    ]
    assert_allclose(np.sum(parts, axis=0), total, rtol=1e-12, atol=1e-12)
    # each interval of 0.7 advances the face 4.9 m: that much of the width
    for end, part in zip(steps[1:], parts, strict=True):
        if end > lw.end:
            break
        assert part.sum() * 100.0 == pytest.approx(4.9 * 100.0 * 2.5, rel=1e-12)


@pytest.mark.parametrize("direction", ["west", "north", "-y", 210.0])
def test_longwall_directions(direction):
    grid = make_grid()
    lw = Longwall(
        SEAM, x=(100, 300), y=(50, 250), advance_rate=50.0, direction=direction
    )
    early = lw.void(grid, 0.0, 1.0).thickness
    late = lw.void(grid, lw.end - 1.0, lw.end).thickness
    u = lw.direction
    centre = lambda w: (  # noqa: E731
        np.dot(w, grid.x_of_node) / w.sum() * u[0]
        + np.dot(w, grid.y_of_node) / w.sum() * u[1]
    )
    # the void opens first at the rear and last at the front
    assert centre(late) > centre(early)
    assert lw.total(grid).volume(grid) == pytest.approx(200 * 200 * 2.5, rel=1e-12)


def test_longwall_face_position_clips():
    lw = Longwall(SEAM, x=(0, 100), y=(0, 10), advance_rate=10.0, start=5.0)
    assert lw.face_position(0.0) == 0.0
    assert lw.face_position(7.5) == 25.0
    assert lw.face_position(100.0) == 100.0


# -- schedule -------------------------------------------------------------------
def test_schedule_drives_component_through_add_void():
    grid = make_grid(z=50.0)
    sub = FiniteCellSubsidence(grid, cell_height=10.0)
    upper, lower = Seam(-50.0, 2.0, "upper"), Seam(-150.0, 3.0, "lower")
    schedule = Schedule(
        [
            Longwall(upper, x=(60, 200), y=(60, 160), advance_rate=35.0),
            Panel(lower, x=(150, 250), y=(100, 200), start=1.0, end=3.0),
        ]
    )
    opened = 0.0
    for k in range(6):
        opened += schedule.add_voids(sub, k, k + 1.0)
        sub.run_one_step(1.0)
    expected = 140 * 100 * 2.0 + 100 * 100 * 3.0
    assert opened == pytest.approx(expected, rel=1e-13)
    assert sub.volume_budget["void"] == pytest.approx(expected, rel=1e-13)


def test_rate_fields_give_what_add_void_gives():
    """The same sources drive a plain loop and a field-driven (BMI) run."""
    seam = Seam(lambda x, y: -120.0 + 0.1 * x, 2.0)
    sources = [
        Longwall(seam, x=(60, 260), y=(80, 200), advance_rate=45.0, start=0.5),
        RoomAndPillar(
            seam, x=(250, 330), y=(60, 220), start=2.0, end=3.5, extraction_ratio=0.6
        ),
    ]
    results = []
    for mode in ("add_void", "fields"):
        grid = make_grid(z=40.0)
        sub = FiniteCellSubsidence(grid, cell_height=10.0, time_constant=0.7)
        schedule = Schedule(sources)
        for k in range(8):
            t0, t1 = 0.75 * k, 0.75 * (k + 1)
            if mode == "add_void":
                schedule.add_voids(sub, t0, t1)
            else:
                schedule.set_rate_fields(grid, t0, t1)
            sub.run_one_step(0.75)
        results.append(
            (grid.at_node["topographic__subsidence"].copy(), sub.volume_budget)
        )
    (w_a, b_a), (w_f, b_f) = results
    assert_allclose(w_f, w_a, rtol=1e-12, atol=1e-15)
    assert b_f["void"] == pytest.approx(b_a["void"], rel=1e-13)


def test_rate_fields_refuse_two_roofs_at_one_node():
    grid = make_grid()
    schedule = Schedule(
        [
            Panel(Seam(-50.0, 1.0), x=(100, 200), y=(100, 200)),
            Panel(Seam(-90.0, 1.0), x=(150, 250), y=(100, 200)),
        ]
    )
    with pytest.raises(ValueError, match="different roofs"):
        schedule.set_rate_fields(grid, 0.0, 1.0)
    assert "void__opening_rate" not in grid.at_node
    # the same seam in two touching panels is fine: the thickness adds up
    seam = Seam(-50.0, 1.0)
    Schedule(
        [
            Panel(seam, x=(100, 155), y=(100, 200)),
            Panel(seam, x=(155, 250), y=(100, 200)),
        ]
    ).set_rate_fields(grid, 0.0, 2.0)
    rate = grid.at_node["void__opening_rate"].reshape(grid.shape)
    # x from 100 to 250: the end cells are half covered
    assert_allclose(rate[15, 11:25], 0.5, rtol=1e-15)
    assert_allclose(rate[15, [10, 25]], 0.25, rtol=1e-15)


def test_folded_seam_uses_its_roof_node_by_node():
    grid = make_grid((20, 20), spacing=10.0, z=0.0)
    fold = Seam(lambda x, y: -80.0 - 40.0 * np.cos(np.pi * x / 190.0), 1.5)
    panel = Panel(fold, x=(35, 165), y=(45, 155))
    sub = FiniteCellSubsidence(grid, cell_height=10.0)
    Schedule([panel]).add_voids(sub, 0.0, 1.0)
    sub.run_one_step(1.0)
    void = panel.total(grid)
    expected = propagate(
        np.zeros(grid.shape),
        void.thickness.reshape(grid.shape),
        void.roof_elevation.reshape(grid.shape),
        cell_height=10.0,
        spacing=10.0,
    )
    assert_allclose(
        grid.at_node["topographic__subsidence"].reshape(grid.shape),
        expected.subsidence,
        rtol=1e-14,
        atol=1e-16,
    )


# -- bad input -----------------------------------------------------------------
@pytest.mark.parametrize(
    "make, error, match",
    [
        (lambda: Panel("seam", x=(0, 1), y=(0, 1)), TypeError, "seam must be a Seam"),
        (lambda: Panel(SEAM), ValueError, "give a polygon"),
        (lambda: Panel(SEAM, x=(0, 1)), ValueError, "give a polygon"),
        (
            lambda: Panel(SEAM, polygon=[(0, 0), (1, 0), (0, 1)], x=(0, 1), y=(0, 1)),
            ValueError,
            "not both",
        ),
        (lambda: Panel(SEAM, x=(1, 0), y=(0, 1)), ValueError, "x must be"),
        (lambda: Panel(SEAM, x=(0, 1), y=(0, 1), start=2, end=1), ValueError, "after"),
        (
            lambda: Panel(SEAM, x=(0, 1), y=(0, 1), extraction_ratio=0),
            ValueError,
            r"extraction_ratio must be in \(0, 1\]",
        ),
        (lambda: Panel(SEAM, x=(0, 1), y=(0, 1), start=np.inf), ValueError, "finite"),
        (lambda: Panel(SEAM, x=(0, 1), y=(0, 1), name=""), TypeError, "name"),
        (
            lambda: Longwall(SEAM, x=(0, 1), y=(0, 1), advance_rate=0.0),
            ValueError,
            "advance_rate must be a positive finite number",
        ),
        (
            lambda: Longwall(SEAM, x=(0, 1), y=(0, 1), direction="up"),
            ValueError,
            "direction must be",
        ),
        (lambda: Schedule([object()]), TypeError, "no void"),
        (lambda: Seam.inclined(0.0, 90.0, 0.0, 1.0), ValueError, "dip"),
    ],
)
def test_sources_reject_bad_parameters(make, error, match):
    with pytest.raises(error, match=match):
        make()


def test_void_rejects_bad_interval():
    grid = make_grid()
    panel = Panel(SEAM, x=(100, 200), y=(100, 200))
    with pytest.raises(ValueError, match="t1 must not be before t0"):
        panel.void(grid, 2.0, 1.0)
    with pytest.raises(TypeError, match="grid must be"):
        panel.void("grid", 0.0, 1.0)
    with pytest.raises(ValueError, match="t1 must be after t0"):
        Schedule([panel]).set_rate_fields(grid, 1.0, 1.0)


def test_void_is_a_plain_record():
    v = Void(np.ones(4), np.zeros(4))
    grid = RasterModelGrid((2, 2), xy_spacing=3.0)
    assert v.volume(grid) == 36.0


def test_describe_is_json_friendly():
    import json

    lw = Longwall(
        Seam.inclined(-10.0, 5.0, 0.0, 2.0),
        x=(0, 10),
        y=(0, 5),
        advance_rate=1.0,
        direction=30.0,
        name="LW1",
    )
    text = json.dumps(Schedule([lw, Panel(SEAM, x=(0, 1), y=(0, 1))]).describe())
    assert '"LW1"' in text and '"direction": 30.0' in text


# -- the inflection-point offset ------------------------------------------------------
def test_the_void_opens_over_the_panel_shrunk_by_the_offset():
    grid = RasterModelGrid((30, 40), xy_spacing=10.0)
    seam = Seam(-200.0, 2.0)
    panel = Panel(seam, x=(50.0, 300.0), y=(40.0, 200.0), inflection_offset=20.0)
    assert panel.void_area == (250.0 - 40.0) * (160.0 - 40.0)
    assert panel.total(grid).volume(grid) == pytest.approx(2.0 * panel.void_area,
                                                           rel=1e-14)  # fmt: skip
    none = Panel(seam, x=(50.0, 300.0), y=(40.0, 200.0))
    inner = Panel(seam, x=(70.0, 280.0), y=(60.0, 180.0))
    assert_allclose(panel.total(grid).thickness, inner.total(grid).thickness,
                    rtol=0, atol=1e-15)  # fmt: skip
    assert none.inflection_offset == 0.0
    assert panel.describe()["inflection_offset"] == 20.0


def test_a_longwall_opens_the_offset_behind_its_face():
    grid = RasterModelGrid((20, 40), xy_spacing=10.0)
    seam = Seam(-150.0, 2.0)
    kw = {"x": (50.0, 350.0), "y": (40.0, 150.0), "inflection_offset": 15.0}
    face = Longwall(seam, advance_rate=30.0, **kw)
    # in steps, the voids add up to the panel's shrunk by the offset
    steps = [face.void(grid, t, t + 1.0).thickness for t in range(11)]
    assert_allclose(sum(steps), Panel(seam, **kw).total(grid).thickness,
                    rtol=0, atol=1e-13)  # fmt: skip
    # nothing opens until the face is twice the offset past the rear
    assert face.void(grid, 0.0, 0.99).volume(grid) == 0.0
    # then the goaf reaches to the offset behind the face
    opened = face.void(grid, 0.0, 5.0).volume(grid)
    assert opened == pytest.approx(2.0 * (150.0 - 30.0) * (110.0 - 30.0), rel=1e-13)


def test_the_trough_is_knothes_with_both_edges_moved_in():
    # a strip panel 300 m down on flat ground, tan(beta) = 2 matched at its
    # depth: the profile across it is Knothe's 2-D closed form with the
    # panel's edges moved in by s, within 1 % of W0
    from scipy.special import erf

    from landlab_subsidence.calibrate import cell_height_for_tan_beta

    spacing, depth, tan_beta, s, m = 10.0, 300.0, 2.0, 25.0, 2.0
    grid = RasterModelGrid((301, 121), xy_spacing=spacing)
    grid.add_zeros("topographic__elevation", at="node")
    x1, x2 = 300.0, 900.0
    panel = Panel(Seam(-depth, m), x=(x1, x2), y=(-1e4, 1e4), inflection_offset=s)
    b = cell_height_for_tan_beta(tan_beta, depth, spacing)
    sub = FiniteCellSubsidence(grid, cell_height=b)
    void = panel.total(grid)
    sub.add_void(void.thickness, void.roof_elevation)
    sub.run_one_step(1.0)
    w = grid.at_node["topographic__subsidence"].reshape(grid.shape)[150]
    x = grid.x_of_node.reshape(grid.shape)[150]
    r = depth / tan_beta
    root = math.sqrt(math.pi)
    knothe = 0.5 * m * (erf(root * (x - x1 - s) / r) - erf(root * (x - x2 + s) / r))
    assert np.abs(w - knothe).max() <= 0.01 * m
    # and it is not the trough of the whole panel
    whole = 0.5 * m * (erf(root * (x - x1) / r) - erf(root * (x - x2) / r))
    assert np.abs(w - whole).max() > 0.05 * m


def test_an_offset_too_large_is_refused_naming_it():
    with pytest.raises(ValueError, match="inflection_offset"):
        Panel(Seam(-100.0, 2.0), x=(0.0, 100.0), y=(0.0, 40.0), inflection_offset=20.0)
    with pytest.raises(ValueError, match="inflection_offset must not be negative"):
        Panel(Seam(-100.0, 2.0), x=(0.0, 100.0), y=(0.0, 40.0), inflection_offset=-1.0)
