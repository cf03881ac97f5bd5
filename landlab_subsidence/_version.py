"""The package's version: its one source.

``pyproject.toml`` reads it for the distribution's metadata (setuptools'
``attr:``), ``landlab_subsidence.__version__`` and ``landlab-subsidence
--version`` import it.
"""

__version__ = "0.1.0"
