"""No mutation of the default scenario raises anything but a ScenarioError.

Every key and table of the default scenario (on a small grid), and of a
tectonic variant of it, is replaced by
values of the wrong type or out of range, or removed, one at a time and then
several at once (seeded); :func:`load_scenario` and :func:`build_model` either
succeed or raise :class:`ScenarioError`, nothing else.
"""

import copy
import math
import random

import pytest

from landlab_subsidence.scenario import DEFAULT_SCENARIO
from landlab_subsidence.scenario import ScenarioError
from landlab_subsidence.scenario import build_model
from landlab_subsidence.scenario import load_scenario

MISSING = object()

#: What a key or table is replaced by: wrong types, extreme numbers, the
#: names of other kinds, and nothing at all.
VALUES = [
    MISSING,
    [],
    [1.0, 2.0],
    [[0, 0], [1, 0], [0, 1]],
    {},
    {"a": 1},
    "",
    "text",
    "panel",
    "bedrock_drop",
    "netcdf",
    "slope",
    True,
    False,
    0,
    -1,
    2.5,
    10**30,
    1e308,
    -1e308,
    1e-300,
    math.nan,
    math.inf,
]


def small_default():
    """The default scenario on a 13 x 17 grid of 100 m cells, without maps."""
    spec = copy.deepcopy(DEFAULT_SCENARIO)
    spec["grid"] = {"shape": [13, 17], "spacing": 100.0}
    spec["output"]["maps"] = False
    return spec


def small_tectonic():
    """The same, with a block of bedrock dropping under a soil cover instead."""
    spec = small_default()
    spec["cover"] = {"soil_depth": 30.0}
    spec["sources"] = {
        "block": {
            "type": "bedrock_drop",
            "polygon": [[500.0, -10.0], [900.0, -10.0], [900.0, 1300.0]],
            "throw": 5.0,
            "start": 1.0,
            "rate": 1.0,
        }
    }
    return spec


def paths(table, prefix=()):
    """Every key of a scenario, tables and the keys in them."""
    for key, value in table.items():
        yield (*prefix, key)
        if isinstance(value, dict):
            yield from paths(value, (*prefix, key))


def mutated(spec, path, value):
    spec = copy.deepcopy(spec)
    *parents, key = path
    table = spec
    for part in parents:
        table = table[part]
    if value is MISSING:
        del table[key]
    else:
        table[key] = copy.deepcopy(value)
    return spec


def check(spec):
    try:
        build_model(load_scenario(spec))
    except ScenarioError:
        pass


BASES = {"default": small_default, "tectonic": small_tectonic}


@pytest.mark.parametrize("base", BASES)
def test_the_bases_build(base):
    model = build_model(load_scenario(BASES[base]()))
    assert model.grid.shape == (13, 17)


@pytest.mark.parametrize(
    "base, path",
    [(base, path) for base, make in BASES.items() for path in paths(make())],
    ids=lambda part: ".".join(part) if isinstance(part, tuple) else part,
)
def test_one_key_mutated(base, path):
    spec = BASES[base]()
    for value in VALUES:
        check(mutated(spec, path, value))


@pytest.mark.parametrize("base", BASES)
def test_several_keys_mutated(base):
    base = BASES[base]()
    keys = list(paths(base))
    rng = random.Random(20260517)
    for _ in range(100):
        spec = base
        for path in rng.sample(keys, rng.randint(2, 4)):
            try:
                spec = mutated(spec, path, rng.choice(VALUES))
            except (KeyError, TypeError):  # a table above was replaced already
                pass
        check(spec)


@pytest.mark.parametrize(
    "changes, match",
    [
        ({"topography__kind": ["hills"]}, r"\[topography\] kind: Input should be"),
        ({"topography__base": 1e308}, r"\[sources.panel\] the void lies 1e\+307"),
        ({"topography__seed": -1}, r"\[topography\] seed: Input should be greater"),
        ({"grid__shape": [10**30, 5]}, r"\[grid\] cannot make a grid"),
        ({"grid__spacing": 1e308}, r"\[grid\] the nodes' coordinates are not finite"),
    ],
)
def test_known_crashes_are_scenario_errors(changes, match):
    spec = small_default()
    for dotted, value in changes.items():
        spec = mutated(spec, tuple(dotted.split("__")), value)
    with pytest.raises(ScenarioError, match=r"^<scenario>: " + match):
        build_model(load_scenario(spec))
