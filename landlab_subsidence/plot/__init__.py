"""Pictures of subsidence, deformation indices, damage, sections and fits.

Plots on matplotlib and Landlab's ``imshow_grid``, all with the same look
(axes named with their units, a centred title, plain coordinates, in
kilometres when projected, with tick labels that fit; maps north up):

* :mod:`~landlab_subsidence.plot.maps`: subsidence contoured over the
  hillshaded land surface (:func:`subsidence_map`, at :func:`round_levels`),
  the shaded land surface coloured by elevation with the subsidence
  contoured over it (:func:`topography_map`), arrows of horizontal surface
  displacement (:func:`displacement_quiver`), damage categories with a
  legend (:func:`damage_category_map`);
* :mod:`~landlab_subsidence.plot.profiles`: subsidence, tilt, strain and
  horizontal displacement along a line (:func:`profile`) or through the
  deepest point (:func:`deepest_profile`), and subsidence against time at
  chosen points of a run (:func:`subsidence_history`);
* :mod:`~landlab_subsidence.plot.sections`: the displacement vectors of the
  medium in a vertical section (:func:`section_plot`, like the paper's
  Fig. 14);
* :mod:`~landlab_subsidence.plot.calibration`: a calibration's observed
  against modelled subsidence along the trough's main sections
  (:func:`calibration_profiles`);
* ``landlab_subsidence.plot._style``: the look they share (private).

Each draws on the Axes it is given (or on new ones) and returns them; the
profiles and :func:`calibration_profiles` return their Figure. The PNG files
of a scenario run are written by :mod:`landlab_subsidence.scenario.outputs`.
"""

from landlab_subsidence.plot.calibration import calibration_profiles
from landlab_subsidence.plot.maps import CATEGORY_COLORS
from landlab_subsidence.plot.maps import damage_category_map
from landlab_subsidence.plot.maps import displacement_quiver
from landlab_subsidence.plot.maps import round_levels
from landlab_subsidence.plot.maps import subsidence_map
from landlab_subsidence.plot.maps import topography_map
from landlab_subsidence.plot.profiles import deepest_profile
from landlab_subsidence.plot.profiles import profile
from landlab_subsidence.plot.profiles import subsidence_history
from landlab_subsidence.plot.sections import section_plot

__all__ = [
    "CATEGORY_COLORS",
    "calibration_profiles",
    "damage_category_map",
    "deepest_profile",
    "displacement_quiver",
    "profile",
    "round_levels",
    "section_plot",
    "subsidence_history",
    "subsidence_map",
    "topography_map",
]
