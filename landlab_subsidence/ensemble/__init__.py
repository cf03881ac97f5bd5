"""Ensembles of scenario runs on Dask (:func:`run_ensemble`).

* :mod:`~landlab_subsidence.ensemble.members`: a member's dotted overrides of
  a scenario (:func:`apply_overrides`), listed or sampled from ranges, read
  from a TOML file (:func:`read_members`);
* :mod:`~landlab_subsidence.ensemble.run`: running the members on a
  :mod:`dask.distributed` cluster and summarising them (:func:`run_ensemble`);
* :mod:`~landlab_subsidence.ensemble.files`: the ensemble as a CF-clean
  NetCDF file and back (:func:`write_ensemble`, :func:`read_ensemble`).
"""

from landlab_subsidence.ensemble.files import read_ensemble
from landlab_subsidence.ensemble.files import write_ensemble
from landlab_subsidence.ensemble.members import SAMPLING_RULES
from landlab_subsidence.ensemble.members import apply_overrides
from landlab_subsidence.ensemble.members import read_members
from landlab_subsidence.ensemble.members import sample_members
from landlab_subsidence.ensemble.run import member_scenario
from landlab_subsidence.ensemble.run import run_ensemble

__all__ = [
    "SAMPLING_RULES",
    "apply_overrides",
    "member_scenario",
    "read_ensemble",
    "read_members",
    "run_ensemble",
    "sample_members",
    "write_ensemble",
]
