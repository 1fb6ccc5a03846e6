"""``snaphover sweep``: a scenario over seeds and a grid of settings, on local processes or Dask."""
from __future__ import annotations

import argparse
import pathlib
from typing import Any, Dict, List

from .. import scenarios
from ._usage import Parser, UsageError

__all__ = ["add_parser", "command"]


def add_parser(commands: argparse._SubParsersAction[Parser]) -> None:
    """Add ``snaphover sweep`` to the command's subcommands.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The ``snaphover`` parser's subparsers (:func:`snaphover.cli.build_parser`).
    """
    p = commands.add_parser(
        "sweep",
        help="run a scenario over seeds and a grid of settings (local processes or a Dask cluster)",
        description="Run a scenario for every seed and every combination of the --set values; writes "
        "DIR/results.parquet (one row per run: settings, seed, every summary metric, status, error, wall "
        "time, worker), DIR/runs/ (each run's row and telemetry) and DIR/figures/*.png (each metric's "
        "distribution against the grid values, the fraction of runs completed). Running it again with the "
        "same DIR skips the runs already there (a run whose saved files are damaged is run again).",
    )
    p.add_argument("scenario", choices=sorted(scenarios.SCENARIOS))
    p.add_argument("--seeds", default="0:10", help="seeds: 'A:B' (A..B-1) or a comma list (default 0:10)")
    p.add_argument("--set", dest="grid", action="append", default=[], metavar="KEY=V1,V2,...",
                   help="a grid axis (the product of all is run), e.g. --set wind.w20=0,2.5,5,7.5; one value "
                   "sets it for every run (repeatable)")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: one per CPU)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="a Dask scheduler, e.g. tcp://host:8786 (its workers need snaphover installed)")
    p.add_argument("--out", default=None, help="output directory (default out/sweep-<scenario>)")
    p.add_argument("--metrics", default=None, help="comma list of metrics to plot (default: the main ones)")
    p.add_argument("--no-telemetry", action="store_true", help="do not save each run's telemetry")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=command)


def command(args: argparse.Namespace) -> int:
    """Run ``snaphover sweep``: :func:`snaphover.sweep` with the command's options, then its figures.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.

    Returns
    -------
    int
        The exit status: 0 if every run ran (a diverged run is a result), 1 if any raised
        (its row says why).

    Raises
    ------
    UsageError
        For a usage error (a bad seed list, grid, metric or ``--out``, an unreachable
        scheduler, a missing extra): :func:`snaphover.cli.main` reports it in one line with
        exit status 2.
    """
    from ..sweeps import RESULTS_FILE, check_out_dir, parse_grid_values, parse_seeds, sweep

    grid: Dict[str, List[Any]] = {}
    for item in args.grid:
        if "=" not in item:
            raise UsageError(f"--set expects KEY=V1,V2,..., got {item!r}")
        key, text = item.split("=", 1)
        key = key.strip()
        if key in grid:
            raise UsageError(f"--set {key} given twice")
        values = parse_grid_values(text.strip())
        if not values:
            raise UsageError(f"--set {key} has no values")
        grid[key] = values
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers must be at least 1, got {args.workers}")
    out = pathlib.Path(args.out or pathlib.Path("out") / f"sweep-{args.scenario}")
    client = None
    try:
        seeds = parse_seeds(args.seeds)
        check_out_dir(out)
        if args.scheduler:
            try:
                from distributed import Client
            except ImportError:
                raise UsageError("--scheduler needs dask.distributed (pip install 'snaphover[sweep]')") from None
            try:
                client = Client(args.scheduler, timeout="10s")
            except (OSError, TimeoutError) as exc:
                raise UsageError(f"cannot reach the scheduler {args.scheduler}: {exc}") from None
        table = sweep(args.scenario, seeds=seeds, grid=grid or None, executor=client, workers=args.workers,
                      out=out, save_telemetry=not args.no_telemetry, progress=not args.quiet)
    except ValueError as exc:
        raise UsageError(f"{exc}") from None
    except ImportError as exc:
        raise UsageError(f"{exc} (pip install 'snaphover[sweep]')") from None
    finally:
        if client is not None:
            client.close()
    written = [out / RESULTS_FILE]
    if not args.no_figures:
        from .. import plotting

        metrics = None if args.metrics is None else [m.strip() for m in args.metrics.split(",") if m.strip()]
        unknown = [m for m in metrics or () if m not in table]
        if unknown:
            raise UsageError(f"no metric {', '.join(unknown)} in the table")
        figures_dir = out / "figures"
        figures_dir.mkdir(exist_ok=True)
        for name, fig in plotting.sweep_figures(table, metrics=metrics,
                                                title=args.scenario).items():
            path = figures_dir / f"{name}.png"
            fig.savefig(path, dpi=110)
            written.append(path)
    errors = int((table["status"] == "error").sum())
    again = []   # runs done again: saved runs found damaged, runs whose worker process died
    damaged, retried = table.attrs.get("damaged", 0), table.attrs.get("retried", 0)
    if damaged:
        again.append(f"{damaged} saved run{'s were' if damaged > 1 else ' was'} damaged and run again")
    if retried:
        again.append(f"{retried} started again after {'their' if retried > 1 else 'its'} worker process died")
    print(f"{args.scenario}: {len(table)} runs ({table.attrs['executed']} run now, {table.attrs['skipped']} "
          f"already in {out}{''.join('; ' + a for a in again)}); {int(table['completed'].sum())} completed, "
          f"{errors} raised")
    for message, count in table.loc[table["status"] == "error", "error"].value_counts().head(3).items():
        print(f"  {count} x {message}")
    print(f"wrote {written[0]}" + (f" and {len(written) - 1} figures in {out / 'figures'}" if len(written) > 1 else ""))
    return 1 if errors else 0
