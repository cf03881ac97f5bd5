"""Subsidence of the land surface over underground voids, for Landlab.

The finite-cell method of Litwiniszyn's stochastic theory: voids left by
mining or by tectonic drops of the bedrock migrate up through the medium
above them and lower the land surface. :mod:`landlab_subsidence.engine` is
the mathematics on plain arrays; :class:`FiniteCellSubsidence` is the Landlab
component that applies it to a raster over time steps;
:mod:`landlab_subsidence.sources` and :mod:`landlab_subsidence.components.tectonics`
are the void sources (mining panels, bedrock drops under a cover), and
:func:`run_scenario` runs a scenario file; :mod:`landlab_subsidence.calibrate`
fits the medium's parameters to measured subsidence.

The package is built in layers, lowest first, each using only those below it
(``tests/test_layout.py`` holds the imports, this list and that of
``docs/developer.md`` to its ``LAYERS``):

* ``_checks``, ``fields``, ``_version``: checks of inputs; every field and
  budget term; the version;
* ``engine``: the lattice mathematics on numpy arrays (no Landlab);
* ``sources``, ``analysis``, ``datasets``: seams, mining panels and their
  schedules; deformation indices and damage categories; the engine's results
  as xarray objects (sections through the medium, the engine on chunked dask
  arrays);
* ``components``: the Landlab components;
* ``io``, ``calibrate``: Datasets, NetCDF, rasters and GIS files; the medium
  fitted to surveys;
* ``plot``: figures and maps;
* ``scenario``, ``bmi``: the scenario runner, the BMI;
* ``ensemble``: ensembles of scenario runs on Dask;
* ``cli``: the command line.
"""

from numba.core import event as _numba_event

# the command line, for the notice of a first compile registered below
from landlab_subsidence import cli as _cli
from landlab_subsidence._version import __version__ as __version__
from landlab_subsidence.components.subsidence import FiniteCellSubsidence
from landlab_subsidence.components.tectonics import BedrockDrop
from landlab_subsidence.components.tectonics import CoverSubsidence
from landlab_subsidence.engine import propagate
from landlab_subsidence.scenario import ScenarioError
from landlab_subsidence.scenario import run_scenario
from landlab_subsidence.sources import Longwall
from landlab_subsidence.sources import Panel
from landlab_subsidence.sources import RoomAndPillar
from landlab_subsidence.sources import Schedule
from landlab_subsidence.sources import Seam

__all__ = [
    "BedrockDrop",
    "CoverSubsidence",
    "FiniteCellSubsidence",
    "Longwall",
    "Panel",
    "RoomAndPillar",
    "ScenarioError",
    "Schedule",
    "Seam",
    "propagate",
    "run_scenario",
]


# the first compile of an engine kernel in a process says so, once, and names
# `landlab-subsidence warm-up` (cli.FirstCompileNotice)
_numba_event.register("numba:compile", _cli.FirstCompileNotice())
