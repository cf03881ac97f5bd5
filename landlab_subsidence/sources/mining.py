"""Mining void sources: panels, longwall faces and room-and-pillar workings.

A :class:`Seam` is a bed of coal (or ore) given by the elevation of its roof
and its thickness; both may vary in space, so inclined and folded seams work.
A source mines part of a seam on a time schedule and says, for any time
interval ``[t0, t1)``, which void it opened then:

* :class:`Panel`: a rectangle or polygon extracted uniformly over
  ``[start, end)``, or at once at ``start``;
* :class:`Longwall`: a panel whose face advances at ``advance_rate`` from
  ``start``, so the void opens progressively behind it;
* :class:`RoomAndPillar`: a panel of which only ``extraction_ratio`` of the
  seam is taken, the rest left standing as pillars.

A panel's void at a node is the seam's thickness there times the fraction of
the node's cell it covers (computed exactly,
:mod:`landlab_subsidence.sources.geometry`), so the void volume is the
panel's area times the seam's thickness to round-off, and a face opens
void continuously as it crosses a cell. Voids opened over consecutive
intervals add up to the void opened over their union.

Several sources run together in a
:class:`~landlab_subsidence.sources.schedule.Schedule`.
"""

from __future__ import annotations

import copy
import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # Landlab's grid; a check of a scenario runs without it
    from landlab import RasterModelGrid

from landlab_subsidence._checks import check_interval
from landlab_subsidence._checks import finite_number
from landlab_subsidence._checks import interval_share
from landlab_subsidence._checks import positive_number
from landlab_subsidence._checks import require_raster
from landlab_subsidence.sources.geometry import cell_cover
from landlab_subsidence.sources.geometry import clip_half_plane
from landlab_subsidence.sources.geometry import inset
from landlab_subsidence.sources.geometry import outline
from landlab_subsidence.sources.geometry import polygon_area
from landlab_subsidence.sources.seam import Seam
from landlab_subsidence.sources.seam import Void

__all__ = ["Longwall", "Panel", "RoomAndPillar"]

_DIRECTIONS = {
    "east": (1.0, 0.0),
    "+x": (1.0, 0.0),
    "west": (-1.0, 0.0),
    "-x": (-1.0, 0.0),
    "north": (0.0, 1.0),
    "+y": (0.0, 1.0),
    "south": (0.0, -1.0),
    "-y": (0.0, -1.0),
}


