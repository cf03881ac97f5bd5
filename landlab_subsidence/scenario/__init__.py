"""The scenario runner: a TOML file in, a coupled Landlab model run, NetCDF out.

* :mod:`~landlab_subsidence.scenario.run`: reading and checking a scenario,
  building the model it describes and running it.
"""

from landlab_subsidence.scenario.run import DEFAULT_SCENARIO
from landlab_subsidence.scenario.run import Model
from landlab_subsidence.scenario.run import Scenario
from landlab_subsidence.scenario.run import ScenarioError
from landlab_subsidence.scenario.run import build_model
from landlab_subsidence.scenario.run import default_scenario_text
from landlab_subsidence.scenario.run import load_scenario
from landlab_subsidence.scenario.run import run_scenario
from landlab_subsidence.scenario.run import synthetic_topography

__all__ = [
    "DEFAULT_SCENARIO",
    "Model",
    "Scenario",
    "ScenarioError",
    "build_model",
    "default_scenario_text",
    "load_scenario",
    "run_scenario",
    "synthetic_topography",
]
