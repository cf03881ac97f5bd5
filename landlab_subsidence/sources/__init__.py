"""Where the voids come from: seams, mining plans and their schedules.

* :mod:`~landlab_subsidence.sources.geometry`: polygons and the exact share
  of each node's cell they cover;
* :mod:`~landlab_subsidence.sources.seam`: :class:`Seam` (roof and thickness
  in space) and :class:`Void` (what a source opened);
* :mod:`~landlab_subsidence.sources.mining`: :class:`Panel`,
  :class:`Longwall`, :class:`RoomAndPillar`;
* :mod:`~landlab_subsidence.sources.schedule`: :class:`Schedule`, several
  sources feeding the subsidence component.
"""

from landlab_subsidence.sources.mining import Longwall
from landlab_subsidence.sources.mining import Panel
from landlab_subsidence.sources.mining import RoomAndPillar
from landlab_subsidence.sources.schedule import Schedule
from landlab_subsidence.sources.seam import Seam
from landlab_subsidence.sources.seam import Void

__all__ = ["Longwall", "Panel", "RoomAndPillar", "Schedule", "Seam", "Void"]