class _Source:
    """Base of the mining sources: a seam, a plan-view polygon, a schedule."""

    _kind = "source"

    def __init__(self, seam, polygon, x, y, extraction_ratio, name, offset=0.0):
        if not isinstance(seam, Seam):
            raise TypeError(f"seam must be a Seam, got {type(seam).__name__}")
        self._seam = seam
        self._name = name if name is not None else self._kind
        if not isinstance(self._name, str) or not self._name:
            raise TypeError(f"name must be a non-empty string, got {name!r}")
        what = f"{self._kind} {self._name!r}"
        self._polygon = outline(polygon, x, y, what)
        ratio = finite_number(extraction_ratio, f"{what} extraction_ratio")
        if not 0.0 < ratio <= 1.0:
            raise ValueError(f"{what} extraction_ratio must be in (0, 1], got {ratio}")
        self._ratio = ratio
        offset = finite_number(offset, f"{what} inflection_offset")
        if offset < 0.0:
            raise ValueError(
                f"{what} inflection_offset must not be negative, got {offset}"
            )
        self._offset = offset
        try:
            self._goaf = inset(self._polygon, offset, f"{what} inflection_offset")
        except ValueError as error:
            raise ValueError(
                f"{error}: it must be under half the panel's width"
            ) from None
        self._cover_cache: tuple | None = None

    @property
    def seam(self) -> Seam:
        """The seam mined."""
        return self._seam

    @property
    def name(self) -> str:
        """Name of the source."""
        return self._name

    @property
    def polygon(self) -> np.ndarray:
        """The panel's outline in the grid's coordinates (counter-clockwise)."""
        return self._polygon.copy()

    @property
    def area(self) -> float:
        """Plan area of the panel."""
        return polygon_area(self._polygon)

    @property
    def inflection_offset(self) -> float:
        """How far inside the panel's edges the void opens (the inflection-
        point offset ``s`` of practice)."""
        return self._offset

    def with_inflection_offset(self, offset: float):
        """The same source with another inflection-point offset.

        Examples
        --------
        >>> panel = Panel(Seam(-50.0, 2.0), x=(0, 100), y=(0, 40))
        >>> panel.with_inflection_offset(5.0).void_area, panel.void_area
        (2700.0, 4000.0)
        """
        what = f"{self._kind} {self._name!r}"
        offset = finite_number(offset, f"{what} inflection_offset")
        if offset < 0.0:
            raise ValueError(
                f"{what} inflection_offset must not be negative, got {offset}"
            )
        other = copy.copy(self)
        other._offset = offset
        try:
            other._goaf = inset(self._polygon, offset, f"{what} inflection_offset")
        except ValueError as error:
            raise ValueError(
                f"{error}: it must be under half the panel's width"
            ) from None
        other._cover_cache = None
        return other

    @property
    def void_area(self) -> float:
        """Plan area over which the void opens: the panel shrunk by the offset.

        Examples
        --------
        >>> panel = Panel(Seam(-50.0, 2.0), x=(0, 100), y=(0, 40),
        ...               inflection_offset=5.0)
        >>> panel.area, panel.void_area
        (4000.0, 2700.0)
        """
        return polygon_area(self._goaf)

    @property
    def extraction_ratio(self) -> float:
        """Fraction of the seam taken out where the panel is mined."""
        return self._ratio

    @property
    def start(self) -> float:
        """When mining starts."""
        return self._start

    @property
    def end(self) -> float:
        """When mining ends (equal to ``start`` for an instant extraction)."""
        return self._end

    def void(self, grid: RasterModelGrid, t0: float, t1: float) -> Void:
        """The void this source opens in ``[t0, t1)``.

        Parameters
        ----------
        grid : RasterModelGrid
        t0, t1 : float
            The time interval, ``t0 <= t1``.

        Returns
        -------
        Void
            Thickness (zero where nothing opened) and roof elevation (the
            seam's roof) at every node.
        """
        t0, t1 = check_interval(t0, t1)
        what = f"{self._kind} {self._name!r}"
        try:
            require_raster(grid)  # a Landlab grid, or a check's RasterShape
        except TypeError:
            raise TypeError(f"{what}: grid must be a RasterModelGrid") from None
        cover = self._opened_cover(grid, t0, t1)
        if np.any(cover):
            thickness = cover * (self._ratio * self._seam.thickness_at(grid))
        else:
            thickness = cover
        return Void(thickness, self._seam.roof_at(grid))

    def total(self, grid: RasterModelGrid) -> Void:
        """All the void the source opens, over its whole schedule.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((5, 5), xy_spacing=10.0)
        >>> panel = Panel(Seam(-50.0, 2.0), x=(5, 25), y=(5, 15), start=1, end=3)
        >>> panel.total(grid).volume(grid)
        400.0
        """
        return self.void(grid, self._start, math.nextafter(self._end, math.inf))

    def describe(self) -> dict:
        """A JSON-friendly description of the source."""
        return {
            "type": self._kind,
            "name": self._name,
            "seam": self._seam.describe(),
            "polygon": self._polygon.tolist(),
            "extraction_ratio": self._ratio,
            "inflection_offset": self._offset,
            "start": self._start,
            "end": self._end,
        }

    def _panel_cover(self, grid):
        key = (id(grid), grid.shape, grid.dx, grid.dy, grid.xy_of_lower_left)
        if self._cover_cache is None or self._cover_cache[0] != key:
            self._cover_cache = (key, cell_cover(grid, self._goaf))
        return self._cover_cache[1]


