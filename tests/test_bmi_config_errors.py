"""A broken BMI configuration is one BmiValueError line (the fuzz's finds).

Landlab's grid builder raised an IndexError for a plane whose normal has two
numbers, and YAML's parser errors quote the text over several lines: each is
now a :class:`BmiValueError` of one line naming the configuration, and the
model is as it was.
"""

import pytest

from landlab_subsidence.bmi import SAMPLE_CONFIG
from landlab_subsidence.bmi import BmiValueError
from landlab_subsidence.bmi import FiniteCellSubsidenceBmi


def config(old, new):
    text = SAMPLE_CONFIG.read_text()
    assert old in text
    return text.replace(old, new)


@pytest.mark.parametrize(
    "old, new, words",
    [
        (
            "normal: [-0.02, 0.0, 1.0]",
            "normal: [1, 2]",
            "config_file (YAML text): IndexError: list index out of range",
        ),
        ("    - xy_spacing: 10.0", "    - xy_spacing: 10.0\n  ]]: x", "while parsing"),
    ],
    ids=["plane normal of two numbers", "YAML syntax"],
)
def test_a_broken_configuration_is_one_line(old, new, words):
    model = FiniteCellSubsidenceBmi()
    with pytest.raises(BmiValueError) as err:
        model.initialize(config(old, new))
    message = str(err.value)
    assert "\n" not in message and words in message, message
    assert err.value.__cause__ is None and err.value.__suppress_context__
    # nothing of a model was made: it can still be initialized
    model.initialize(str(SAMPLE_CONFIG))
    assert model.get_grid_size(0) == 21 * 31
