"""Wall time of a 16-member ensemble of the default scenario: two workers vs serial.

The members are a Latin hypercube (seed 1) over the plate height and the
face's advance rate. Serial runs each member in this process one after the
other, as the ensemble's task does (``_run_member``: ``run_scenario`` without
the maps); the ensemble runs them on a ``LocalCluster`` of two single-threaded
worker processes on loopback, timed with the cluster's start-up and without.

Usage::

    python benchmarks/ensemble.py [--members 16] [--workers 2]
"""

from __future__ import annotations

import argparse
import time

from distributed import Client
from distributed import LocalCluster

from landlab_subsidence.ensemble import member_scenario
from landlab_subsidence.ensemble import run_ensemble
from landlab_subsidence.ensemble import sample_members
from landlab_subsidence.ensemble.run import _run_member


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--members", type=int, default=16)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    members = sample_members(
        {
            "subsidence.cell_height": [8.0, 12.0],
            "sources.panel.advance_rate": [40.0, 80.0],
        },
        size=args.members,
        seed=1,
    )
    start = time.perf_counter()
    serial = [_run_member(member_scenario(None, m), "final") for m in members]
    serial_time = time.perf_counter() - start

    start = time.perf_counter()
    with LocalCluster(
        n_workers=args.workers, threads_per_worker=1, processes=True,
        host="127.0.0.1", dashboard_address=None,
    ) as cluster, Client(cluster) as client:  # fmt: skip
        client.wait_for_workers(args.workers)
        ready = time.perf_counter()
        ensemble = run_ensemble(None, members, client=client)
        done = time.perf_counter()
    total = time.perf_counter() - start
    for i, ds in enumerate(serial):
        got = ensemble["topographic__subsidence"].sel(member=i).values
        assert (got == ds["topographic__subsidence"].values).all(), i
    print(f"{args.members} members of the default scenario")
    print(f"serial, one after another: {serial_time:7.1f} s")
    print(
        f"{args.workers} workers, ensemble only: {done - ready:7.1f} s "
        f"(speed-up {serial_time / (done - ready):.2f})"
    )
    print(
        f"{args.workers} workers, with start-up: {total:7.1f} s "
        f"(speed-up {serial_time / total:.2f})"
    )
    print("every member equal to its serial run: yes")


if __name__ == "__main__":
    main()
