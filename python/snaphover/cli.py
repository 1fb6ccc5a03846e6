"""The ``snaphover`` command line."""
from __future__ import annotations

import argparse
import contextlib
import pathlib
import sys
import tempfile
from typing import TYPE_CHECKING, Any, Dict, List, NoReturn, Optional, Sequence

from . import _core, scenarios

if TYPE_CHECKING:  # imported where used
    from .results import SimResult

EXIT_STATUS_HELP = ("exit status: 0 the run completed and is ok; 1 it completed but is not ok (it diverged, or "
                    "vision was lost); 2 a usage error (a bad option, setting, seed or file; one line on stderr); "
                    "130 interrupted (Ctrl-C; no file is left half-written)")


# --- user errors: one line on stderr, exit status 2 -------------------------------------------
class UsageError(Exception):
    """A mistake in what the user asked for (a bad value, an unknown key, a missing file, an
    unwritable --out). :func:`main` prints ``snaphover <command>: error: <message>`` on stderr,
    one line, and returns 2; no traceback. Raise it from any subcommand."""


class _Parser(argparse.ArgumentParser):
    """argparse with its errors on one line ("snaphover run: error: ...") and exit status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {_one_line(message)} (see {self.prog} --help)\n")


def _one_line(message: Any) -> str:
    return " ".join(str(message).split())


# --- snaphover run (closed-loop scenarios) ----------------------------------------------------
#: The files ``snaphover run`` writes into --out (besides the figures, plotting.FIGURE_NAMES as
#: <name>.png): what it refuses to overwrite without --force, and what --force removes.
RUN_FILES = ("telemetry.npz", "summary.json", "camera.mp4")


def _add_run(subparsers: argparse._SubParsersAction[_Parser]) -> None:
    p = subparsers.add_parser(
        "run",
        help="run a closed-loop scenario of the paper and write telemetry, summary and figures",
        description="Run snapshot-2d, snapshot-3d or takeoff; writes DIR/telemetry.npz, "
        "DIR/summary.json (strict JSON: a missing metric is null; metrics are documented in "
        "SimResult.summary) and DIR/*.png, each atomically (a temporary file, then renamed). "
        "DIR is checked before the simulation; a DIR holding another run's results is refused "
        "unless --force.",
        epilog=EXIT_STATUS_HELP,
    )
    p.add_argument("scenario", choices=sorted(scenarios.SCENARIOS))
    p.add_argument("--seed", type=_seed_argument, default=0,
                   help="random seed (wind, IMU noise), an integer in [0, 2**64); default 0")
    p.add_argument("--out", default=None, help="output directory (default out/<scenario>)")
    p.add_argument("--force", action="store_true",
                   help="write into a directory holding an earlier run's results: its telemetry.npz, "
                   "summary.json and figures are removed before the new ones are written (other files "
                   "are left alone)")
    p.add_argument("--set", dest="settings", action="append", default=[], metavar="KEY=VALUE",
                   help="override a setting, e.g. --set duration=5 --set wind.w20=3 (repeatable)")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--video", action="store_true",
                   help="also write DIR/camera.mp4, the camera's view with flow and snapshot overlays "
                   "(keeps every 2nd frame unless --set record_frames=N; needs snaphover[video])")
    p.set_defaults(func=_cmd_run)


def _seed_argument(text: str) -> int:
    from .settings import check_seed

    try:
        return check_seed(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def parse_settings(items: Sequence[str]) -> Dict[str, Any]:
    """``--set KEY=VALUE`` items as a dict of settings (values parsed as Python literals where
    they are one); a malformed item is a :class:`UsageError`."""
    from .settings import _parse_value

    overrides: Dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise UsageError(f"--set expects KEY=VALUE, got {item!r}")
        overrides[key.strip()] = _parse_value(value.strip())
    return overrides


def run_output_names() -> List[str]:
    """The names of the files ``snaphover run`` may write into --out."""
    from . import plotting

    return list(RUN_FILES) + [f"{name}.png" for name in plotting.FIGURE_NAMES]


def run_outputs(out: pathlib.Path) -> List[pathlib.Path]:
    """The files ``snaphover run`` owns in ``out``: those it may write, and the temporary
    files an interrupted write may have left."""
    from ._files import temp_pattern

    names = run_output_names()
    paths = [out / name for name in names]
    for name in names:
        paths.extend(sorted(out.glob(temp_pattern(name))))
    return paths


def prepare_output_directory(out: pathlib.Path, force: bool, owned: Sequence[str] = ()) -> None:
    """Check, before any work, that results can be written to ``out``: it is (or can be made) a
    directory, a file can be created in it, and it holds no earlier results (files named in
    ``owned``) unless ``force``. Creates ``out`` if missing. Raises :class:`UsageError` saying
    what is wrong; on failure, no directory it created is left behind."""
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {str(out)!r} exists and is not a directory")
    if out.is_dir():
        earlier = [name for name in owned if (out / name).exists()]
        if earlier and not force:
            raise UsageError(f"--out {str(out)!r} holds an earlier run's results ({', '.join(earlier[:3])}"
                             f"{', ...' if len(earlier) > 3 else ''}); choose another directory or pass --force "
                             "to replace them")
    created = [p for p in [out, *out.parents] if not p.exists()]
    try:
        out.mkdir(parents=True, exist_ok=True)
        # Write access as the file system sees it (os.access says yes to root everywhere, and
        # /proc or a read-only mount only refuse the write itself).
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as exc:
        for path in created:
            with contextlib.suppress(OSError):
                path.rmdir()
        raise UsageError(f"cannot write to --out {str(out)!r}: {exc.strerror or exc}") from None


def write_run_outputs(result: SimResult, out: pathlib.Path, figures: bool, video: bool = False,
                      progress: bool = False) -> Dict[str, pathlib.Path]:
    """Write telemetry.npz, summary.json, (if ``figures``) the figures and (if ``video``)
    camera.mp4 (:func:`plotting.camera_video`: the result must keep images) into ``out``, each
    atomically, after removing every file of this command's that is there (an earlier run's,
    which :func:`prepare_output_directory` let through with --force, and temporary files of an
    interrupted one): an interruption leaves some of this run's files, never a mix of two runs.
    Returns what it wrote."""
    from . import plotting
    from ._files import atomic_write
    from .results import dumps_json

    for path in run_outputs(out):
        with contextlib.suppress(FileNotFoundError):
            path.unlink()
    written = {"telemetry": result.save(out / "telemetry.npz")}
    summary = result.summary()
    summary["timing"] = result.config.get("timing", {})
    # Strict JSON: a missing metric (NaN) is written as null, never as the non-standard NaN.
    with atomic_write(out / "summary.json", "w") as handle:
        handle.write(dumps_json(summary, indent=2) + "\n")
    written["summary"] = out / "summary.json"
    if figures:
        written.update(plotting.save_figures(result, out))
    if video:
        written["video"] = plotting.camera_video(result, out / "camera.mp4", overwrite=True, progress=progress)
    return written


def _cmd_run(args: argparse.Namespace) -> int:
    overrides = parse_settings(args.settings)
    # User mistakes end here, before anything is written: unknown keys and bad values (Python),
    # missing files (texture, gains), the C++ loop's check of the whole configuration when it
    # is built, and a vehicle that has no hover trim (RuntimeError from trim_hover).
    try:
        scenario = scenarios.get(args.scenario, seed=args.seed, overrides=overrides)
        if args.video and scenario.config.record_frames == 0:
            scenario.set("record_frames", 2)  # the video needs the images kept
        loop = scenario.build()
    except (ValueError, TypeError, OSError, RuntimeError) as exc:
        raise UsageError(_one_line(exc)) from None
    out = pathlib.Path(args.out or pathlib.Path("out") / args.scenario)
    prepare_output_directory(out, args.force, run_output_names())
    if args.video:  # checked before the run: a writable name and the [video] extra
        from . import plotting

        try:
            plotting.check_video_path(out / "camera.mp4", overwrite=True)
        except (ValueError, ImportError) as exc:
            raise UsageError(_one_line(exc)) from None
    result = scenario.run(progress=not args.quiet, loop=loop)
    written = write_run_outputs(result, out, figures=not args.no_figures, video=args.video,
                                progress=not args.quiet)
    summary = result.summary()
    print(f"{scenario.name}: {result.status}; {len(result.t)} frames")
    for key in ("speed_at_1s", "height_range", "height_range_after_snapshot", "heading_range_deg",
                "snapshot_position_rms_error", "max_distance_from_snapshot", "height_estimate_rms_error",
                "height_estimate_error_at_snapshot_relative", "vision_lost_time"):
        value = summary.get(key)
        if isinstance(value, float) and value == value and not (key == "vision_lost_time" and value == 0.0):
            print(f"  {key:45s} {value:.4f}")
    n_figures = len([key for key in written if key not in ("telemetry", "summary", "video")])
    print(f"wrote {out / 'telemetry.npz'}, {out / 'summary.json'}" + (f" and {n_figures} figures" if n_figures else "")
          + (f"; {out / 'camera.mp4'}" if args.video else ""))
    return 0 if result.ok else 1
# --- end snaphover run ------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="snaphover", description=__doc__,
                     epilog="exit status 2: a usage error, reported in one line on stderr (see each command's --help)")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _add_linearize(commands)
    _add_run(commands)
    _add_sweep(commands)
    return parser


def _add_sweep(commands: argparse._SubParsersAction[_Parser]) -> None:
    """Register ``snaphover sweep`` on an argparse sub-parsers object."""
    p = commands.add_parser(
        "sweep",
        help="run a scenario over seeds and a grid of settings (local processes or a Dask cluster)",
        description="Run a scenario for every seed and every combination of the --set values; writes "
        "DIR/results.parquet (one row per run: settings, seed, every summary metric, status, error, wall "
        "time, worker), DIR/runs/ (each run's row and telemetry) and DIR/figures/*.png (each metric's "
        "distribution against the grid values, the fraction of runs completed). Running it again with the "
        "same DIR skips the runs already there.",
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
    p.set_defaults(func=cli_sweep)


def cli_sweep(args: argparse.Namespace) -> int:
    """``snaphover sweep``: exit status 0 if every run ran (a diverged run is a result), 1 if
    any raised (its row says why), 2 for a usage error (one line on stderr: cli.UsageError)."""
    from .sweeps import RESULTS_FILE, check_out_dir, parse_grid_values, parse_seeds, sweep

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
        from . import plotting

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
    print(f"{args.scenario}: {len(table)} runs ({table.attrs['executed']} run now, {table.attrs['skipped']} "
          f"already in {out}); {int(table['completed'].sum())} completed, {errors} raised")
    for message, count in table.loc[table["status"] == "error", "error"].value_counts().head(3).items():
        print(f"  {count} x {message}")
    print(f"wrote {written[0]}" + (f" and {len(written) - 1} figures in {out / 'figures'}" if len(written) > 1 else ""))
    return 1 if errors else 0


def _add_linearize(commands: argparse._SubParsersAction[_Parser]) -> None:
    p = commands.add_parser(
        "linearize",
        help="trim the H-610 in hover and print the decoupled models of paper eq 7/8 with eigenvalues",
        description="Trim the nonlinear H-610 in hover, linearise it by central differences and print "
        "the longitudinal [u q theta a] and lateral [v p phi b] models, their eigenvalues, and how they "
        "compare with the paper's eq 7 and 8.",
    )
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument("--height", type=float, default=_core.HOVER_HEIGHT,
                   help=f"hover height in m (default {_core.HOVER_HEIGHT:g})")
    p.set_defaults(func=_run_linearize)


def _run_linearize(args: argparse.Namespace) -> int:
    from .model import format_hover_report, hover_report
    from .results import dumps_json

    report = hover_report(height=args.height)
    print(dumps_json(report, indent=2) if args.json else format_hover_report(report))
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Run the command line; returns the exit status (0 ok, 1 a completed run that is not ok,
    2 a usage error, reported on stderr in one line)."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # --help (0) or a parse error (2, already printed)
        return 0 if exc.code is None else exc.code if isinstance(exc.code, int) else 2
    try:
        return int(args.func(args) or 0)
    except UsageError as exc:
        print(f"snaphover {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C: every file is whole (old or new), say so in one line
        print(f"snaphover {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
