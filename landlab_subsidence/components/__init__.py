"""The Landlab components: thin wrappers that apply the engine to a grid.

* :mod:`~landlab_subsidence.components.subsidence`:
  :class:`FiniteCellSubsidence`, voids to ``topographic__elevation`` over
  time steps;
* :mod:`~landlab_subsidence.components.tectonics`: :class:`BedrockDrop`
  (a block of bedrock drops) and :class:`CoverSubsidence` (the cover over a
  moving bedrock settles into the gap).
"""

from landlab_subsidence.components.subsidence import FiniteCellSubsidence
from landlab_subsidence.components.tectonics import BedrockDrop
from landlab_subsidence.components.tectonics import CoverSubsidence

__all__ = ["BedrockDrop", "CoverSubsidence", "FiniteCellSubsidence"]