class Panel(_Source):
    """A panel mined uniformly over ``[start, end)``, or all at once.

    Parameters
    ----------
    seam : Seam
        The seam mined.
    polygon : sequence of (x, y), optional
        Outline of the panel in the grid's coordinates.
    x, y : (float, float), optional
        Instead of a polygon, the extent of a rectangular panel.
    start : float, optional
        When extraction starts.
    end : float or None, optional
        When it ends; ``None`` takes the whole panel out at ``start`` (the
        void opens in the interval that contains ``start``).
    extraction_ratio : float, optional
        Fraction of the seam's thickness taken out, ``0 < r <= 1``.
    name : str, optional
    inflection_offset : float, optional
        The inflection-point offset ``s`` of the probability-integral method
        and of Knothe's practice: the void opens over the panel shrunk by
        ``s`` at every goaf edge (each edge moved in by ``s``, corners
        mitred), so the trough's inflection points lie ``s`` inside the
        panel's edges. Zero by default.

    Examples
    --------
    A 20 m x 10 m panel of a 2 m seam, mined over two years:

    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((5, 5), xy_spacing=10.0)
    >>> seam = Seam(roof_elevation=-50.0, thickness=2.0)
    >>> panel = Panel(seam, x=(5.0, 25.0), y=(5.0, 15.0), start=0.0, end=2.0)
    >>> void = panel.void(grid, 0.0, 1.0)
    >>> void.thickness.reshape(grid.shape)[1]
    array([0., 1., 1., 0., 0.])
    >>> void.volume(grid) + panel.void(grid, 1.0, 2.0).volume(grid)
    400.0
    """

    _kind = "panel"

    def __init__(
        self,
        seam: Seam,
        polygon=None,
        x=None,
        y=None,
        start: float = 0.0,
        end: float | None = None,
        extraction_ratio: float = 1.0,
        name: str | None = None,
        inflection_offset: float = 0.0,
    ):
        super().__init__(seam, polygon, x, y, extraction_ratio, name, inflection_offset)
        what = f"{self._kind} {self._name!r}"
        self._start = finite_number(start, f"{what} start")
        if end is None:
            self._end = self._start
        else:
            self._end = finite_number(end, f"{what} end")
            if not self._end > self._start:
                raise ValueError(
                    f"{what} end must be after start ({self._start}), got {self._end}"
                )

    def opened_fraction(self, t0: float, t1: float) -> float:
        """Fraction of the panel mined in ``[t0, t1)``.

        Examples
        --------
        >>> panel = Panel(Seam(-50.0, 2.0), x=(0, 1), y=(0, 1), start=2.0, end=6.0)
        >>> panel.opened_fraction(0.0, 3.0), panel.opened_fraction(3.0, 10.0)
        (0.25, 0.75)
        """
        t0, t1 = check_interval(t0, t1)
        return interval_share(t0, t1, self._start, self._end)

    def _opened_cover(self, grid, t0, t1):
        fraction = self.opened_fraction(t0, t1)
        if fraction == 0.0:
            return np.zeros(grid.number_of_nodes)
        return fraction * self._panel_cover(grid)


class RoomAndPillar(Panel):
    """Room-and-pillar extraction: a panel of which pillars are left standing.

    Only ``extraction_ratio`` of the seam is taken out over the panel (the
    rooms); the rest stands as pillars. At the grid's scale (cells wider
    than rooms and pillars) the void is the seam's thickness times the
    extraction ratio, spread over the panel.

    Parameters
    ----------
    seam, polygon, x, y, start, end, name, inflection_offset
        As for :class:`Panel`.
    extraction_ratio : float
        Fraction of the seam taken out, ``0 < r < 1`` (required).

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((4, 4), xy_spacing=10.0)
    >>> rp = RoomAndPillar(Seam(-80.0, 3.0), x=(5, 25), y=(5, 25), extraction_ratio=0.6)
    >>> rp.void(grid, 0.0, 1.0).thickness.reshape(grid.shape)[1]
    array([0. , 1.8, 1.8, 0. ])
    """

    _kind = "room_and_pillar"

    def __init__(
        self,
        seam: Seam,
        polygon=None,
        x=None,
        y=None,
        start: float = 0.0,
        end: float | None = None,
        extraction_ratio: float = 0.5,
        name: str | None = None,
        inflection_offset: float = 0.0,
    ):
        super().__init__(
            seam, polygon, x, y, start, end, extraction_ratio, name, inflection_offset
        )
        if not self._ratio < 1.0:
            raise ValueError(
                f"{self._kind} {self._name!r} extraction_ratio must be below 1 "
                f"(pillars are left), got {self._ratio}; use Panel for full extraction"
            )


