"""Public path kept for users' imports.

The indices live in :mod:`landlab_subsidence.analysis.deformation`;
:func:`indices_dataset` in :mod:`landlab_subsidence.io.recorder`.
"""

from landlab_subsidence.analysis.deformation import *  # noqa: F403
from landlab_subsidence.analysis.deformation import __all__ as _indices
from landlab_subsidence.io.recorder import indices_dataset

__all__ = [*_indices, "indices_dataset"]
