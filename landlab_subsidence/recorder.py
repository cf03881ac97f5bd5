"""Public path kept for users' imports.

The code lives in :mod:`landlab_subsidence.io.recorder`.
"""

from landlab_subsidence.io.recorder import *  # noqa: F403
from landlab_subsidence.io.recorder import __all__  # noqa: F401
