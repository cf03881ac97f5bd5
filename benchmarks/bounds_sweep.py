"""Issue 29, item 4: small random cases with numba's bounds checking on.

Draws ``cases`` cases with ``tests/bounds_support.py`` (grids down to 3 x 3,
flat, sloping and bumpy ground, panels at the edges and corners, propagation
angles of 3 to 90 degrees, graded plates, slope slip, horizontal
coefficients, the three surface rules) and runs each through the
component's ``run_one_step`` and the engine's ``propagate`` in a child
process started with ``NUMBA_BOUNDSCHECK=1`` and a numba cache folder of its
own (a fresh temporary one: numba's cache may not tell a bounds-checked build
from the one on disk). It prints the counts: cases, clean runs, IndexError
(a compiled kernel indexed outside an array), other exceptions, crashes
(the child died: with ``--unchecked`` an out-of-bounds write may end in a
segmentation fault) and budgets that did not close (relative misclosure
over 1e-9), then each case that was not clean.

Usage::

    python benchmarks/bounds_sweep.py [cases] [seed] [--unchecked]
    # 150 cases, seed 1 by default
"""

from __future__ import annotations

import json
import os
import pathlib
import random
import subprocess
import sys
import tempfile
import time
import traceback

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tests")]

from bounds_support import random_case  # noqa: E402

TOLERANCE = 1e-9


def child(n: int, seed: int, first: int) -> None:
    """Run cases ``first..n-1`` of ``seed``, one JSON line each."""
    from bounds_support import run_case

    rng = random.Random(seed)
    cases = [random_case(rng) for _ in range(n)]
    for k in range(first, n):
        print(json.dumps({"case": k, "start": True}), flush=True)
        try:
            out = {"case": k, "result": run_case(cases[k])}
        except Exception as err:  # noqa: BLE001 - the sweep counts every kind
            frame = traceback.extract_tb(err.__traceback__)[-1]
            out = {
                "case": k,
                "error": type(err).__name__,
                "message": str(err),
                "where": f"{pathlib.Path(frame.filename).name}:{frame.lineno} "
                f"{frame.name}",
            }
        print(json.dumps(out), flush=True)


def main(argv: list[str]) -> int:
    checked = "--unchecked" not in argv
    args = [a for a in argv if not a.startswith("--")]
    n = int(args[0]) if args else 150
    seed = int(args[1]) if len(args) > 1 else 1
    rng = random.Random(seed)
    cases = [random_case(rng) for _ in range(n)]
    outcomes: dict[int, dict] = {}
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="numba-bounds-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        env["NUMBA_BOUNDSCHECK"] = "1" if checked else "0"
        env["PYTHONPATH"] = os.pathsep.join(
            [str(ROOT)] + [p for p in [os.environ.get("PYTHONPATH")] if p]
        )
        first = 0
        while first < n:
            # a child that dies is restarted after the case it died in
            proc = subprocess.run(
                [sys.executable, __file__, "--child", str(n), str(seed), str(first)],
                env=env, capture_output=True, text=True, check=False,
            )  # fmt: skip
            running = None
            for line in proc.stdout.splitlines():
                record = json.loads(line)
                if record.get("start"):
                    running = record["case"]
                else:
                    outcomes[record["case"]] = record
                    running = None
            if running is None:
                if proc.returncode != 0:
                    print(proc.stderr)
                    return 2
                break
            tail = proc.stderr.strip().splitlines()[-1:] or [""]
            outcomes[running] = {
                "case": running,
                "error": "crash",
                "message": f"exit status {proc.returncode}: {tail[0]}",
                "where": "",
            }
            first = running + 1
    seconds = time.perf_counter() - start
    found = {"cases": n, "clean": 0, "IndexError": 0, "other": 0, "crash": 0}
    found["budget"] = 0
    bad = []
    for k in range(n):
        out = outcomes[k]
        if "result" in out:
            worst = max(out["result"].values())
            if worst > TOLERANCE:
                found["budget"] += 1
                bad.append((k, f"misclosure {out['result']}"))
            else:
                found["clean"] += 1
            continue
        kind = out["error"] if out["error"] in ("IndexError", "crash") else "other"
        found[kind] += 1
        bad.append((k, f"{out['error']}: {out['message']} ({out['where']})"))
    mode = "NUMBA_BOUNDSCHECK=1" if checked else "unchecked"
    print(
        f"seed {seed}, {mode}: "
        + ", ".join(f"{k} {v}" for k, v in found.items())
        + f" ({seconds:.0f} s)"
    )
    for k, what in bad:
        print(f"case {k}: {what}\n    {cases[k]}")
    return 1 if bad else 0


if __name__ == "__main__":
    if sys.argv[1:2] == ["--child"]:
        child(*(int(a) for a in sys.argv[2:5]))
    else:
        sys.exit(main(sys.argv[1:]))
