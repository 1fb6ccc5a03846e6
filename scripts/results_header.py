"""What the results pages share: the header line (the commit, date and machine that made the
page), the command that made it, and tables printed as text and written as Markdown.

Every script that writes a page under docs/results/ starts it with :func:`page_header`::

    # <title>

    Made by `python3 scripts/x.py --opt 1 --markdown docs/results/x.md` at commit <sha>, <date>,
    <n> CPUs (<model>), Python <version>.

The benchmarks (benchmarks/*.py) collect what they print in a :class:`Report`, which prints
it as aligned text and writes the same sections and tables as a page.
"""
from __future__ import annotations

import datetime
import os
import pathlib
import platform
import shlex
import subprocess
import sys
from typing import Iterable, List, Optional, Sequence

REPO = pathlib.Path(__file__).resolve().parents[1]


def git_output(*args: str) -> str:
    """The stripped output of ``git -C <repository> <args>`` ("" when git fails)."""
    return subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, text=True).stdout.strip()


def commit() -> str:
    """'commit <sha>', with ' (and uncommitted changes)' when tracked files other than the results
    pages (docs/results/, which the scripts write one after another) differ from it."""
    sha = git_output("rev-parse", "--short", "HEAD") or "unknown"
    dirty = git_output("status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)docs/results")
    return f"commit {sha}" + (" (and uncommitted changes)" if dirty else "")


def cpu_model() -> str:
    """The CPU's model name (/proc/cpuinfo), else what platform says."""
    if os.path.exists("/proc/cpuinfo"):
        with open("/proc/cpuinfo") as info:
            for line in info:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    return platform.processor() or "unknown CPU"


def load_average() -> str:
    """The 1-minute load average, e.g. '1.02' (what else the machine was doing)."""
    return f"{os.getloadavg()[0]:.2f}" if hasattr(os, "getloadavg") else "unknown"


def header() -> str:
    """'commit <sha>, <date>, <n> CPUs (<model>), Python <version>'."""
    return (f"{commit()}, {datetime.date.today().isoformat()}, {os.cpu_count()} CPUs ({cpu_model()}), "
            f"Python {platform.python_version()}")


