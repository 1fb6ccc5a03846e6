"""Sweep throughput: runs per minute, sequential vs local workers vs a Dask LocalCluster.

Every executor runs the same runs (snapshot-2d, 10 s each by default, seeds 0..runs-1, W20 =
5 m/s) and must give the same table (checked here: the metric columns are compared exactly).
The ratio against the sequential run of the same process is the result; the pool and cluster
start-up (spawning Python processes that import snaphover) is included, as a user sees it.

The sequential runs overlap rendering (on the loop's worker thread) with the vision, as a run
does by default: about 1.5 CPUs busy. The local workers run the way sh.sweep chooses for them
(sweeps.render_overlap: in turn, serial, when each worker has a CPU or less), and also, for
comparison, overlapped; the LocalCluster's workers choose the same way.

    python benchmarks/sweep.py [--runs 48] [--duration 10] [--workers 2] [--markdown PATH]
"""
from __future__ import annotations

import argparse
import os
import time

from _report import Report, add_markdown_option, cpu_model, options_note


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=48)
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--workers", type=int, default=2)
    add_markdown_option(parser)
    args = parser.parse_args()

    import pandas as pd
    from distributed import Client, LocalCluster

    import snaphover as sh

    common = dict(seeds=args.runs, settings={"duration": args.duration, "wind.w20": 5.0}, progress=False)
    report = Report("Benchmark: sweep throughput")
    report.text(f"{args.runs} runs of snapshot-2d, {args.duration:g} s each (W20 = 5 m/s), on every executor; "
                f"{os.cpu_count()} CPUs ({cpu_model()}).")
    results = {}

    t0 = time.perf_counter()
    results["sequential"] = (sh.sweep("snapshot-2d", executor="sequential", **common), time.perf_counter() - t0)
    # One CPU: the runs in turn, each rendering in turn with its vision (the "x 1 CPU" column).
    serial = dict(common, settings={**common["settings"], "overlap_render": False})
    t0 = time.perf_counter()
    results["sequential, serial"] = (sh.sweep("snapshot-2d", executor="sequential", **serial), time.perf_counter() - t0)

    t0 = time.perf_counter()
    chosen = "serial" if not sh.sweeps.render_overlap(args.workers) else "overlapped"
    results[f"{args.workers} local, {chosen}"] = (sh.sweep("snapshot-2d", workers=args.workers, **common),
                                                 time.perf_counter() - t0)
    other = not sh.sweeps.render_overlap(args.workers)
    t0 = time.perf_counter()
    with sh.sweeps.local_pool(args.workers, overlap=other) as pool:
        table = sh.sweep("snapshot-2d", executor=pool, **common)
    results[f"{args.workers} local, {'overlapped' if other else 'serial'}"] = (table, time.perf_counter() - t0)

    t0 = time.perf_counter()
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        started = time.perf_counter() - t0
        table = sh.sweep("snapshot-2d", executor=client, **common)
    results[f"{args.workers}-worker LocalCluster"] = (table, time.perf_counter() - t0)

    reference, base = results["sequential"]
    one_cpu = results["sequential, serial"][1]
    columns = [c for c in reference.columns if c not in ("wall_time", "worker", "overlap_render", "key")]
    rows = []
    for name, (table, wall) in results.items():
        same = True
        try:
            pd.testing.assert_frame_equal(table[columns], reference[columns])
        except AssertionError:
            same = False
        rows.append([name, f"{wall:.1f}", f"{60 * len(table) / wall:.1f}", f"{base / wall:.2f}", f"{one_cpu / wall:.2f}",
                     f"{table['wall_time'].mean():.2f}", "yes" if same else "NO"])
    report.table(["executor", "wall s", "runs/min", "x seq", "x 1 CPU", "cpu s/run", "same table"], rows,
                 align="lrrrrrl")
    report.text(f"The LocalCluster took {started:.1f} s to start; `cpu s/run` is the mean wall time of one run "
                "inside its worker; `x seq`: against the sequential runs as a run goes by default, overlapped, "
                "about 1.5 CPUs busy; `x 1 CPU`: against the sequential runs in serial order, one CPU busy. "
                "Target: 2 local workers >= 1.8x one CPU's runs per minute.")
    report.write(args.markdown, options_note(parser, args))

if __name__ == "__main__":
    main()
