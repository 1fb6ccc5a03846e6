"""scripts/paper_table.py: the paper comparison table over seeds, on a tiny configuration."""
from __future__ import annotations

import json
import math
import pathlib
import sys

import pytest

SCRIPTS = pathlib.Path(__file__).resolve().parent.parent / "scripts"
sys.path.insert(0, str(SCRIPTS))  # also seen by the spawned workers (multiprocessing passes sys.path)
import paper_table  # noqa: E402


def _strict(text: str):
    def reject(constant):
        raise ValueError(f"non-standard JSON constant {constant}")

    return json.loads(text, parse_constant=reject)


def test_table_rows_and_strict_json(tmp_path, capsys):
    out_json = tmp_path / "table.json"
    out_md = tmp_path / "table.md"
    code = paper_table.main(["--seeds", "0:1", "--duration", "2", "--workers", "2",
                             "--json", str(out_json), "--markdown", str(out_md)])
    printed = capsys.readouterr()
    assert code in (0, 1)
    data = _strict(out_json.read_text())
    # Every run (4 cases x 4 variants x 1 seed) is recorded, in job order, with its metrics.
    assert data["seeds"] == [0] and data["duration_override"] == 2.0
    assert data["total"] == len(data["runs"]) == 16
    assert [(r["case"], r["variant"]) for r in data["runs"]] == [
        (c, v) for c in paper_table.CASES for v in paper_table.VARIANTS]
    assert data["completed"] == sum(r["completed"] for r in data["runs"])
    for run in data["runs"]:
        assert run["seed"] == 0 and run["summary"].get("duration", 2.0) <= 2.0 + 1e-9
        assert run["duration_s"] == 2.0
        assert set(run["metrics"]) == {r.key for r in paper_table.ROWS
                                       if r.case == run["case"] and r.key != "completed"}
        if not run["completed"]:
            assert all(v is None for v in run["metrics"].values())
    # No snapshot within 2 s in 2D (t = 3 s) or the take-off (end of the climb): those rows fail,
    # as missing, so the exit status says the acceptance fails.
    assert code == 1 and data["passed"] is False
    # The table: one row per (scenario, metric), the columns of every variant and the verdict.
    lines = [l for l in printed.out.splitlines() if l.startswith("|")]
    header = [c.strip() for c in lines[0].strip("|").split("|")]
    assert header[:4] == ["scenario", "metric", "paper reports", "acceptance"]
    assert header[4:12] == ["dc_motor vision median", "dc_motor vision worst", "ideal vision median",
                            "ideal vision worst", "dc_motor truth fb median", "dc_motor truth fb worst",
                            "paper conditions vision median", "paper conditions vision worst"]
    assert header[12].startswith("pass")
    body = lines[2:]
    assert len(body) == len(paper_table.ROWS) == len(data["rows"])
    assert [(r["case"], r["metric"]) for r in data["rows"]] == [(r.case, r.key) for r in paper_table.ROWS]
    for line, row in zip(body, paper_table.ROWS):
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert len(cells) == len(header)
        assert cells[1].startswith(row.label)
        if row.acceptance:
            assert cells[3] == row.acceptance and cells[12]
        else:
            assert cells[12] == ""
    snapshot_rms = body[[r.key for r in paper_table.ROWS].index("snapshot_position_rms_error")]
    assert "missing (1)" in snapshot_rms and "**FAIL**" in snapshot_rms
    assert f"Runs completed: {data['completed']}/16" in printed.out
    assert "duration overridden to 2 s" in printed.out
    # The page: the header (the command that made it), then the printed table.
    page = out_md.read_text()
    assert page.startswith(f"# {paper_table.PAGE_TITLE}\n") and "Made by `python3 scripts/paper_table.py --seeds 0:1" in page
    table = printed.out[:printed.out.index("\nAcceptance:")]
    assert table in page
    assert "paper table" in printed.err  # the tqdm bar


def test_missing_values_count_as_failing_never_as_small():
    row = next(r for r in paper_table.ROWS if r.key == "max_distance_from_snapshot" and r.limit is not None)
    ok = paper_table.cell_stats(row, [0.01, 0.03, 0.02])
    assert ok["median"] == pytest.approx(0.02) and ok["worst"] == pytest.approx(0.03) and ok["pass"] is True
    lost = paper_table.cell_stats(row, [0.01, math.nan, 0.02])
    assert lost["missing"] == 1 and math.isnan(lost["worst"]) and lost["pass"] is False
    assert paper_table.cell_stats(row, [0.01, 0.09])["pass"] is False
    signed = next(r for r in paper_table.ROWS if r.worst == "absmax")
    s = paper_table.cell_stats(signed, [0.02, -0.065, 0.05])
    assert s["worst"] == pytest.approx(-0.065) and s["pass"] is True
    assert paper_table.cell_stats(signed, [-0.11])["pass"] is False
    strict = next(r for r in paper_table.ROWS if r.strict)
    assert paper_table.cell_stats(strict, [strict.limit])["pass"] is False
    assert paper_table.parse_seeds("0:10") == list(range(10))
    assert paper_table.parse_seeds("3,5") == [3, 5]
