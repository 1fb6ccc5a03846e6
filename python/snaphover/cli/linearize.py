"""``snaphover linearize``: the hover trim and the decoupled linear models against the paper's."""
from __future__ import annotations

import argparse

from .. import _core
from ._usage import Parser

__all__ = ["add_parser", "command"]


def add_parser(commands: argparse._SubParsersAction[Parser]) -> None:
    """Add ``snaphover linearize`` to the command's subcommands.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The ``snaphover`` parser's subparsers (:func:`snaphover.cli.build_parser`).
    """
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
    p.set_defaults(func=command)


def command(args: argparse.Namespace) -> int:
    """Run ``snaphover linearize``: print the hover trim, the decoupled models and their eigenvalues.

    Against the paper's eq 7 and 8 (:ref:`model-trim`); as JSON with ``--json``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments (``height``, m; ``json``).

    Returns
    -------
    int
        The exit status, 0.
    """
    from ..model import format_hover_report, hover_report
    from ..results import dumps_json

    report = hover_report(height=args.height)
    print(dumps_json(report, indent=2) if args.json else format_hover_report(report))
    return 0
