"""Public path kept for users' imports.

The code lives in :mod:`landlab_subsidence.components.tectonics`.
"""

from landlab_subsidence.components.tectonics import *  # noqa: F403
from landlab_subsidence.components.tectonics import __all__  # noqa: F401
