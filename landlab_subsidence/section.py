"""Public path kept for users' imports.

The code lives in :mod:`landlab_subsidence.engine.section`.
"""

from landlab_subsidence.engine.section import *  # noqa: F403
from landlab_subsidence.engine.section import __all__  # noqa: F401
