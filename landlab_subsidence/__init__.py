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

* ``_checks``, ``fields``, ``_version``, ``progress``, ``_lazy``: checks of
  inputs; every field and budget term; the version; progress bars and
  callbacks; names imported at first use (this namespace's);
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

from landlab_subsidence._lazy import lazy_names as _lazy_names
from landlab_subsidence._version import __version__ as __version__

# imported at first use (PEP 562), so that `import landlab_subsidence` and the
# command line's help load neither Landlab nor the engine
_WHERE = {
    "BedrockDrop": ".components.tectonics",
    "CoverSubsidence": ".components.tectonics",
    "FiniteCellSubsidence": ".components.subsidence",
    "Longwall": ".sources",
    "MediumSpec": ".engine",
    "Panel": ".sources",
    "RoomAndPillar": ".sources",
    "ScenarioError": ".scenario",
    "Schedule": ".sources",
    "Seam": ".sources",
    "propagate": ".engine",
    "run_scenario": ".scenario",
}
__all__ = sorted(_WHERE)
__getattr__, __dir__ = _lazy_names(__name__, _WHERE)
