"""The members of an ensemble: dotted overrides of a scenario, listed or sampled.

A member is a mapping of dotted scenario keys to values,
``{"subsidence.cell_height": 8.0, "sources.panel.advance_rate": 40.0}``;
:func:`apply_overrides` sets them in the parsed scenario mapping, which the
scenario schema then validates as it validates any scenario. A members file
(:func:`read_members`) lists members, or gives ranges and a sampling rule
with a seed (:func:`sample_members`).
"""

from __future__ import annotations

import copy
import itertools
import math
import os
import pathlib
import tomllib
from collections.abc import Mapping

import numpy as np
from scipy.stats import qmc

from landlab_subsidence._checks import positive_integer

__all__ = [
    "SAMPLING_RULES",
    "apply_overrides",
    "check_members",
    "read_members",
    "sample_members",
]

#: How :func:`sample_members` draws members from ranges.
SAMPLING_RULES = ("grid", "uniform", "latin_hypercube")

#: The most members a sample may draw (``[sample] size``, or the combinations
#: of the grid rule): 10^5, refused before any is drawn.
MAX_MEMBERS = 10**5


def _flat(mapping: Mapping, prefix: str = "") -> dict:
    """Nested tables as dotted keys (``{"a": {"b": 1}}`` is ``{"a.b": 1}``)."""
    out = {}
    for key, value in mapping.items():
        if not isinstance(key, str) or not key:
            raise ValueError(f"a member's keys must be non-empty strings, got {key!r}")
        dotted = f"{prefix}{key}"
        if isinstance(value, Mapping) and value:
            out.update(_flat(value, dotted + "."))
        else:
            out[dotted] = value
    return out


def check_members(members) -> list[dict]:
    """The members as a list of flat dicts of dotted keys, or a clear error.

    Examples
    --------
    >>> check_members([{"subsidence": {"cell_height": 8.0}}, {}])
    [{'subsidence.cell_height': 8.0}, {}]
    >>> check_members({"subsidence.cell_height": 8.0})
    Traceback (most recent call last):
    ...
    TypeError: members must be a list of mappings of dotted keys to values, got a dict
    """
    if isinstance(members, Mapping | str | bytes) or not hasattr(members, "__iter__"):
        raise TypeError(
            "members must be a list of mappings of dotted keys to values, got a "
            f"{type(members).__name__}"
        )
    out = []
    for i, member in enumerate(members):
        if not isinstance(member, Mapping):
            raise TypeError(
                f"members[{i}] must be a mapping of dotted keys to values, got "
                f"{member!r}"
            )
        flat = _flat(member)
        for key in flat:
            if any(not part for part in key.split(".")):
                raise ValueError(f"members[{i}]: {key!r} is not a dotted key")
        out.append(flat)
    if not out:
        raise ValueError("members is empty: give at least one member")
    return out


def apply_overrides(raw: Mapping, overrides: Mapping) -> dict:
    """A copy of the scenario mapping ``raw`` with the dotted ``overrides`` set.

    Tables on a key's way that the scenario lacks are created (a member may
    add a process or a source); a key whose way runs through a value that is
    not a table is refused. The result is a scenario mapping for
    :func:`~landlab_subsidence.scenario.load_scenario`, which checks it.

    Examples
    --------
    >>> raw = {"subsidence": {"cell_height": 10.0}, "time": {"dt": 1.0}}
    >>> apply_overrides(raw, {"subsidence.cell_height": 8.0, "time.steps": 3})
    {'subsidence': {'cell_height': 8.0}, 'time': {'dt': 1.0, 'steps': 3}}
    >>> apply_overrides(raw, {"time.dt.days": 3})
    Traceback (most recent call last):
    ...
    ValueError: override 'time.dt.days': [time] dt is not a table
    """
    out = copy.deepcopy(dict(raw))
    for dotted, value in _flat(overrides).items():
        *path, key = dotted.split(".")
        table = out
        for depth, part in enumerate(path):
            table = table.setdefault(part, {})
            if not isinstance(table, dict):
                where = ".".join(path[:depth]) or "scenario"
                raise ValueError(
                    f"override {dotted!r}: [{where}] {part} is not a table"
                )
        table[key] = copy.deepcopy(value)
    return out


