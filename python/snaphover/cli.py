"""The ``snaphover`` command line."""
from __future__ import annotations

import argparse
import sys
from typing import Optional, Sequence


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="snaphover", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    _add_linearize(commands)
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
    import json

    from .model import format_hover_report, hover_report

    report = hover_report(height=args.height)
    print(json.dumps(report, indent=2) if args.json else format_hover_report(report))
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
