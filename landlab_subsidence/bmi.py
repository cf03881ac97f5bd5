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

import math
import os
import pathlib

import numpy as np
import yaml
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

# Times closer than this (relative) count as the same: sums of steps drift.
_TIME_TOLERANCE = 1e-9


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
        if isinstance(config_file, str | os.PathLike):
            text = os.fspath(config_file)
            # Landlab reads a string that is no file as YAML text: say plainly
            # that a path which looks like one does not exist
            if not os.path.isfile(text) and "\n" not in text and ": " not in text:
                raise FileNotFoundError(f"config_file: no such file {text!r}")
        try:
            super().initialize(config_file)
        except KeyError as err:
            raise ValueError(
                f"config_file {config_file!r} has no {err.args[0]!r} section"
            ) from None
        except (ValueError, yaml.YAMLError) as err:
            raise ValueError(f"config_file {config_file!r}: {err}") from None
        at_node = self._base.grid.at_node
        for name, value in VOID_INPUTS.items():
            if name not in at_node:
                self._base.grid.add_full(name, value, at="node", dtype=float)

    def update(self) -> None:
        """Run the component one clock step; refuse a step past the end time.

        Raises
        ------
        RuntimeError
            If the step would end after ``get_end_time()``; nothing changes.

        Examples
        --------
        >>> from landlab_subsidence.bmi import SAMPLE_CONFIG, FiniteCellSubsidenceBmi
        >>> model = FiniteCellSubsidenceBmi()
        >>> model.initialize(str(SAMPLE_CONFIG))
        >>> model.update_until(10.0)
        >>> model.update()
        Traceback (most recent call last):
        ...
        RuntimeError: update: a step of 1.0 from 10.0 would end after the end time 10.0
        >>> model.get_current_time()
        10.0
        """
        now, step, stop = (
            self.get_current_time(),
            self.get_time_step(),
            self.get_end_time(),
        )
        slack = _TIME_TOLERANCE * max(1.0, abs(stop or 0.0))
        if stop is not None and now + step > stop + slack:
            raise RuntimeError(
                f"update: a step of {step} from {now} would end after the end "
                f"time {stop}"
            )
        super().update()

    def update_until(self, then: float) -> None:
        """Run the component up to time ``then`` exactly, and stop there.

        Whole clock steps, then the fraction of one that is left.

        Raises
        ------
        ValueError
            If ``then`` is before the current time or after the end time;
            nothing changes.

        Examples
        --------
        >>> from landlab_subsidence.bmi import SAMPLE_CONFIG, FiniteCellSubsidenceBmi
        >>> model = FiniteCellSubsidenceBmi()
        >>> model.initialize(str(SAMPLE_CONFIG))
        >>> model.update_until(2.5)
        >>> model.get_current_time()
        2.5
        >>> model.update_until(20.0)
        Traceback (most recent call last):
        ...
        ValueError: update_until: 20.0 is after the end time 10.0
        >>> model.get_current_time()
        2.5
        """
        then = float(then)
        now, stop = self.get_current_time(), self.get_end_time()
        tolerance = _TIME_TOLERANCE * max(1.0, abs(then))
        if not math.isfinite(then) or then < now - tolerance:
            raise ValueError(
                f"update_until: {then} is before the current time {now}"
            )
        if stop is not None and then > stop + tolerance:
            raise ValueError(f"update_until: {then} is after the end time {stop}")
        step = self.get_time_step()
        for _ in range(int(math.floor((then - now) / step + _TIME_TOLERANCE))):
            self.update()
        rest = then - self.get_current_time()
        if rest > tolerance:
            self.update_frac(rest / step)
        # land on the requested time itself, not on a sum of steps
        self._clock._time = then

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
