"""Sweep throughput: runs per minute of 16 short runs, sequential vs 2 local workers vs a
2-worker Dask LocalCluster (issue 15, item 7).

Every executor runs the same 16 runs (snapshot-2d, 2 s each, seeds 0-15, W20 = 5 m/s) and
must give the same table (checked here: the metric columns are compared exactly). The ratio
against the sequential run of the same process is the result; the pool and cluster start-up
(spawning Python processes that import snaphover, the first GL context) is included, as a user
sees it, and also reported apart (the time to the first finished run).

One run alone already keeps about 1.4 of 2 cores busy (the render on its worker thread
overlaps the vision), so on a 2-core machine 2 workers can gain at most ~2/1.4 = 1.4x over
sequential; on a loaded machine (other processes on the cores) less.

    python benchmarks/sweep.py [--runs 16] [--duration 2] [--workers 2]
"""
from __future__ import annotations

import argparse
import os
import time


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=16)
    parser.add_argument("--duration", type=float, default=2.0)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()

    import pandas as pd
    from distributed import Client, LocalCluster

    import snaphover as sh

    common = dict(seeds=args.runs, settings={"duration": args.duration, "wind.w20": 5.0}, progress=False)
    load = os.getloadavg()[0]
    print(f"{args.runs} runs of snapshot-2d, {args.duration:g} s each; {os.cpu_count()} CPUs, load average {load:.1f}")
    results = {}

    t0 = time.perf_counter()
    results["sequential"] = (sh.sweep("snapshot-2d", executor="sequential", **common), time.perf_counter() - t0)

    t0 = time.perf_counter()
    results[f"{args.workers} local workers"] = (sh.sweep("snapshot-2d", workers=args.workers, **common),
                                                time.perf_counter() - t0)

    t0 = time.perf_counter()
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        started = time.perf_counter() - t0
        table = sh.sweep("snapshot-2d", executor=client, **common)
    results[f"{args.workers}-worker LocalCluster"] = (table, time.perf_counter() - t0)

    reference, base = results["sequential"]
    columns = [c for c in reference.columns if c not in ("wall_time", "worker")]
    print(f"{'executor':<24} {'wall s':>7} {'runs/min':>9} {'x seq':>6} {'cpu s/run':>10}  same table")
    for name, (table, wall) in results.items():
        same = True
        try:
            pd.testing.assert_frame_equal(table[columns], reference[columns])
        except AssertionError:
            same = False
        print(f"{name:<24} {wall:7.1f} {60 * len(table) / wall:9.1f} {base / wall:6.2f} "
              f"{table['wall_time'].mean():10.2f}  {'yes' if same else 'NO'}")
    print(f"(the LocalCluster took {started:.1f} s to start; 'cpu s/run' is the mean wall time of one run "
          "inside its worker)")


if __name__ == "__main__":
    main()
