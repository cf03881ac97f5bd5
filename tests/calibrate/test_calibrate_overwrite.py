"""``calibrate`` does not replace its ``<name>_calibration.png`` unasked (issue 21).

As a run's files: a second calibration into the same output is refused,
before the fit runs, unless ``--overwrite`` is given; the file is left as
it was.
"""

from scenario_support import small
from scenario_support import write
from test_cli import survey_of_run

from landlab_subsidence.cli import main


def test_a_calibration_is_not_replaced_without_overwrite(tmp_path, capsys):
    survey = survey_of_run(tmp_path, small(), count=60)
    path = write(tmp_path, small(subsidence__cell_height=12.0))
    out = tmp_path / "out"
    command = ["calibrate", str(path), str(survey), "--output", str(out)]
    assert main(command) == 0
    png = out / "small_calibration.png"
    before = png.read_bytes()
    capsys.readouterr()

    assert main(command) == 2
    printed = capsys.readouterr()
    assert printed.err == (
        f"error: cannot write the calibration: {png} exists; run with "
        "--overwrite to replace it, or give another --output\n"
    )
    assert printed.out == ""  # refused before the fit ran
    assert png.read_bytes() == before

    png.write_bytes(b"an older calibration")
    assert main([*command, "--overwrite"]) == 0
    assert f"written: {png}" in capsys.readouterr().out
    assert png.read_bytes()[:4] == b"\x89PNG"
