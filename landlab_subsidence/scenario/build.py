"""Building the model a scenario describes: grid, topography, seams, sources, processes.

:func:`build_model` turns a :class:`~landlab_subsidence.scenario.schema.Scenario`
into a :class:`Model` at time 0: the grid with its land surface (synthetic,
:func:`synthetic_topography`, or a DEM, with its CRS, reprojected if the
scenario asks, its no-data nodes closed), the subsidence component, the
seams and void sources on their schedule, and the Landlab processes that act
on the surface between steps. What can only be checked on the grid (a DEM in
degrees, a panel off the grid, a roof above the land surface...) is checked
first, without Landlab, by
:func:`~landlab_subsidence.scenario.check.check_model` (which
``landlab-subsidence check`` runs alone); a Landlab component rejecting its
parameters here. Each is a
:class:`~landlab_subsidence.scenario.schema.ScenarioError` naming the file,
the table and the key.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from dataclasses import field
from importlib.metadata import version

import numpy as np
from landlab import RasterModelGrid

from landlab_subsidence.components.subsidence import FiniteCellSubsidence
from landlab_subsidence.components.tectonics import CoverSubsidence
from landlab_subsidence.engine import MediumSpec
from landlab_subsidence.scenario.check import _ground
from landlab_subsidence.scenario.check import check_model
from landlab_subsidence.scenario.check import synthetic_topography
from landlab_subsidence.scenario.landlab_cache import remember_processes
from landlab_subsidence.scenario.schema import Scenario
from landlab_subsidence.scenario.schema import fail
from landlab_subsidence.scenario.schema import make_drop
from landlab_subsidence.scenario.schema import reported
from landlab_subsidence.sources import Schedule

__all__ = ["Model", "build_model", "synthetic_topography"]


@dataclass
class Model:
    """A scenario built and ready to step.

    Attributes
    ----------
    grid : RasterModelGrid
    subsidence : FiniteCellSubsidence
        The subsidence component (a :class:`CoverSubsidence` when the
        scenario has a cover; it then runs the bedrock drops itself).
    schedule : Schedule
        The mining sources.
    drops : list of BedrockDrop
    processes : list of (name, callable(dt))
        The Landlab processes run after the subsidence, in order.
    scenario : Scenario
    time : float
        Model time, advanced by :meth:`step`.
    attrs : dict
        Attributes for the output: the scenario, its sources and the
        component's parameters.
    crs : pyproj.CRS or None
        The grid's coordinate reference system (a DEM's, or the scenario's
        ``[topography] crs``); None for a synthetic grid.
    nodata : array of bool at node, or None
        The DEM's no-data nodes (closed, see :func:`build_model`); None if
        there are none.
    roof_gaps : dict
        By seam name, the nodes where its roof_elevation file has no data
        (no seam there), for the seams that have such nodes.

    Examples
    --------
    A 50 m x 30 m panel mined over two years, stepped for three:

    >>> from landlab_subsidence.scenario import load_scenario
    >>> scenario = load_scenario({
    ...     "grid": {"shape": [10, 12], "spacing": 10.0},
    ...     "topography": {"kind": "flat", "base": 100.0},
    ...     "subsidence": {"cell_height": 10.0},
    ...     "time": {"dt": 1.0, "steps": 3},
    ...     "sources": {"p1": {"type": "panel", "x": [30.0, 80.0],
    ...                        "y": [30.0, 60.0], "roof_elevation": 50.0,
    ...                        "thickness": 2.0, "start": 0.0, "end": 2.0}},
    ... })
    >>> model = build_model(scenario)
    >>> for _ in range(scenario.steps):
    ...     model.step()
    >>> budget = model.subsidence.volume_budget
    >>> model.time, round(budget["subsided"] + budget["outside"], 6)
    (3.0, 3000.0)
    >>> float(model.grid.at_node["topographic__elevation"].min())
    98.57263380748456
    """

    grid: RasterModelGrid
    subsidence: FiniteCellSubsidence
    schedule: Schedule
    drops: list
    processes: list
    scenario: Scenario
    time: float = 0.0
    attrs: dict = field(default_factory=dict)
    crs: object = None
    nodata: np.ndarray | None = None
    roof_gaps: dict = field(default_factory=dict)

    def step(self) -> None:
        """Advance the model by one time step.

        The sources queue the voids they open in the step, the subsidence
        component runs, then the Landlab processes, in order.

        Examples
        --------
        >>> from landlab_subsidence.scenario import load_scenario
        >>> scenario = load_scenario({
        ...     "grid": {"shape": [10, 12], "spacing": 10.0},
        ...     "topography": {"kind": "flat", "base": 100.0},
        ...     "subsidence": {"cell_height": 10.0},
        ...     "time": {"dt": 1.0, "steps": 3},
        ...     "sources": {"p1": {"type": "panel", "x": [30.0, 80.0],
        ...                        "y": [30.0, 60.0], "roof_elevation": 50.0,
        ...                        "thickness": 2.0, "start": 0.0, "end": 2.0}},
        ... })
        >>> model = build_model(scenario)
        >>> model.step()
        >>> model.time, model.subsidence.volume_budget["void"]
        (1.0, 1500.0)
        """
        dt = self.scenario.dt
        t0, t1 = self.time, self.time + dt
        try:
            self.schedule.add_voids(self.subsidence, t0, t1)
        except ValueError as err:
            # the component refuses a roof above the land surface: the ground
            # has subsided through a seam still being mined
            fail(
                self.scenario.name,
                "seams",
                f"at time {t0:g} the land surface has subsided below the roof of "
                f"a seam still being mined: the seams are thicker than the cover "
                f"over them ({err})",
            )
        self.subsidence.run_one_step(dt)
        for _, process in self.processes:
            process(dt)
        if "bedrock__elevation" in self.grid.at_node and self.processes:
            _settle_cover(self.grid)
        self.time = t1


def _settle_cover(grid):
    """After erosion and diffusion, keep ``z = bedrock + soil``.

    The processes act on the land surface only: where they took more than
    the soil, they eroded bedrock, which is lowered to the surface.
    """
    at = grid.at_node
    z, zb = at["topographic__elevation"], at["bedrock__elevation"]
    np.minimum(zb, z, out=zb)
    np.subtract(z, zb, out=at["soil__depth"])


#: The component's keys that are the medium's (``engine.MediumSpec``).
_MEDIUM_KEYS = (
    "cell_height", "tan_beta", "surface_rule", "horizontal_coefficient",
    "propagation_angle", "propagation_direction", "slope_slip_coefficient",
)  # fmt: skip


def _with_datum(keys: dict, datum: dict) -> dict:
    """The component's keys, the medium's given as one ``MediumSpec`` with
    the datum where ``[subsidence]`` has one."""
    if not datum:
        return keys
    keys = dict(keys)
    medium = {name: keys.pop(name) for name in _MEDIUM_KEYS if name in keys}
    return {**keys, "medium": MediumSpec(**medium, **datum)}


def build_model(scenario: Scenario) -> Model:
    """Build the grid, the components and the sources of a scenario.

    Everything that can go wrong with the scenario goes wrong here, before
    the run starts (found by
    :func:`~landlab_subsidence.scenario.check.check_model`, without Landlab,
    but a Landlab component that rejects its parameters): a DEM that cannot
    be read (or is no single field: a run's own NetCDF output of several
    frames), a DEM of more than
    :data:`~landlab_subsidence.scenario.schema.MAX_NODES` (10^8) nodes or a
    ``[topography] spacing`` that would resample it to more (checked from
    the file's header, before anything is allocated), elevations beyond
    :data:`~landlab_subsidence.scenario.check.MAX_ELEVATION` (an untagged
    no-data value), a seam roof above the land surface under its panel, a
    panel off the grid, a void deeper than
    :data:`~landlab_subsidence._checks.MAX_PLATES` plates, a land surface
    whose relief spans more than
    :data:`~landlab_subsidence._checks.MAX_RELIEF_PLATES` plates, each a
    :class:`ScenarioError` naming the table and the key.

    Parameters
    ----------
    scenario : Scenario
        As :func:`load_scenario` returns it.

    Returns
    -------
    Model
        At time 0, ready to :meth:`~Model.step`.

    Raises
    ------
    ScenarioError
        Naming the file, the table and the key.

    Examples
    --------
    >>> from landlab_subsidence.scenario import ScenarioError, load_scenario
    >>> spec = {
    ...     "grid": {"shape": [10, 12], "spacing": 10.0},
    ...     "topography": {"kind": "flat", "base": 100.0},
    ...     "subsidence": {"cell_height": 10.0},
    ...     "time": {"dt": 1.0, "steps": 3},
    ...     "sources": {"p1": {"type": "panel", "x": [30.0, 80.0],
    ...                        "y": [30.0, 60.0], "roof_elevation": 50.0,
    ...                        "thickness": 2.0}},
    ... }
    >>> model = build_model(load_scenario(spec))
    >>> model.grid.shape, type(model.subsidence).__name__, model.time
    ((10, 12), 'FiniteCellSubsidence', 0.0)
    >>> spec["sources"]["p1"]["x"] = [500.0, 600.0]
    >>> try:
    ...     build_model(load_scenario(spec))
    ... except ScenarioError as err:
    ...     print(err)
    <scenario>: [sources.p1] the panel lies outside the grid
    """
    name, spec = scenario.name, scenario.spec
    # every check, on the grid's nodes, before anything is built
    checked = check_model(scenario)
    grid = _landlab_grid(scenario, checked.ground)
    medium = _with_datum(checked.medium, checked.datum)
    drops = []
    if checked.bedrock is not None:
        grid.add_field("bedrock__elevation", checked.bedrock, at="node", clobber=True)
        for source, table in checked.drops.items():
            with reported(name, f"sources.{source}"):
                drops.append(make_drop(grid, table))
    with reported(name, "subsidence"):
        if checked.bedrock is not None:
            sub = CoverSubsidence(grid, tectonics=drops, **medium)
        else:
            sub = FiniteCellSubsidence(grid, nodata_value=checked.ground.fill, **medium)
    processes = _build_processes(name, grid, spec["processes"], scenario.dt)
    # Landlab accepted them: a check of them needs Landlab no more
    remember_processes(spec["processes"], "cover" in spec)
    schedule = Schedule(checked.mining)
    attrs = {
        "title": spec.get("title", "landlab_subsidence scenario run"),
        "scenario_name": scenario.name,
        "scenario": json.dumps(spec, sort_keys=True),
        "sources": json.dumps(schedule.describe() + [d.describe() for d in drops]),
        **(
            {"cell_height": sub.cell_height}
            if sub.cell_height is not None
            else {"tan_beta": sub.tan_beta}
        ),
        "subsidence_factor": sub.subsidence_factor,
        "time_constant": sub.time_constant,
        "surface_rule": sub.surface_rule,
        "dt": scenario.dt,
        "source": f"landlab_subsidence {_version()}",
    }
    return Model(
        grid,
        sub,
        schedule,
        drops,
        processes,
        scenario,
        attrs=attrs,
        crs=checked.ground.crs,
        nodata=checked.ground.nodata,
        roof_gaps=checked.roof_gaps,
    )


def _version():
    return version("landlab-subsidence")


def _landlab_grid(scenario, ground):
    """The Landlab grid of checked ground: its land surface, a DEM's no-data
    nodes closed, and the closed edges the scenario names."""
    nodes = ground.nodes
    grid = RasterModelGrid(
        nodes.shape,
        xy_spacing=nodes.xy_spacing,
        xy_of_lower_left=nodes.xy_of_lower_left,
    )
    grid.add_field("topographic__elevation", ground.z, at="node")
    if ground.nodata is not None:
        # Landlab's way: a no-data value at closed nodes
        grid.set_nodata_nodes_to_closed(ground.z, ground.fill)
    edges = scenario.spec["grid"]["closed_edges"]
    if edges:
        grid.set_closed_boundaries_at_grid_edges(
            *(edge in edges for edge in ("right", "top", "left", "bottom"))
        )
    return grid


def _build_grid(scenario):
    """The Landlab grid of a scenario, checked, its CRS and no-data nodes."""
    ground = _ground(scenario)
    return _landlab_grid(scenario, ground), ground.crs, ground.nodata


def _build_processes(name, grid, spec, dt):
    # (check_model has checked LinearDiffuser's substeps)
    out = []
    try:
        if "flow" in spec:
            where = "processes.flow"
            from landlab.components import FlowAccumulator

            flow = FlowAccumulator(
                grid, surface="topographic__elevation", **spec["flow"]
            )
            out.append(("flow", lambda dt: flow.run_one_step()))
        if "fluvial" in spec:
            where = "processes.fluvial"
            from landlab import components

            kwargs = dict(spec["fluvial"])
            fluvial = getattr(components, kwargs.pop("component"))(grid, **kwargs)
            out.append(("fluvial", fluvial.run_one_step))
        if "diffusion" in spec:
            where = "processes.diffusion"
            from landlab.components import LinearDiffuser

            diffusion = LinearDiffuser(grid, **spec["diffusion"])
            out.append(("diffusion", diffusion.run_one_step))
    except Exception as err:  # a Landlab component rejecting its parameters
        fail(name, where, f"{type(err).__name__}: {err}")
    return out
