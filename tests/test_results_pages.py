"""The results pages' shared parts (scripts/results_header.py) and the benchmarks' --markdown:
the header names the command as typed from the repository's root, tables come out the same as
text and Markdown, and every benchmark takes --markdown."""
from __future__ import annotations

import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "scripts"))
import results_header  # noqa: E402


def test_the_header_names_the_command_commit_and_machine():
    command = results_header.command_line(["--seeds", "0:2", "--markdown", str(REPO / "docs" / "x.md")],
                                          script=str(REPO / "scripts" / "paper_table.py"))
    assert command == "python3 scripts/paper_table.py --seeds 0:2 --markdown docs/x.md"
    assert results_header.command_line(["--note", "a b", "--runs", "3", "--note=c"], script="x.py",
                                       drop=("--note",)).endswith("x.py --runs 3")
    page = results_header.page_header("A title", command, ["A note."])
    lines = page.splitlines()
    assert lines[0] == "# A title" and lines[2].startswith(f"Made by `{command}` at commit ")
    assert f"{os.cpu_count()} CPUs (" in lines[2] and ", Python 3." in lines[2]
    assert "A note." in lines


def test_tables_as_markdown_and_text():
    columns, rows = ["name", "value"], [["a|b", 1.5], ["c", None]]
    md = results_header.markdown_table(columns, rows).splitlines()
    assert md == ["| name | value |", "|---|---:|", "| a\\|b | 1.5 |", "| c |  |"]
    text = results_header.text_table(columns, rows).splitlines()
    assert text[0].split() == ["name", "value"] and text[2].startswith("a|b") and text[2].endswith("1.5")


def test_a_report_prints_and_writes_its_page(tmp_path, capsys):
    report = results_header.Report("Benchmark: x")
    report.section("Part")
    report.text("Some `code`.")
    report.table(["k", "v"], [["a", "1"]])
    path = tmp_path / "page.md"
    report.write(path, ["Every option at its default."], argv=["--markdown", str(path)],
                 script=str(REPO / "benchmarks" / "x.py"))
    printed = capsys.readouterr().out
    assert "Part\n====" in printed and "Some `code`." in printed
    page = path.read_text()
    assert page.startswith("# Benchmark: x\n\nMade by `python3 benchmarks/x.py --markdown ")
    assert "## Part\n\nSome `code`.\n\n| k | v |\n|---|---:|\n| a | 1 |\n" in page
    assert "Every option at its default." in page and "Load average " in page


@pytest.mark.parametrize("name", ["closed_loop", "dynamics", "render", "sweep", "vision"])
def test_every_benchmark_takes_markdown(name):
    out = subprocess.run([sys.executable, str(REPO / "benchmarks" / f"{name}.py"), "--help"], capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "--markdown" in out.stdout
