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

import functools
import math
import os
import pathlib

import numpy as np
import yaml
from landlab.bmi import wrap_as_bmi
from landlab.core import load_params

from landlab_subsidence._checks import MAX_NODES
from landlab_subsidence._checks import MAX_STEPS
from landlab_subsidence.components.subsidence import FiniteCellSubsidence

__all__ = [
    "SAMPLE_CONFIG",
    "VOID_INPUTS",
    "BmiError",
    "BmiNameError",
    "BmiValueError",
    "FiniteCellSubsidenceBmi",
]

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


class BmiError(RuntimeError):
    """A :class:`FiniteCellSubsidenceBmi` used out of order, or given a bad value.

    Raised before anything changes; the message names the method and what
    was wrong (a call before ``initialize`` or after ``finalize``...).

    Examples
    --------
    >>> from landlab_subsidence.bmi import FiniteCellSubsidenceBmi
    >>> FiniteCellSubsidenceBmi().update()
    Traceback (most recent call last):
    ...
    landlab_subsidence.bmi.BmiError: update: the model is not initialized; call \
initialize(config_file) first
    """


class BmiValueError(BmiError, ValueError):
    """A bad argument or configuration: a :class:`BmiError` and a ValueError."""


class BmiNameError(BmiValueError, KeyError):
    """An unknown variable name (also a KeyError, as Landlab's wrapper raised)."""

    def __str__(self) -> str:  # the message, not KeyError's repr of it
        return str(self.args[0]) if self.args else ""


# The methods that need the model initialize makes (and not yet finalized).
_NEED_A_MODEL = (
    "update",
    "update_frac",
    "update_until",
    "finalize",
    "get_current_time",
    "get_start_time",
    "get_end_time",
    "get_time_step",
    "get_time_units",
    "get_var_grid",
    "get_var_itemsize",
    "get_var_nbytes",
    "get_var_type",
    "get_var_units",
    "get_var_location",
    "get_value",
    "get_value_ref",
    "get_value_ptr",
    "get_value_at_indices",
    "set_value",
    "set_value_at_indices",
    "get_grid_rank",
    "get_grid_size",
    "get_grid_type",
    "get_grid_shape",
    "get_grid_spacing",
    "get_grid_origin",
    "get_grid_x",
    "get_grid_y",
    "get_grid_z",
    "get_grid_node_count",
    "get_grid_edge_count",
    "get_grid_face_count",
    "get_grid_edge_nodes",
    "get_grid_face_nodes",
    "get_grid_face_edges",
    "get_grid_nodes_per_face",
)

# ... and of these, those that take a variable's name first.
_TAKE_A_NAME = tuple(
    m for m in _NEED_A_MODEL if m.startswith(("get_var_", "get_value", "set_value"))
)


def _guarded(method_name: str, method):
    """``method``, refusing to run before ``initialize`` or after ``finalize``,
    and (for a method that takes one) refusing an unknown variable name."""
    takes_name = method_name in _TAKE_A_NAME

    takes_grid = method_name.startswith("get_grid_")

    @functools.wraps(method)
    def guarded(self, *args, **kwargs):
        self._check_usable(method_name)
        if takes_name:
            name = args[0] if args else kwargs.get("name")
            self._check_name(method_name, name)
        if takes_grid:
            grid = args[0] if args else kwargs.get("grid")
            # (get_grid_shape(7, ...) gave [0, 0])
            if isinstance(grid, bool) or not isinstance(grid, int | np.integer) or grid:
                raise BmiValueError(
                    f"{method_name}: no grid {grid!r} (the model has one grid, 0)"
                )
        return method(self, *args, **kwargs)

    return guarded