def command_line(argv: Optional[Sequence[str]] = None, script: Optional[str] = None,
                 drop: Sequence[str] = ()) -> str:
    """The command that ran this script, as a user would type it from the repository's root:
    ``python3 <script relative to the repository> <arguments>`` (default: sys.argv), without the
    options in ``drop`` and their values (e.g. ``--note``, whose text the page shows anyway)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    kept: List[str] = []
    skip = False
    for arg in argv:
        if skip:
            skip = False
        elif arg in drop:
            skip = True
        elif not any(arg.startswith(d + "=") for d in drop):
            kept.append(arg)
    argv = kept
    path = pathlib.Path(script or sys.argv[0]).resolve()
    try:
        shown = str(path.relative_to(REPO))
    except ValueError:
        shown = str(path)
    args = []
    for arg in argv:  # paths inside the repository as relative paths
        candidate = pathlib.Path(arg)
        if candidate.is_absolute():
            try:
                arg = str(candidate.resolve().relative_to(REPO))
            except ValueError:
                pass
        args.append(arg)
    return shlex.join(["python3", shown, *args])


def page_header(title: str, command: str, notes: Iterable[str] = ()) -> str:
    """The top of a results page: the title, 'Made by `command` at <header>.' and one paragraph
    per note (how the run differs from the script's defaults, the load on the machine, ...)."""
    lines = [f"# {title}", "", f"Made by `{command}` at {header()}.", ""]
    for note in notes:
        lines += [note, ""]
    return "\n".join(lines)


def changed_options(parser, args, ignore: Sequence[str] = ("markdown",)) -> List[str]:
    """The options of ``args`` that differ from the parser's defaults, as
    '`--name value` (default d)' (for a page's note on a run shorter than the default)."""
    out = []
    for action in parser._actions:
        if action.dest in ("help", *ignore) or not action.option_strings:
            continue
        value, default = getattr(args, action.dest, None), action.default
        if value != default:
            shown = action.option_strings[-1] + ("" if isinstance(value, bool) else f" {value}")
            out.append(f"`{shown}` (default {default})")
    return out


def write_page(path: pathlib.Path, text: str) -> None:
    """Write a page (its directory made), ending in one newline."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text.rstrip("\n") + "\n")


# Tables ------------------------------------------------------------------------------------
def _cells(rows: Sequence[Sequence[object]]) -> List[List[str]]:
    return [["" if c is None else str(c) for c in row] for row in rows]


def markdown_table(columns: Sequence[str], rows: Sequence[Sequence[object]], align: str = "") -> str:
    """A Markdown table; ``align`` has one letter a column, ``l`` or ``r`` (default: the first
    column left, the others right)."""
    align = align or "l" + "r" * (len(columns) - 1)
    rule = ["---:" if a == "r" else "---" for a in align]
    lines = ["| " + " | ".join(columns) + " |", "|" + "|".join(rule) + "|"]
    for row in _cells(rows):
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in row) + " |")
    return "\n".join(lines)


def text_table(columns: Sequence[str], rows: Sequence[Sequence[object]], align: str = "") -> str:
    """The same table as aligned plain text (for a terminal)."""
    align = align or "l" + "r" * (len(columns) - 1)
    cells = [list(columns)] + _cells(rows)
    widths = [max(len(row[i]) for row in cells) for i in range(len(columns))]

    def line(row: Sequence[str]) -> str:
        return "  ".join(c.rjust(w) if a == "r" else c.ljust(w) for c, w, a in zip(row, widths, align)).rstrip()

    return "\n".join([line(cells[0]), "  ".join("-" * w for w in widths)] + [line(r) for r in cells[1:]])


class Report:
    """What a benchmark reports: paragraphs, sections and tables, printed as they come (as
    text) and kept, to be written as a results page by :meth:`write`."""

    def __init__(self, title: str, quiet: bool = False) -> None:
        self.title = title
        self.quiet = quiet
        self.load_at_start = load_average()
        self._blocks: List[str] = []

    def _print(self, text: str) -> None:
        if not self.quiet:
            print(text, flush=True)

    def section(self, heading: str) -> None:
        """A section heading (## in the page)."""
        self._print(f"\n{heading}\n{'=' * len(heading)}")
        self._blocks.append(f"## {heading}")

    def text(self, paragraph: str) -> None:
        """A paragraph (Markdown: `code` and *emphasis* print as they are)."""
        self._print(paragraph)
        self._blocks.append(paragraph)

    def table(self, columns: Sequence[str], rows: Sequence[Sequence[object]], align: str = "") -> None:
        """A table, printed aligned and written as Markdown."""
        self._print(text_table(columns, rows, align))
        self._blocks.append(markdown_table(columns, rows, align))

    def markdown(self, command: str, notes: Iterable[str] = ()) -> str:
        """The page: :func:`page_header` (with the load average at the start and at the end
        among the notes), then every block in order."""
        load = (f"Load average {self.load_at_start} at the start, {load_average()} at the end (other work on the "
                "machine slows the times more than the ratios).")
        return page_header(self.title, command, [*notes, load]) + "\n" + "\n\n".join(self._blocks) + "\n"

    def write(self, path: Optional[pathlib.Path], notes: Iterable[str] = (), argv: Optional[Sequence[str]] = None,
              script: Optional[str] = None) -> None:
        """Write the page to ``path`` (nothing if None); the command is this process's (its
        ``--note``, which is among the notes, left out)."""
        if path is None:
            return
        write_page(path, self.markdown(command_line(argv, script, drop=("--note",)), notes))
        self._print(f"wrote {path}")