def sample_members(
    ranges: Mapping,
    rule: str = "latin_hypercube",
    size: int | None = None,
    seed: int | None = None,
) -> list[dict]:
    """Members drawn from ranges of dotted keys.

    Parameters
    ----------
    ranges : mapping
        For ``"uniform"`` and ``"latin_hypercube"``, each dotted key's
        ``[low, high]``; for ``"grid"``, each key's list of values.
    rule : {"grid", "uniform", "latin_hypercube"}
        ``"grid"``: every combination of the values, the last key varying
        fastest; ``"uniform"``: independent uniform draws; ``"latin_hypercube"``:
        a Latin hypercube (:class:`scipy.stats.qmc.LatinHypercube`), each range
        cut into ``size`` strata and every stratum drawn once.
    size : int
        Number of members (not for ``"grid"``), at most :data:`MAX_MEMBERS`;
        the grid rule's combinations are limited to as many.
    seed : int
        Seed of the draws (not for ``"grid"``); the same seed, the same members.

    Returns
    -------
    list of dict

    Examples
    --------
    >>> sample_members({"subsidence.cell_height": [8.0, 12.0],
    ...                 "time.steps": [5, 10]}, rule="grid")
    [{'subsidence.cell_height': 8.0, 'time.steps': 5},
     {'subsidence.cell_height': 8.0, 'time.steps': 10},
     {'subsidence.cell_height': 12.0, 'time.steps': 5},
     {'subsidence.cell_height': 12.0, 'time.steps': 10}]
    >>> members = sample_members({"subsidence.cell_height": [8.0, 12.0]},
    ...                          size=4, seed=1)
    >>> sorted(int(m["subsidence.cell_height"]) for m in members)  # one a stratum
    [8, 9, 10, 11]
    """
    if rule not in SAMPLING_RULES:
        raise ValueError(
            f"rule must be one of {', '.join(SAMPLING_RULES)}, got {rule!r}"
        )
    ranges = _flat(ranges) if ranges else {}
    if not ranges:
        raise ValueError("ranges is empty: give at least one dotted key")
    keys = list(ranges)
    if rule == "grid":
        for key, values in ranges.items():
            if not isinstance(values, list) or not values:
                raise ValueError(
                    f"ranges[{key!r}] must be a non-empty list of values for the "
                    f"grid rule, got {values!r}"
                )
        if size is not None or seed is not None:
            raise ValueError("the grid rule takes neither size nor seed")
        count = math.prod(len(values) for values in ranges.values())
        if count > MAX_MEMBERS:
            raise ValueError(
                f"the grid rule's ranges make {count} combinations; a sample "
                f"takes at most {MAX_MEMBERS} members"
            )
        return [
            dict(zip(keys, combination, strict=True))
            for combination in itertools.product(*ranges.values())
        ]
    size = positive_integer(size, "size")
    if size > MAX_MEMBERS:
        raise ValueError(f"size must be at most {MAX_MEMBERS} members, got {size}")
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ValueError(f"seed must be an integer, got {seed!r}")
    low, high = [], []
    for key, bounds in ranges.items():
        ok = isinstance(bounds, list) and len(bounds) == 2
        ok = ok and all(
            isinstance(b, int | float) and not isinstance(b, bool) for b in bounds
        )
        if not ok or not bounds[0] < bounds[1]:
            raise ValueError(
                f"ranges[{key!r}] must be [low, high] with low < high, got {bounds!r}"
            )
        low.append(float(bounds[0]))
        high.append(float(bounds[1]))
    if rule == "uniform":
        unit = np.random.default_rng(seed).random((size, len(keys)))
    else:
        unit = qmc.LatinHypercube(d=len(keys), rng=np.random.default_rng(seed)).random(
            size
        )
    values = qmc.scale(unit, low, high)
    return [{key: float(v) for key, v in zip(keys, row, strict=True)} for row in values]


def read_members(path: str | os.PathLike) -> list[dict]:
    """Read the members of an ensemble from a TOML file.

    Either a list of members, each an array-of-tables entry whose keys are
    dotted scenario keys (quoted, or as TOML's own dotted keys)::

        [[member]]
        "subsidence.cell_height" = 8.0
        sources.panel.advance_rate = 40.0

        [[member]]
        "subsidence.cell_height" = 12.0

    or a ``[sample]`` table: ``rule`` (``"grid"``, ``"uniform"`` or
    ``"latin_hypercube"``, the default), ``size`` and ``seed`` (not for the
    grid) and a ``[sample.ranges]`` table of dotted keys (see
    :func:`sample_members`)::

        [sample]
        rule = "latin_hypercube"
        size = 16
        seed = 1
        [sample.ranges]
        "subsidence.cell_height" = [8.0, 12.0]

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "members.toml"
    >>> _ = path.write_text('[[member]]\\n"subsidence.cell_height" = 8.0\\n'
    ...                     '[[member]]\\nsubsidence.cell_height = 12.0\\n')
    >>> read_members(path)
    [{'subsidence.cell_height': 8.0}, {'subsidence.cell_height': 12.0}]
    """
    from landlab_subsidence._checks import regular_file

    path = pathlib.Path(path)
    try:
        regular_file(path, "the members file")  # a FIFO blocks, a device never ends
    except ValueError as err:
        raise ValueError(f"{path.name}: {err}") from None
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise ValueError(f"{path}: cannot read the members ({err.strerror})") from None
    except UnicodeDecodeError as err:
        line = path.read_bytes()[: err.start].count(b"\n") + 1
        raise ValueError(
            f"{path.name}: not UTF-8 text (byte 0x{err.object[err.start]:02x} on "
            f"line {line}); TOML files are UTF-8: save it as UTF-8"
        ) from None
    except tomllib.TOMLDecodeError as err:
        raise ValueError(f"{path.name}: not valid TOML ({err})") from None
    unknown = sorted(set(raw) - {"member", "sample"})
    if unknown or ("member" in raw) == ("sample" in raw):
        raise ValueError(
            f"{path.name}: give either [[member]] tables or one [sample] table"
            + (f" (unknown: {', '.join(unknown)})" if unknown else "")
        )
    try:
        if "member" in raw:
            return check_members(raw["member"])
        sample = dict(raw["sample"])
        ranges = sample.pop("ranges", None)
        rule = sample.pop("rule", "latin_hypercube")
        size, seed = sample.pop("size", None), sample.pop("seed", None)
        if sample:
            raise ValueError(f"[sample] has unknown keys: {', '.join(sorted(sample))}")
        if not isinstance(ranges, Mapping):
            raise ValueError("[sample] needs a [sample.ranges] table")
        return sample_members(ranges, rule=rule, size=size, seed=seed)
    except (TypeError, ValueError) as err:
        raise ValueError(f"{path.name}: {err}") from None
