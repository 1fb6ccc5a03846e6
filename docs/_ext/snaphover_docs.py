"""The docs' tables generated from the code at build time (a local Sphinx extension).

``snaphover-settings``
    Every setting of the settings language (snaphover.settings.Scenario): its type, the
    scenarios' defaults, unit, range and meaning, one section per subject, from
    ``snaphover._setting_info`` (which holds the units, ranges and meanings the bindings' docstrings
    do not). With the argument ``shortcuts``: the shortcut keys instead.
``snaphover-cli``
    The command-line reference: every command of ``snaphover`` with its usage, description and
    each argument's default, choices and help, read from ``snaphover.cli.build_parser()``.
"""
from __future__ import annotations

import argparse
from typing import Any, Dict, Iterable, List, Sequence, Tuple, Union

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.util.docutils import SphinxDirective

Cell = Union[str, nodes.Node]


def _cell(value: Cell) -> nodes.entry:
    entry = nodes.entry()
    if isinstance(value, nodes.Node):
        paragraph = value if isinstance(value, nodes.paragraph) else nodes.paragraph("", "", value)
    else:
        paragraph = nodes.paragraph(text=value)
    entry += paragraph
    return entry


def _table(columns: Sequence[str], rows: Iterable[Sequence[Cell]], widths: Sequence[int]) -> nodes.table:
    table = nodes.table(classes=["snaphover-generated", "colwidths-given"])
    table["support_smartquotes"] = False  # "--force" and 'dc_motor' as the code has them
    group = nodes.tgroup(cols=len(columns))
    table += group
    for width in widths:
        group += nodes.colspec(colwidth=width)
    head = nodes.thead()
    group += head
    head += nodes.row("", *[_cell(c) for c in columns])
    body = nodes.tbody()
    group += body
    for row in rows:
        body += nodes.row("", *[_cell(c) for c in row])
    return table


def _literal(text: str) -> nodes.paragraph:
    return nodes.paragraph("", "", nodes.literal(text, text)) if text else nodes.paragraph(text="")


class _Sections(SphinxDirective):
    """A directive whose output is sections (their ids made unique in the document)."""

    def section(self, title: str, id_prefix: str) -> nodes.section:
        section = nodes.section()
        section["support_smartquotes"] = False  # the code's text as it is: "--force", not an en dash
        section["names"].append(nodes.fully_normalize_name(f"{id_prefix} {title}"))
        section += nodes.title(text=title)
        self.state.document.note_implicit_target(section, section)  # gives it its id
        return section


# Settings ------------------------------------------------------------------------------------
_COLUMNS = ["setting", "default", "accepts", "meaning"]
_WIDTHS = [26, 14, 22, 38]


def _accepts(row: Any) -> str:
    """The type, unit and range in one cell: "real in s: (0, 86400]", "integer: [1, 8]", "switch"."""
    head = row.kind + (f" in {row.unit}" if row.unit else "")
    return f"{head}: {row.range}" if row.range else head


def _default(text: str) -> Cell:
    """A default as code, or as text where it lists each scenario's (or each key's) value."""
    return "" if not text else text if "; " in text else _literal(text)


def _merged(rows: Sequence[Any]) -> Tuple[str, List[List[Cell]]]:
    """A struct's rows under one title: "helicopter.*" with the fields' names, or for the same
    struct under several keys ("flow", "snapshot") "{flow,snapshot}.*" with one row a field and
    each key's default where they differ."""
    prefixes = list(dict.fromkeys(r.key.rsplit(".", 1)[0] for r in rows))
    common = prefixes[0].rsplit(".", 1)[0] + "." if len(prefixes) > 1 and "." in prefixes[0] else ""
    title = f"{prefixes[0]}.*" if len(prefixes) == 1 else \
        common + "{" + ",".join(p[len(common):] for p in prefixes) + "}.*"
    by_field: Dict[str, List[Any]] = {}
    for row in rows:
        by_field.setdefault(row.key.rsplit(".", 1)[1], []).append(row)
    cells = []
    for field, same in by_field.items():
        defaults = [r.default for r in same]
        if len(set(defaults)) == 1:
            default = _default(defaults[0])
        else:
            default = "; ".join(f"{r.key.rsplit('.', 1)[0][len(common):]}: {r.default}" for r in same)
        cells.append([_literal(field), default, _accepts(same[0]), same[0].meaning])
    return title, cells


