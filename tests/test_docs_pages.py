"""The user guide's page on result files (docs/guide/results_files.md) against what a run
records: every telemetry channel and every summary key is described there, and nothing
described there is missing from a run. Catches a channel added to cpp/sim/records.hpp, or a
metric added to SimResult.summary, without its description (and a stale description)."""
from __future__ import annotations

import pathlib
import re

import pytest

import snaphover as sh

PAGE = pathlib.Path(__file__).resolve().parents[1] / "docs" / "guide" / "results_files.md"


def _section(title: str) -> str:
    text = PAGE.read_text(encoding="utf-8")
    start = text.index(f"\n## {title}")
    end = text.find("\n## ", start + 1)
    return text[start:end if end >= 0 else len(text)]


def _first_column_names(section: str) -> set[str]:
    """The backticked names in the first column of the section's table rows."""
    names: set[str] = set()
    for line in section.splitlines():
        if line.startswith("| `"):
            names.update(re.findall(r"`([^`]+)`", line.split("|")[1]))
    return names


@pytest.fixture(scope="module")
def runs() -> list[sh.SimResult]:
    # Short runs of each scenario: the channels are declared once for all of them, the summary
    # keys depend on the estimators a scenario has.
    return [sh.scenarios.get(name, seed=0, overrides={"duration": 0.2}).run()
            for name in sorted(sh.scenarios.SCENARIOS)]


def test_every_channel_is_described(runs: list[sh.SimResult]) -> None:
    recorded = set().union(*(set(r.keys()) for r in runs))
    described = (_first_column_names(_section("Telemetry channels at the camera rate"))
                 | _first_column_names(_section("Telemetry channels at the dynamics rate")))
    assert recorded - described == set(), "channels a run records that the page does not describe"
    assert described - recorded == set(), "channels the page describes that no run records"


def test_every_summary_key_is_described(runs: list[sh.SimResult]) -> None:
    section = _section("`summary.json`")
    described = _first_column_names(section)
    fractions_row = next(line for line in section.splitlines() if "_finite_fraction" in line)
    described |= {f"{name}_finite_fraction" for name in re.findall(r"`([a-z_]+)`", fractions_row.split("|")[3])}
    keys = set().union(*(set(r.summary()) for r in runs))
    assert keys - described == set(), "summary keys the page does not describe"
    assert {k for k in described if not k.startswith("<")} - keys == set(), "described keys no summary has"
