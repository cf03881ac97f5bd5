"""A Basic Model Interface (BMI) for :class:`FiniteCellSubsidence`.

Frameworks that couple models through the BMI (pymt, and drivers written in
any language with BMI bindings) drive the component through
:class:`FiniteCellSubsidenceBmi`: Landlab's own wrapper,
:func:`landlab.bmi.wrap_as_bmi`, with the component's optional void inputs
made reachable. :data:`SAMPLE_CONFIG` is a configuration file for its
``initialize`` (grid, clock, component parameters, initial topography) that
ships with the package.
"""

from __future__ import annotations

import pathlib

import numpy as np
from landlab.bmi import wrap_as_bmi

from landlab_subsidence.components.subsidence import FiniteCellSubsidence

__all__ = ["SAMPLE_CONFIG", "VOID_INPUTS", "FiniteCellSubsidenceBmi"]

#: Path of the sample configuration file for ``FiniteCellSubsidenceBmi``.
SAMPLE_CONFIG = (
    pathlib.Path(__file__).parent / "data" / "finite_cell_subsidence_bmi.yaml"
)

#: The component's optional input fields, exposed as BMI input variables, with
#: the value each takes where ``initialize`` has to create it. A rate of zero
#: opens no void; a roof elevation of NaN is "not given", so a driver that
#: sets a rate without a roof is told so at the next ``update``.
VOID_INPUTS = {"void__opening_rate": 0.0, "void__roof_elevation": np.nan}


class FiniteCellSubsidenceBmi(wrap_as_bmi(FiniteCellSubsidence)):
    """Basic Model Interface for the FiniteCellSubsidence component.

    ``initialize(config_file)`` reads a YAML file in the format of
    :func:`landlab.bmi.wrap_as_bmi`: a ``grid`` section for
    :func:`landlab.create_grid` (with the initial ``topographic__elevation``
    among its fields), a ``clock`` section (``start``, ``stop``, ``step``,
    ``units``) and a ``finite_cell_subsidence`` section with the component's
    keyword parameters. :data:`SAMPLE_CONFIG` is one. ``update()`` runs the
    component for one clock step.

    This is Landlab's wrapper with two additions, both needed for an outside
    driver to open voids:

    * Landlab's wrapper lists only *required* input fields as BMI inputs; the
      void inputs of this component, ``void__opening_rate`` and
      ``void__roof_elevation``, are optional fields, so they are added to
      the input variables and ``set_value`` accepts them.
    * Landlab creates an optional field only when a user does, but a BMI
      input variable must exist to be described and set. ``initialize``
      creates whichever of the two the configuration's grid section did not,
      a rate of 0 (no void opens) and a roof elevation of NaN (no roof
      given: setting a positive rate where no roof was set is an error at
      the next ``update``, naming ``void__roof_elevation``). Fields the
      configuration does create are left as it made them.

    ``get_input_var_name_count`` and ``get_output_var_name_count`` repeat
    ``get_input_item_count`` and ``get_output_item_count`` under the names of
    BMI 1.0, which ``bmi-tester`` still probes before it checks the lists of
    names.

    Examples
    --------
    Open a void 40 m below the surface under the middle of the sample grid,
    at 0.5 m a year, and run two years:

    >>> import numpy as np
    >>> from landlab_subsidence.bmi import SAMPLE_CONFIG, FiniteCellSubsidenceBmi
    >>> model = FiniteCellSubsidenceBmi()
    >>> model.initialize(str(SAMPLE_CONFIG))
    >>> for name in sorted(model.get_input_var_names()):
    ...     print(name, model.get_var_units(name))
    boundary_condition_flag
    topographic__elevation m
    void__opening_rate m/yr
    void__roof_elevation m
    >>> n = model.get_grid_size(0)
    >>> z = model.get_value("topographic__elevation", np.empty(n))
    >>> mid = n // 2
    >>> model.set_value_at_indices("void__opening_rate", [mid], np.array([0.5]))
    >>> model.set_value_at_indices("void__roof_elevation", [mid], z[[mid]] - 40.0)
    >>> model.update()
    >>> model.update()
    >>> model.get_current_time(), model.get_time_units()
    (2.0, 'yr')
    >>> w = model.get_value("topographic__subsidence", np.empty(n))

    The volume subsided is what Knothe's time function lets through of the
    ``q = 0.9`` of each year's 50 m3 of void that reaches the surface
    (``c = 0.5`` per year):

    >>> q, c = 0.9, 0.5
    >>> expected = q * 50.0 * ((1 - np.exp(-2 * c)) + (1 - np.exp(-c)))
    >>> bool(np.isclose(w.sum() * 10.0 * 10.0, expected, rtol=1e-12, atol=0.0))
    True
    >>> model.finalize()
    """

    def __init__(self):
        super().__init__()
        self._input_var_names = tuple(
            sorted(set(self._input_var_names) | set(VOID_INPUTS))
        )

    def initialize(self, config_file) -> None:
        """Create the grid, the clock and the component from a YAML file.

        Parameters
        ----------
        config_file : str or file_like
            Path to a YAML configuration file, its contents, or a file-like
            object (see the class docstring and :data:`SAMPLE_CONFIG`).

        Examples
        --------
        The sample configuration creates neither void input, so
        ``initialize`` adds both, with no void open and no roof given:

        >>> import numpy as np
        >>> from landlab_subsidence.bmi import SAMPLE_CONFIG, FiniteCellSubsidenceBmi
        >>> model = FiniteCellSubsidenceBmi()
        >>> model.initialize(str(SAMPLE_CONFIG))
        >>> n = model.get_grid_size(0)
        >>> rate = model.get_value("void__opening_rate", np.empty(n))
        >>> roof = model.get_value("void__roof_elevation", np.empty(n))
        >>> n, float(rate.max()), bool(np.isnan(roof).all())
        (651, 0.0, True)
        >>> model.get_start_time(), model.get_end_time()
        (0.0, 10.0)
        """
        super().initialize(config_file)
        at_node = self._base.grid.at_node
        for name, value in VOID_INPUTS.items():
            if name not in at_node:
                self._base.grid.add_full(name, value, at="node", dtype=float)

    def get_input_var_name_count(self) -> int:
        """Number of input variables (BMI 1.0 name of ``get_input_item_count``).

        Returns
        -------
        int
            ``len(self.get_input_var_names())``.

        Examples
        --------
        >>> from landlab_subsidence.bmi import FiniteCellSubsidenceBmi
        >>> model = FiniteCellSubsidenceBmi()
        >>> model.get_input_var_name_count(), len(model.get_input_var_names())
        (4, 4)
        """
        return self.get_input_item_count()

    def get_output_var_name_count(self) -> int:
        """Number of output variables (BMI 1.0 name of ``get_output_item_count``).

        Returns
        -------
        int
            ``len(self.get_output_var_names())``.

        Examples
        --------
        >>> from landlab_subsidence.bmi import FiniteCellSubsidenceBmi
        >>> model = FiniteCellSubsidenceBmi()
        >>> model.get_output_var_name_count(), len(model.get_output_var_names())
        (6, 6)
        """
        return self.get_output_item_count()