class SettingsDirective(_Sections):
    """``{snaphover-settings}`` (every setting) or ``{snaphover-settings} shortcuts``."""

    optional_arguments = 1

    def run(self) -> List[nodes.Node]:
        from snaphover import _setting_info as info

        if self.arguments and self.arguments[0] == "shortcuts":
            return [_table(["shortcut", "default", "accepts", "sets"],
                           [[_literal(r.key), _default(r.default), _accepts(r), r.meaning]
                            for r in info.shortcut_rows()], _WIDTHS)]
        if self.arguments:
            raise self.error(f"snaphover-settings takes no argument or 'shortcuts', got {self.arguments[0]!r}")
        topics: List[Tuple[str, List[Any], Dict[str, List[Any]]]] = []
        previous = None
        for row in info.setting_rows():
            top = row.key.split(".")[0]
            if (top in info.TOPICS and top != previous) or not topics:
                topics.append((info.TOPICS.get(top, top), [], {}))
            previous = top
            _, own, structs = topics[-1]
            if row.group == "ClosedLoopConfig":
                own.append(row)
            else:
                structs.setdefault(row.group, []).append(row)
        out: List[nodes.Node] = []
        for title, own, structs in topics:
            section = self.section(title, "settings")
            if own:
                section += _table(_COLUMNS, [[_literal(r.key), _default(r.default), _accepts(r), r.meaning]
                                             for r in own], _WIDTHS)
            for group, rows in structs.items():
                sub_title, cells = _merged(rows)
                sub = self.section(sub_title, "settings")
                sub += nodes.paragraph(text=info.STRUCTS.get(group, ""))
                sub += _table(_COLUMNS, cells, _WIDTHS)
                section += sub
            out.append(section)
        return out


# The command line ----------------------------------------------------------------------------
def _help(parser: argparse.ArgumentParser, action: argparse.Action) -> str:
    if not action.help or action.help == argparse.SUPPRESS:
        return ""
    return " ".join(parser._get_formatter()._expand_help(action).split())


def _option_default(action: argparse.Action) -> str:
    if isinstance(action, (argparse._StoreTrueAction, argparse._StoreFalseAction, argparse._HelpAction)):
        return ""
    default = action.default
    if default is None or default == argparse.SUPPRESS or default == []:
        return ""
    return str(default)


def _argument(action: argparse.Action) -> str:
    if not action.option_strings:
        return action.metavar if isinstance(action.metavar, str) else action.dest
    metavar = "" if action.nargs == 0 else " " + (action.metavar if isinstance(action.metavar, str)
                                                   else action.dest.upper())
    return ", ".join(action.option_strings) + metavar


def _arguments_table(parser: argparse.ArgumentParser) -> nodes.table:
    rows = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction) or action.help == argparse.SUPPRESS:
            continue
        choices = ", ".join(str(c) for c in action.choices) if action.choices else ""
        rows.append([_literal(_argument(action)), _literal(_option_default(action)) if _option_default(action) else "",
                     choices, _help(parser, action)])
    return _table(["argument", "default", "choices", "meaning"], rows, [22, 12, 16, 50])


class CliDirective(_Sections):
    """``{snaphover-cli}``: one section per command of ``snaphover``."""

    def run(self) -> List[nodes.Node]:
        from snaphover.cli import build_parser

        parser = build_parser()
        out: List[nodes.Node] = [nodes.literal_block(text=parser.format_usage().strip())]
        if parser.epilog:  # body elements before the sections
            epilog = nodes.paragraph(text=parser.epilog)
            epilog["support_smartquotes"] = False
            out.append(epilog)
        commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        helps = {c.dest: c.help for c in commands._choices_actions}
        for name, sub in commands.choices.items():
            section = self.section(f"snaphover {name}", "cli")
            section += nodes.paragraph(text=sub.description or helps.get(name) or "")
            section += nodes.literal_block(text=sub.format_usage().strip())
            section += _arguments_table(sub)
            if sub.epilog:
                section += nodes.paragraph(text=sub.epilog)
            out.append(section)
        return out


def setup(app: Sphinx) -> Dict[str, Any]:
    app.add_directive("snaphover-settings", SettingsDirective)
    app.add_directive("snaphover-cli", CliDirective)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
