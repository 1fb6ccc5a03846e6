"""What the benchmarks share: scripts/results_header.py's :class:`Report` (print a table as text,
write it as the benchmark's results page, docs/results/benchmark_<name>.md, with ``--markdown``)
and the page's notes on the options a run used."""
from __future__ import annotations

import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "scripts"))

from results_header import Report, changed_options, cpu_model  # noqa: E402

__all__ = ["Report", "add_markdown_option", "cpu_model", "options_note"]


def add_markdown_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--markdown", type=pathlib.Path, default=None, metavar="PATH",
                        help="also write what is printed as a results page (Markdown), e.g. "
                             "docs/results/benchmark_<name>.md")
    parser.add_argument("--note", default="", metavar="TEXT",
                        help="a sentence for the page's header, e.g. why the run is shorter than the default")


def options_note(parser: argparse.ArgumentParser, args: argparse.Namespace) -> list:
    """The page's note on a run with other options than the defaults (e.g. fewer repeats)."""
    changed = changed_options(parser, args, ignore=("markdown", "note"))
    note = [args.note] if getattr(args, "note", "") else []
    if not changed:
        return note + ["Every option at its default."]
    return note + ["Options not at their defaults: " + ", ".join(changed) + "."]
