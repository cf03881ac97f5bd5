"""Command line: ``landlab-subsidence run [SCENARIO.toml] [--output DIR] [--resume]``.

``run`` runs a scenario file (the embedded default without one; with
``--resume`` it carries on a run that stopped, from its NetCDF file), ``check``
validates one and builds its model without running it, ``default`` prints the
embedded default scenario to start a new one from (or writes it to a file).
A copy of the default names its output after the file it is saved as.
"""

from __future__ import annotations

import argparse
import pathlib
import sys

from landlab_subsidence.fields import BUDGET
from landlab_subsidence.plot import MAP_KINDS
from landlab_subsidence.plot import map_path
from landlab_subsidence.scenario import ScenarioError
from landlab_subsidence.scenario import build_model
from landlab_subsidence.scenario import default_scenario_text
from landlab_subsidence.scenario import load_scenario
from landlab_subsidence.scenario import run_scenario
from landlab_subsidence.scenario.run import ResumeError

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit status.

    A scenario that is wrong is reported as ``ScenarioError: <file>: [table]
    key ...`` on standard error with status 2, before anything runs.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     status = main(["run", "--output", folder, "--no-progress"])
    10 steps of 1 yr on a 121 x 161 grid; maximum subsidence 2.372 m; ...
    >>> status
    0
    >>> main(["check", "no-such-file.toml"])
    2
    """
    parser = argparse.ArgumentParser(
        prog="landlab-subsidence",
        description="Subsidence over underground voids by the finite-cell method.",
    )
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run a scenario (the embedded default)")
    run.add_argument("scenario", nargs="?", help="scenario file (TOML)")
    run.add_argument("--output", help="folder to write into", default=None)
    run.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    run.add_argument(
        "--resume",
        action="store_true",
        help="carry on a run that stopped, from the last frame of its NetCDF file",
    )
    check = commands.add_parser("check", help="validate a scenario without running")
    check.add_argument("scenario", nargs="?", help="scenario file (TOML)")
    default = commands.add_parser(
        "default", help="print the embedded default scenario (or write it to FILE)"
    )
    default.add_argument("file", nargs="?", help="file to write (TOML)")
    args = parser.parse_args(argv)

    if args.command == "default":
        if args.file is None:
            sys.stdout.write(default_scenario_text())
            return 0
        target = pathlib.Path(args.file)
        if target.exists():
            print(f"error: {target} exists; give a new file name", file=sys.stderr)
            return 2
        target.write_text(default_scenario_text(), encoding="utf-8")
        print(f"wrote {target} (its output will be named {target.stem!r})")
        return 0
    output = getattr(args, "output", None)
    if output is not None and pathlib.Path(output).exists():
        if not pathlib.Path(output).is_dir():
            print(
                f"error: --output {output} is a file; give a folder to write into",
                file=sys.stderr,
            )
            return 2
    try:
        scenario = load_scenario(args.scenario)
        if args.command == "check":
            build_model(scenario)
            print(f"{scenario.name}: valid ({scenario.steps} steps of {scenario.dt})")
            return 0
        ds = run_scenario(
            scenario,
            output=output,
            progress=not args.no_progress,
            resume=args.resume,
        )
    except ScenarioError as err:
        print(f"ScenarioError: {err}", file=sys.stderr)
        return 2
    except ResumeError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except OSError as err:
        # the output folder cannot be written (permissions, a full disk)
        print(f"error: cannot write the output: {err}", file=sys.stderr)
        return 2
    _summary(ds, scenario, output)
    return 0


def _summary(ds, scenario, output):
    w = ds["topographic__subsidence"].isel(time=-1)
    spec = scenario.spec["output"]
    folder = output or spec["folder"]
    budget = {
        key: float(ds[f"budget__{key}"][-1])
        for key in BUDGET
    }
    # volumes at the round-off of the void's (e.g. -1e-11 of 7e5) print as 0
    scale = 1e-12 * max(abs(budget["void"]), 1.0)
    budget = {k: (v if abs(v) > scale else 0.0) for k, v in budget.items()}
    folder = pathlib.Path(folder)
    written = [folder / f"{spec['name']}.nc"]
    if spec["maps"]:
        written += [map_path(folder, spec["name"], kind) for kind in MAP_KINDS]
    print(
        f"{scenario.steps} steps of {scenario.dt:g} yr on a {ds.sizes['y']} x "
        f"{ds.sizes['x']} grid; maximum subsidence {float(w.max()):.3f} m; "
        + ", ".join(f"{k} {v:.4g} m3" for k, v in budget.items())
        + "; written: "
        + ", ".join(str(p) for p in written)
    )
