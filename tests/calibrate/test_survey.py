"""Surveys from CSV files, and what is wrong with a bad one."""

import numpy as np
import pytest

from landlab_subsidence.calibrate import Survey
from landlab_subsidence.calibrate import read_survey


def write(tmp_path, text, name="survey.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_columns_in_any_order_with_spaces_and_extras(tmp_path):
    path = write(
        tmp_path,
        "point, subsidence, y, x\nA, 0.25, 200.0, 100.0\nB, -0.01, 210.5, 130\n",
    )
    survey = read_survey(path)
    assert survey.time is None
    assert np.array_equal(survey.x, [100.0, 130.0])
    assert np.array_equal(survey.y, [200.0, 210.5])
    assert np.array_equal(survey.subsidence, [0.25, -0.01])
    assert len(survey) == 2
    with pytest.raises(ValueError, match="read-only"):
        survey.x[0] = 1.0


def test_a_time_column_makes_a_time_series(tmp_path):
    path = write(tmp_path, "x,y,time,subsidence\n0,0,1.5,0.1\n0,0,3,0.2\n")
    assert np.array_equal(read_survey(path).time, [1.5, 3.0])


@pytest.mark.parametrize(
    "text, message",
    [
        (
            "x,y,w\n1,2,3\n",
            "survey.csv: no column 'subsidence' (the columns are x, y, w)",
        ),
        ("x,y,subsidence\n", "survey.csv: the survey has no points"),
        ("", "survey.csv: the file is empty"),
        (
            "x,y,subsidence\n1,2,0.1\n1,2,n/a\n",
            "survey.csv: column 'subsidence' has 1 value(s) that are not numbers, "
            "first 'n/a' on line 3",
        ),
        (
            "x,y,time,subsidence\n1,2,,0.1\n",
            "survey.csv: column 'time' has 1 value(s) that are not numbers, "
            "first '' on line 2",
        ),
        (
            "x,y,subsidence\n1,inf,0.1\n",
            "survey.csv: column 'y' has 1 value(s) that are not numbers, "
            "first 'inf' on line 2",
        ),
    ],
)
def test_a_bad_file_is_named_with_what_is_wrong(tmp_path, text, message):
    path = write(tmp_path, text)
    with pytest.raises(ValueError) as err:
        read_survey(path)
    assert str(err.value) == message


def test_a_missing_file(tmp_path):
    with pytest.raises(ValueError, match="^nothing.csv: cannot read the survey"):
        read_survey(tmp_path / "nothing.csv")


def test_a_survey_checks_its_arrays():
    with pytest.raises(ValueError, match="one value per point, got 2, 2, 2 and 1"):
        Survey([0, 1], [0, 1], [0.1, 0.2], time=[1.0])
    with pytest.raises(ValueError, match="subsidence has 1 value.* first at point 1"):
        Survey([0, 1], [0, 1], [0.1, np.nan])