class Longwall(_Source):
    """A longwall panel: the face advances and the void opens behind it.

    The face is a straight line across the panel, perpendicular to
    ``direction``. At ``start`` it stands at the panel's rear (its hindmost
    point along ``direction``) and it advances at ``advance_rate``; in
    ``[t0, t1)`` the strip of the panel it sweeps is mined. Mining ends when
    the face reaches the panel's far end.

    Parameters
    ----------
    seam : Seam
    polygon : sequence of (x, y), optional
        Outline of the panel.
    x, y : (float, float), optional
        Instead of a polygon, the extent of a rectangular panel.
    advance_rate : float
        Speed of the face (length per unit time), positive.
    direction : float or str, optional
        Direction the face advances, in degrees counter-clockwise from +x, or
        one of ``"east"``, ``"west"``, ``"north"``, ``"south"`` (also
        ``"+x"``, ``"-x"``, ``"+y"``, ``"-y"``).
    start : float, optional
        When the face starts advancing.
    extraction_ratio : float, optional
    name : str, optional
    inflection_offset : float, optional
        As for :class:`Panel`; the face is a goaf edge too, so the void
        opens ``s`` behind it.

    Examples
    --------
    A face advancing east at 10 m a year through a 40 m long panel:

    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 6), xy_spacing=10.0)
    >>> lw = Longwall(Seam(-60.0, 2.0), x=(5, 45), y=(5, 15), advance_rate=10.0)
    >>> lw.end
    4.0
    >>> lw.void(grid, 0.0, 1.5).thickness.reshape(grid.shape)[1]
    array([0., 2., 1., 0., 0., 0.])
    """

    _kind = "longwall"

    def __init__(
        self,
        seam: Seam,
        polygon=None,
        x=None,
        y=None,
        advance_rate: float = 1.0,
        direction: float | str = "east",
        start: float = 0.0,
        extraction_ratio: float = 1.0,
        name: str | None = None,
        inflection_offset: float = 0.0,
    ):
        super().__init__(seam, polygon, x, y, extraction_ratio, name, inflection_offset)
        what = f"{self._kind} {self._name!r}"
        self._rate = positive_number(advance_rate, f"{what} advance_rate")
        self._direction = _unit_vector(direction, f"{what} direction")
        self._direction_given = direction
        self._start = finite_number(start, f"{what} start")
        along = self._polygon @ self._direction
        self._rear = float(along.min())
        self._length = float(along.max()) - self._rear
        self._end = self._start + self._length / self._rate

    @property
    def advance_rate(self) -> float:
        """Speed of the face."""
        return self._rate

    @property
    def direction(self) -> np.ndarray:
        """Unit vector of the face's advance."""
        return self._direction.copy()

    @property
    def length(self) -> float:
        """Length of the panel along the direction of advance."""
        return self._length

    def face_position(self, t: float) -> float:
        """Distance the face has advanced from the panel's rear at time ``t``.

        Examples
        --------
        >>> lw = Longwall(Seam(-60.0, 2.0), x=(0, 40), y=(0, 10), advance_rate=10.0,
        ...               start=1.0)
        >>> lw.face_position(0.0), lw.face_position(2.5), lw.face_position(9.0)
        (0.0, 15.0, 40.0)
        """
        t = finite_number(t, "t")
        if t >= self._end:
            return self._length
        return min(max(t - self._start, 0.0) * self._rate, self._length)

    def describe(self) -> dict:
        """A JSON-friendly description: the panel's, the face's rate and direction.

        Examples
        --------
        >>> lw = Longwall(Seam(-60.0, 2.0), x=(0, 10), y=(0, 40), advance_rate=10.0,
        ...               direction="north")
        >>> d = lw.describe()
        >>> d["type"], d["advance_rate"], d["direction"], d["end"]
        ('longwall', 10.0, 'north', 4.0)
        """
        out = super().describe()
        out["advance_rate"] = self._rate
        out["direction"] = (
            self._direction_given
            if isinstance(self._direction_given, str)
            else float(self._direction_given)
        )
        return out

    def _opened_cover(self, grid, t0, t1):
        s0 = self.face_position(t0)
        s1 = self.face_position(t1)
        if s1 <= s0:
            return np.zeros(grid.number_of_nodes)
        if s0 == 0.0 and s1 == self._length:
            return self._panel_cover(grid)
        u = self._direction
        # the goaf ends the offset behind the face, as it starts the offset
        # inside the rear
        strip = self._goaf
        if s1 < self._length:
            strip = clip_half_plane(strip, u, self._rear + s1 - self._offset)
        if s0 > 0.0 and len(strip):
            strip = clip_half_plane(strip, -u, -(self._rear + s0 - self._offset))
        if len(strip) < 3 or polygon_area(strip) == 0.0:
            return np.zeros(grid.number_of_nodes)
        return cell_cover(grid, strip)


def _unit_vector(direction, name):
    if isinstance(direction, str):
        try:
            return np.array(_DIRECTIONS[direction.lower()])
        except KeyError:
            raise ValueError(
                f"{name} must be an angle in degrees or one of "
                f"{sorted(_DIRECTIONS)}, got {direction!r}"
            ) from None
    angle = finite_number(direction, name) % 360.0
    quarter = {0.0: "east", 90.0: "north", 180.0: "west", 270.0: "south"}
    if angle in quarter:
        return np.array(_DIRECTIONS[quarter[angle]])
    return np.array([math.cos(math.radians(angle)), math.sin(math.radians(angle))])
