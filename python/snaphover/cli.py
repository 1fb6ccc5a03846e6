"""The ``snaphover`` command line."""
from __future__ import annotations

import argparse
import sys
from typing import Optional, Sequence


# --- snaphover run (closed-loop scenarios, issue 7) ------------------------------------------
def _add_run(subparsers) -> None:
    p = subparsers.add_parser(
        "run",
        help="run a closed-loop scenario of the paper and write telemetry, summary and figures",
        description="Run snapshot-2d, snapshot-3d or takeoff; writes DIR/telemetry.npz, "
        "DIR/summary.json (strict JSON: a missing metric is null; metrics are documented in "
        "SimResult.summary) and DIR/*.png.",
    )
    p.add_argument("scenario", choices=["snapshot-2d", "snapshot-3d", "takeoff"])
    p.add_argument("--seed", type=int, default=0, help="random seed (wind, IMU noise); default 0")
    p.add_argument("--out", default=None, help="output directory (default out/<scenario>)")
    p.add_argument("--set", dest="settings", action="append", default=[], metavar="KEY=VALUE",
                   help="override a setting, e.g. --set duration=5 --set wind.w20=3 (repeatable)")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--video", action="store_true",
                   help="also write DIR/camera.mp4, the camera's view with flow and snapshot overlays "
                   "(keeps every 2nd frame unless --set record_frames=N; needs snaphover[video])")
    p.set_defaults(func=_cmd_run)


def _cmd_run(args) -> int:
    import pathlib

    from . import plotting, scenarios
    from .results import dumps_json

    overrides = {}
    for item in args.settings:
        if "=" not in item:
            raise SystemExit(f"snaphover run: --set expects KEY=VALUE, got {item!r}")
        key, value = item.split("=", 1)
        overrides[key.strip()] = scenarios._parse_value(value.strip())
    try:
        scenario = scenarios.get(args.scenario, seed=args.seed, overrides=overrides)
        out = pathlib.Path(args.out or pathlib.Path("out") / args.scenario)
        if args.video:  # checked before the run: the extra is installed, the images are kept
            out.mkdir(parents=True, exist_ok=True)
            plotting.check_video_path(out / "camera.mp4", overwrite=True)
            if scenario.config.record_frames == 0:
                scenario.set("record_frames", 2)
        # The C++ loop checks the whole configuration when it is built: a bad value ends here,
        # before anything is written.
        result = scenario.run(progress=not args.quiet)
    except (ValueError, ImportError) as exc:
        raise SystemExit(f"snaphover run: {exc}")
    out.mkdir(parents=True, exist_ok=True)
    result.save(out / "telemetry.npz")
    summary = result.summary()
    summary["timing"] = result.config.get("timing", {})
    # Strict JSON: a missing metric (NaN) is written as null, never as the non-standard NaN.
    (out / "summary.json").write_text(dumps_json(summary, indent=2) + "\n")
    figures = {} if args.no_figures else plotting.save_figures(result, out)
    if args.video:
        plotting.camera_video(result, out / "camera.mp4", overwrite=True, progress=not args.quiet)
    print(f"{scenario.name}: {result.status}; {len(result.t)} frames")
    for key in ("speed_at_1s", "height_range", "height_range_after_snapshot", "heading_range_deg",
                "snapshot_position_rms_error", "max_distance_from_snapshot", "height_estimate_rms_error",
                "height_estimate_error_at_snapshot_relative"):
        value = summary.get(key)
        if isinstance(value, float) and value == value:
            print(f"  {key:45s} {value:.4f}")
    print(f"wrote {out / 'telemetry.npz'}, {out / 'summary.json'}" + (f" and {len(figures)} figures" if figures else "")
          + (f"; {out / 'camera.mp4'}" if args.video else ""))
    return 0 if result.ok else 1
# --- end snaphover run ------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="snaphover", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    _add_linearize(commands)
    _add_run(commands)
    return parser


def _add_linearize(commands: "argparse._SubParsersAction") -> None:
    p = commands.add_parser(
        "linearize",
        help="trim the H-610 in hover and print the decoupled models of paper eq 7/8 with eigenvalues",
        description="Trim the nonlinear H-610 in hover, linearise it by central differences and print "
        "the longitudinal [u q theta a] and lateral [v p phi b] models, their eigenvalues, and how they "
        "compare with the paper's eq 7 and 8.",
    )
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument("--height", type=float, default=1.0, help="hover height in m (default 1)")
    p.set_defaults(func=_run_linearize)


def _run_linearize(args: argparse.Namespace) -> int:
    from .model import format_hover_report, hover_report
    from .results import dumps_json

    report = hover_report(height=args.height)
    print(dumps_json(report, indent=2) if args.json else format_hover_report(report))
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
