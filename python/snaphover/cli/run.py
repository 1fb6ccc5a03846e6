"""``snaphover run``: one closed-loop scenario, its telemetry, summary, figures and video."""
from __future__ import annotations

import argparse
import contextlib
import pathlib
import tempfile
from typing import TYPE_CHECKING, Any, Dict, List, Sequence

from .. import scenarios
from ._usage import EXIT_STATUS_HELP, Parser, UsageError, one_line

if TYPE_CHECKING:  # imported where used
    from ..results import SimResult

__all__ = ["RUN_FILES", "add_parser", "parse_settings", "run_output_names", "run_outputs", "prepare_output_directory",
           "write_run_outputs", "command"]

#: The files ``snaphover run`` writes into ``--out`` besides the figures
#: (:data:`snaphover.plotting.FIGURE_NAMES` as ``<name>.png``): what it refuses to overwrite
#: without ``--force``, and what ``--force`` removes.
RUN_FILES = ("telemetry.npz", "summary.json", "camera.mp4")


def add_parser(subparsers: argparse._SubParsersAction[Parser]) -> None:
    """Add ``snaphover run`` to the command's subcommands.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``snaphover`` parser's subparsers (:func:`snaphover.cli.build_parser`).
    """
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
    p.set_defaults(func=command)


def _seed_argument(text: str) -> int:
    from ..settings import check_seed

    try:
        return check_seed(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def parse_settings(items: Sequence[str]) -> Dict[str, Any]:
    """The ``--set KEY=VALUE`` items of a command line as settings.

    Parameters
    ----------
    items : sequence of str
        ``"KEY=VALUE"`` each; a value is parsed as a Python literal where it is one
        (``5``, ``[1, 0, 0]``, ``True``), else kept as text.

    Returns
    -------
    dict of str to object
        ``{key: value}`` for :meth:`Scenario.update <snaphover.settings.Scenario.update>`.

    Raises
    ------
    UsageError
        If an item has no ``=`` or no key.

    Examples
    --------
    >>> from snaphover.cli.run import parse_settings
    >>> parse_settings(["duration=5", "wind.w20=2.5", "height_source=snapshot"])
    {'duration': 5, 'wind.w20': 2.5, 'height_source': 'snapshot'}
    """
    from ..settings import _parse_value

    overrides: Dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise UsageError(f"--set expects KEY=VALUE, got {item!r}")
        overrides[key.strip()] = _parse_value(value.strip())
    return overrides


def run_output_names() -> List[str]:
    """The names of the files ``snaphover run`` may write into ``--out``.

    Returns
    -------
    list of str
        :data:`RUN_FILES` and the figures' ``<name>.png``.
    """
    from .. import plotting

    return list(RUN_FILES) + [f"{name}.png" for name in plotting.FIGURE_NAMES]


def run_outputs(out: pathlib.Path) -> List[pathlib.Path]:
    """The files ``snaphover run`` owns in a directory.

    Parameters
    ----------
    out : pathlib.Path
        The output directory.

    Returns
    -------
    list of pathlib.Path
        Those it may write (:func:`run_output_names`), and the temporary files an
        interrupted write may have left, whether they exist or not.
    """
    from .._files import temp_pattern

    names = run_output_names()
    paths = [out / name for name in names]
    for name in names:
        paths.extend(sorted(out.glob(temp_pattern(name))))
    return paths


def prepare_output_directory(out: pathlib.Path, force: bool, owned: Sequence[str] = ()) -> None:
    """Check, before any work, that results can be written to a directory; create it if missing.

    It must be (or be possible to make) a directory, a file must be creatable in it, and it
    must hold no earlier results unless ``force``. On failure, no directory this made is
    left behind.

    Parameters
    ----------
    out : pathlib.Path
        The output directory.
    force : bool
        Whether earlier results may be there (they are replaced later).
    owned : sequence of str, optional
        The names of the files that are earlier results (:func:`run_output_names`).

    Raises
    ------
    UsageError
        Saying what is wrong.
    """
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
    """Write a run's files into a directory, each atomically.

    ``telemetry.npz``, ``summary.json`` (strict JSON; a missing metric is ``null``), the
    figures and ``camera.mp4``, after removing every file of this command's that is there (an
    earlier run's, which :func:`prepare_output_directory` let through with ``--force``, and
    temporary files of an interrupted one): an interruption leaves some of this run's files,
    never a mix of two runs.

    Parameters
    ----------
    result : SimResult
        The run.
    out : pathlib.Path
        The output directory (it exists).
    figures : bool
        Whether to write the figures (:func:`snaphover.plotting.save_figures`).
    video : bool, optional
        Whether to write ``camera.mp4`` (:func:`snaphover.plotting.camera_video`: the
        result must keep images).
    progress : bool, optional
        Show a progress bar of the video's frames.

    Returns
    -------
    dict of str to pathlib.Path
        What it wrote: ``telemetry``, ``summary``, the figures by name, ``video``.

    Raises
    ------
    OSError
        If a file cannot be written.
    """
    from .. import plotting
    from .._files import atomic_write
    from ..results import dumps_json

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


def command(args: argparse.Namespace) -> int:
    """Run ``snaphover run``: one scenario, its files, and its main metrics printed.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.

    Returns
    -------
    int
        The exit status: 0 if the run is ok, 1 if it completed but is not ok.

    Raises
    ------
    UsageError
        For a usage error, before anything is written (an unknown key, a bad value, a
        missing file, a vehicle without a hover trim, an unwritable ``--out``):
        :func:`snaphover.cli.main` reports it in one line with exit status 2.
    """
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
        raise UsageError(one_line(exc)) from None
    out = pathlib.Path(args.out or pathlib.Path("out") / args.scenario)
    prepare_output_directory(out, args.force, run_output_names())
    if args.video:  # checked before the run: a writable name and the [video] extra
        from .. import plotting

        try:
            plotting.check_video_path(out / "camera.mp4", overwrite=True)
        except (ValueError, ImportError) as exc:
            raise UsageError(one_line(exc)) from None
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
