"""What the subcommands share: a user's mistake (:class:`UsageError`) and the parser that
reports argparse's own in one line."""
from __future__ import annotations

import argparse
from typing import Any, NoReturn

#: The exit statuses of ``snaphover run``, as its ``--help`` states them.
EXIT_STATUS_HELP = ("exit status: 0 the run completed and is ok; 1 it completed but is not ok (it diverged, or "
                    "vision was lost); 2 a usage error (a bad option, setting, seed or file; one line on stderr); "
                    "130 interrupted (Ctrl-C; no file is left half-written)")


class UsageError(Exception):
    """A mistake in what the user asked for.

    A bad value, an unknown key, a missing file, an unwritable ``--out``: :func:`main`
    prints ``snaphover <command>: error: <message>`` on stderr, one line, and returns 2; no
    traceback. Raise it from any subcommand.
    """


class Parser(argparse.ArgumentParser):
    """An argparse parser whose errors are one line (``snaphover run: error: ...``) and exit status 2."""

    def error(self, message: str) -> NoReturn:
        """Print the error on stderr in one line, with a pointer to ``--help``, and exit.

        Parameters
        ----------
        message : str
            argparse's message.

        Raises
        ------
        SystemExit
            With status 2.
        """
        self.exit(2, f"{self.prog}: error: {one_line(message)} (see {self.prog} --help)\n")


def one_line(message: Any) -> str:
    """A message (or an exception) on one line: its whitespace runs as single spaces."""
    return " ".join(str(message).split())