def _number(value, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.number):
        raise BmiValueError(f"{what} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise BmiValueError(f"{what} must be finite, got {value!r}")
    return value


def _config_label(config_file) -> str:
    """``config_file 'path'`` for messages (not the whole text of a YAML string)."""
    if isinstance(config_file, str) and "\n" in config_file:
        return "config_file (YAML text)"
    return f"config_file {config_file!r}"


def _check_clock(label: str, params) -> None:
    """Refuse a clock section that Landlab's TimeStepper would run wrongly."""
    where = f"{label}: clock"
    clock = params.get("clock")
    if not isinstance(clock, dict):
        return  # the missing section is reported by initialize
    unknown = sorted(set(clock) - {"start", "stop", "step", "units"})
    if unknown:
        raise BmiValueError(
            f"{where} has unknown key {unknown[0]!r} (known: start, stop, step, units)"
        )
    start = _number(clock.get("start", 0.0), f"{where} start")
    step = _number(clock.get("step", 1.0), f"{where} step")
    if not step > 0.0:
        raise BmiValueError(f"{where} step must be positive, got {step!r}")
    if clock.get("stop") is not None:
        stop = _number(clock["stop"], f"{where} stop")
        if stop < start:
            raise BmiValueError(
                f"{where} stop ({stop!r}) must not be before start ({start!r})"
            )
    if not isinstance(clock.get("units", "s"), str):
        raise BmiValueError(f"{where} units must be text, got {clock['units']!r}")


def _one_line(err: BaseException) -> str:
    """An error's message on one line."""
    return " ".join(str(err).split())


def _check_grid_size(label: str, params) -> None:
    """Refuse a grid section of more than :data:`MAX_NODES` nodes, before
    Landlab allocates it (10^6 x 10^6 asked for 7 TiB a field)."""
    grid = params.get("grid")
    if not isinstance(grid, dict):
        return  # the missing section is reported by initialize
    for kind, args in grid.items():
        shape = args[0] if isinstance(args, list) and args else None
        if isinstance(args, dict):
            shape = args.get("shape")
        if not (
            isinstance(shape, list | tuple)
            and shape
            and all(isinstance(n, int) and not isinstance(n, bool) for n in shape)
        ):
            continue  # Landlab's own checks name what is wrong with it
        nodes = math.prod(shape)
        if nodes > MAX_NODES:
            raise BmiValueError(
                f"{label}: grid {kind} of shape {list(shape)} would have "
                f"{nodes:.3g} nodes; the model takes at most {MAX_NODES:.0e} "
                "(MAX_NODES)"
            )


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
        self._finalized = False

    def _check_usable(self, method: str) -> None:
        """Refuse a call before ``initialize`` or after ``finalize``."""
        if self._finalized:
            raise BmiError(
                f"{method}: the model is finalized; initialize it again to use it"
            )
        if self._base is None or self._clock is None:
            raise BmiError(
                f"{method}: the model is not initialized; call "
                "initialize(config_file) first"
            )

    def _check_name(self, method: str, name) -> None:
        """Refuse a name that is neither an input nor an output variable."""
        known = set(self.get_input_var_names()) | set(self.get_output_var_names())
        if not isinstance(name, str) or name not in known:
            raise BmiNameError(
                f"{method}: unknown variable {name!r} (known: "
                f"{', '.join(sorted(known))})"
            )

    def _field(self, name: str) -> np.ndarray:
        at = self._info[name]["mapping"]
        return self._base.grid[at][name]

    def _destination(self, method: str, name: str, dest, size: int) -> np.ndarray:
        """``dest`` checked: a numpy array of ``size`` items that holds the
        variable's values without loss (no int32 for float64)."""
        source = self._field(name).dtype
        if not isinstance(dest, np.ndarray):
            raise BmiValueError(
                f"{method}: dest must be a numpy array, got {type(dest).__name__}"
            )
        if not np.can_cast(source, dest.dtype, casting="safe"):
            raise BmiValueError(
                f"{method}: dest of dtype {dest.dtype} cannot hold {name} "
                f"({source}) without loss; give a {source} array"
            )
        if dest.size != size:
            raise BmiValueError(
                f"{method}: dest must have {size} items for {name}, got {dest.size}"
            )
        return dest

    def _indices(self, method: str, name: str, inds) -> np.ndarray:
        """``inds`` as a flat array of node indices, each in [0, size)."""
        n = self._field(name).size
        inds = np.asarray(inds)
        if inds.dtype == bool or not (
            inds.size == 0 or np.issubdtype(inds.dtype, np.integer)
        ):
            raise BmiValueError(
                f"{method}: inds must be integers, got dtype {inds.dtype}"
            )
        inds = inds.reshape(-1).astype(np.intp)
        bad = (inds < 0) | (inds >= n)
        if np.any(bad):
            raise BmiValueError(
                f"{method}: index {int(inds[bad][0])} of {name} is out of range "
                f"[0, {n}) (negative indices do not wrap)"
            )
        return inds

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
            # that a path which looks like one does not exist, or is no file
            if "\n" not in text and ": " not in text:
                from landlab_subsidence._checks import regular_file

                try:
                    regular_file(text, "config_file")  # a FIFO, /dev/zero
                except ValueError as err:
                    raise BmiValueError(str(err)) from None
                if not os.path.isfile(text):
                    raise FileNotFoundError(f"config_file: no such file {text!r}")
            config_file = text
        elif hasattr(config_file, "read"):
            config_file = config_file.read()  # read once, parsed twice
        else:  # (None raised a TypeError from os.stat)
            raise BmiValueError(
                "config_file must be a path, YAML text or a file-like object, got "
                f"{type(config_file).__name__}"
            )
        label = _config_label(config_file)
        try:
            params = load_params(config_file)
        except (ValueError, yaml.YAMLError) as err:
            # (YAML's messages quote the text over several lines)
            raise BmiValueError(f"{label}: {_one_line(err)}") from None
        if not isinstance(params, dict):
            raise BmiValueError(f"{label} is not a YAML mapping of sections")
        _check_clock(label, params)
        _check_grid_size(label, params)
        # nothing of a previous model is lost if this configuration fails
        before = (self._base, self._clock)
        try:
            super().initialize(config_file)
        except KeyError as err:
            self._base, self._clock = before
            raise BmiValueError(f"{label} has no {err.args[0]!r} section") from None
        except (TypeError, ValueError, yaml.YAMLError) as err:
            self._base, self._clock = before
            raise BmiValueError(f"{label}: {_one_line(err)}") from None
        except Exception as err:  # Landlab's grid and field builders' own
            # (an IndexError from a plane's normal of two numbers...)
            self._base, self._clock = before
            raise BmiValueError(
                f"{label}: {type(err).__name__}: {_one_line(err)}"
            ) from None
        self._finalized = False
        at_node = self._base.grid.at_node
        for name, value in VOID_INPUTS.items():
            if name not in at_node:
                self._base.grid.add_full(name, value, at="node", dtype=float)

    def update(self) -> None:
        """Run the component one clock step; refuse a step past the end time.

        Raises
        ------
        BmiError
            If the step would end after ``get_end_time()`` (a RuntimeError),
            or the model is not initialized or finalized; nothing changes.

        Examples
        --------
        >>> from landlab_subsidence.bmi import SAMPLE_CONFIG, FiniteCellSubsidenceBmi
        >>> model = FiniteCellSubsidenceBmi()
        >>> model.initialize(str(SAMPLE_CONFIG))
        >>> model.update_until(10.0)
        >>> model.update()
        Traceback (most recent call last):
        ...
        landlab_subsidence.bmi.BmiError: update: a step of 1.0 from 10.0 would end \
after the end time 10.0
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
            raise BmiError(
                f"update: a step of {step} from {now} would end after the end "
                f"time {stop}"
            )
        super().update()

    def update_until(self, then: float) -> None:
        """Run the component up to time ``then`` exactly, and stop there.

        Whole clock steps, then the fraction of one that is left.

        Raises
        ------
        BmiValueError
            If ``then`` is not a number, is before the current time or after
            the end time, or is more than :data:`MAX_STEPS` (10^7) clock
            steps away (a ValueError); nothing changes.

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
        landlab_subsidence.bmi.BmiValueError: update_until: 20.0 is after the end \
time 10.0
        >>> model.get_current_time()
        2.5
        """
        then = _number(then, "update_until: then")
        now, stop = self.get_current_time(), self.get_end_time()
        tolerance = _TIME_TOLERANCE * max(1.0, abs(then))
        if then < now - tolerance:
            raise BmiValueError(
                f"update_until: {then} is before the current time {now}"
            )
        if stop is not None and then > stop + tolerance:
            raise BmiValueError(f"update_until: {then} is after the end time {stop}")
        step = self.get_time_step()
        steps = (then - now) / step
        if not steps <= MAX_STEPS:
            # a clock step of 1e-7 to a time of 10 is 10^8 steps: hours
            raise BmiValueError(
                f"update_until: {then} is {steps:.3g} clock steps of {step} from "
                f"{now}; update_until takes at most {MAX_STEPS:.0e} (MAX_STEPS)"
            )
        for _ in range(int(math.floor(steps + _TIME_TOLERANCE))):
            self.update()
        rest = then - self.get_current_time()
        if rest > tolerance:
            self.update_frac(rest / step)
        # land on the requested time itself, not on a sum of steps
        self._clock._time = then

    def update_frac(self, frac: float) -> None:
        """Run the component a fraction ``frac`` (in (0, 1]) of a clock step.

        Raises
        ------
        BmiValueError
            If ``frac`` is not a number in (0, 1]; nothing changes.
        """
        frac = _number(frac, "update_frac: frac")
        if not 0.0 < frac <= 1.0 + _TIME_TOLERANCE:
            raise BmiValueError(f"update_frac: frac must be in (0, 1], got {frac!r}")
        super().update_frac(frac)

    def finalize(self) -> None:
        """End the model's use: every later call but ``initialize`` is refused.

        Examples
        --------
        >>> from landlab_subsidence.bmi import SAMPLE_CONFIG, FiniteCellSubsidenceBmi
        >>> model = FiniteCellSubsidenceBmi()
        >>> model.initialize(str(SAMPLE_CONFIG))
        >>> model.finalize()
        >>> model.update()
        Traceback (most recent call last):
        ...
        landlab_subsidence.bmi.BmiError: update: the model is finalized; initialize \
it again to use it
        """
        if self._finalized:
            return
        self._check_usable("finalize")
        super().finalize()
        self._finalized = True

    def get_value(self, name: str, dest: np.ndarray) -> np.ndarray:
        """Copy a variable's values into ``dest`` (a flat array of its size).

        Raises
        ------
        BmiNameError
            If ``name`` is no variable of the model.
        BmiValueError
            If ``dest`` is no numpy array of the variable's size, or its dtype
            cannot hold the values without loss (an int32 array for float64
            values); ``dest`` is left as it was.
        """
        values = self._field(name)
        dest = self._destination("get_value", name, dest, values.size)
        dest.reshape(-1)[:] = values.reshape(-1)
        return dest

    def get_value_at_indices(self, name: str, dest: np.ndarray, inds) -> np.ndarray:
        """Copy a variable's values at ``inds`` (each in [0, size)) into ``dest``.

        Raises
        ------
        BmiNameError, BmiValueError
            As :meth:`get_value`, and for an index that is out of range
            (negative ones included: they do not wrap around).
        """
        inds = self._indices("get_value_at_indices", name, inds)
        dest = self._destination("get_value_at_indices", name, dest, inds.size)
        dest.reshape(-1)[:] = self._field(name).reshape(-1)[inds]
        return dest

    def set_value(self, name: str, values) -> None:
        """Set an input variable's values (an array of its size, any shape).

        Raises
        ------
        BmiNameError
            If ``name`` is no variable of the model, or an output only (a
            KeyError too).
        BmiValueError
            If ``values`` does not have one value per item; nothing changes.
        """
        values = np.asarray(values)
        size = self._field(name).size
        if name not in self.get_input_var_names():
            # (Landlab's wrapper raised a bare KeyError)
            raise BmiNameError(
                f"set_value: {name} is not an input item (it is an output: the "
                "model sets it)"
            )
        if values.size != size:
            raise BmiValueError(
                f"set_value: {name} takes {size} values, got {values.size}"
            )
        super().set_value(name, values)

    def set_value_at_indices(self, name: str, inds, src) -> None:
        """Set an input variable's values at ``inds`` (each in [0, size)).

        Raises
        ------
        BmiNameError
            If ``name`` is no variable of the model, or an output only.
        BmiValueError
            If an index is out of range (negative ones do not wrap around),
            or ``src`` does not have one value per index; nothing changes.
        """
        if name not in self.get_input_var_names():
            raise BmiNameError(f"set_value_at_indices: {name} is not an input item")
        inds = self._indices("set_value_at_indices", name, inds)
        src = np.asarray(src).reshape(-1)
        if src.size != inds.size:
            raise BmiValueError(
                f"set_value_at_indices: {inds.size} indices but {src.size} values "
                f"for {name}"
            )
        super().set_value_at_indices(name, inds, src)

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


for _method in _NEED_A_MODEL:
    if _method != "finalize":
        setattr(
            FiniteCellSubsidenceBmi,
            _method,
            _guarded(_method, getattr(FiniteCellSubsidenceBmi, _method)),
        )
del _method
