"""The ``snaphover`` command line: ``run``, ``sweep`` and ``linearize``, one module each.

The library never imports it. Every subcommand's user mistakes, a :class:`UsageError` or a
``ValueError`` from the library, end as one line on stderr with exit status 2.

Examples
--------
>>> import tempfile
>>> from snaphover.cli import main
>>> with tempfile.TemporaryDirectory() as out:                          # doctest: +ELLIPSIS
...     status = main(["run", "snapshot-3d", "--set", "duration=1", "--out", out, "--no-figures", "--quiet"])
snapshot-3d: ok; 50 frames
...
>>> status
0
>>> main(["run", "snapshot-3d", "--set", "duration"])    # a usage error, reported on stderr
2
"""
from __future__ import annotations

import argparse
import sys
from typing import Optional, Sequence

from . import _usage, linearize, run, sweep
from ._usage import Parser, UsageError, one_line

__all__ = ["EXIT_STATUS_HELP", "UsageError", "Parser", "build_parser", "main"]

#: The exit statuses of the commands, as their ``--help`` states them.
EXIT_STATUS_HELP = _usage.EXIT_STATUS_HELP


def build_parser() -> argparse.ArgumentParser:
    """The ``snaphover`` command's parser, with its subcommands.

    Returns
    -------
    argparse.ArgumentParser
        A :class:`Parser` with the subcommands ``linearize``, ``run`` and ``sweep``; each
        sets ``func``, the command to call with the parsed arguments.
    """
    parser = Parser(prog="snaphover", description=__doc__.splitlines()[0],
                    epilog="exit status 2: a usage error, reported in one line on stderr (see each command's --help)")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    linearize.add_parser(commands)
    run.add_parser(commands)
    sweep.add_parser(commands)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Run the ``snaphover`` command line.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0 ok (also for ``--help``); 1 a run that completed but is not ok, or
        a sweep in which a run raised; 2 a usage error, reported on stderr in one line
        (:data:`EXIT_STATUS_HELP`); 130 interrupted (Ctrl-C).
    """
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # --help (0) or a parse error (2, already printed)
        return 0 if exc.code is None else exc.code if isinstance(exc.code, int) else 2
    try:
        return int(args.func(args) or 0)
    except (UsageError, ValueError) as exc:  # the user's mistake, as the library or a command saw it
        print(f"snaphover {args.command}: error: {one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C: every file is whole (old or new), say so in one line
        print(f"snaphover {args.command}: interrupted", file=sys.stderr)
        return 130

