"""The finite-cell engine: the lattice mathematics, on plain numpy arrays.

The lowest layer of the package; it knows nothing of Landlab.

* :mod:`~landlab_subsidence.engine.medium`: the medium over a land surface,
  decided once (:class:`Medium`) from what it is before any surface
  (:class:`MediumSpec`, which the public paths take), and its voids
  (:class:`Voids`), which every path below takes;
* :mod:`~landlab_subsidence.engine.lattice`: the plates, how a cell meets the
  land surface, the exact binomial kernel and the one-plate operators;
* :mod:`~landlab_subsidence.engine.migration`: voids up to the land surface
  (:func:`propagate`), by the literal march, closed-form FFTs and the
  compiled climb of ``landlab_subsidence.engine._kernels``;
* :mod:`~landlab_subsidence.engine.adjoint`: the transpose of the map from
  voids to subsidence (:func:`subsidence_adjoint`) and to the horizontal
  displacement (:func:`displacement_adjoint`), for inversions, planned once
  over a land surface by :class:`Adjoint`;
* :mod:`~landlab_subsidence.engine.plates`: the medium inside the lattice,
  plate by plate;
* :mod:`~landlab_subsidence.engine.timing`: Knothe's time function;
* :mod:`~landlab_subsidence.engine.realization`: the stochastic medium
  itself, quanta of cavity climbing the lattice at random (:func:`realize`).
"""

from numba.core import event as _numba_event

from landlab_subsidence.engine.adjoint import Adjoint
from landlab_subsidence.engine.adjoint import displacement_adjoint
from landlab_subsidence.engine.adjoint import subsidence_adjoint
from landlab_subsidence.engine.lattice import SURFACE_RULES
from landlab_subsidence.engine.lattice import TAIL_MASS
from landlab_subsidence.engine.lattice import binomial_kernel
from landlab_subsidence.engine.lattice import binomial_transform
from landlab_subsidence.engine.lattice import check_surface_rule
from landlab_subsidence.engine.lattice import plate_index
from landlab_subsidence.engine.lattice import reach
from landlab_subsidence.engine.lattice import surface_levels
from landlab_subsidence.engine.medium import MAX_PLATES
from landlab_subsidence.engine.medium import MAX_RELIEF_PLATES
from landlab_subsidence.engine.medium import Medium
from landlab_subsidence.engine.medium import MediumSpec
from landlab_subsidence.engine.medium import Voids
from landlab_subsidence.engine.migration import (
    FirstCompileNotice as _FirstCompileNotice,
)
from landlab_subsidence.engine.migration import SurfaceMovement
from landlab_subsidence.engine.migration import propagate
from landlab_subsidence.engine.migration import propagate_at
from landlab_subsidence.engine.migration import warm_up
from landlab_subsidence.engine.realization import Realization
from landlab_subsidence.engine.realization import realizations
from landlab_subsidence.engine.realization import realize
from landlab_subsidence.engine.timing import knothe_fraction

__all__ = [
    "Adjoint",
    "MAX_PLATES",
    "MAX_RELIEF_PLATES",
    "SURFACE_RULES",
    "TAIL_MASS",
    "Medium",
    "MediumSpec",
    "Realization",
    "SurfaceMovement",
    "binomial_kernel",
    "binomial_transform",
    "check_surface_rule",
    "displacement_adjoint",
    "knothe_fraction",
    "plate_index",
    "propagate",
    "propagate_at",
    "reach",
    "realizations",
    "realize",
    "subsidence_adjoint",
    "surface_levels",
    "Voids",
    "warm_up",
]

# the first compile of an engine kernel in a process says so, once, naming
# `landlab-subsidence warm-up` (migration.FirstCompileNotice)
_numba_event.register("numba:compile", _FirstCompileNotice())
