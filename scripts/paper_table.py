#!/usr/bin/env python3
"""The paper comparison table over seeds: median and worst of each metric (docs/model.md § The
scenarios and what the paper reports, § Acceptance bounds).

Runs the paper's three experiments in Dryden W20 = 5 m/s gusts (their default) -- the 2D
snapshot (``snapshot-2d``), the 3D snapshot hover (``snapshot-3d``) and the bootstrapped
take-off (``takeoff``) -- plus the 2D run in calm air (``snapshot-2d-calm``: the same scenario
with ``wind_enabled = False``; vibration stays on), each for every seed and in four variants:

* ``dc_motor/vision``: the default drivetrain (docs/model.md § Drivetrain), the vision loop of
  the scenario;
* ``ideal/vision``: the previous, infinitely stiff drivetrain (``drivetrain = "ideal"``);
* ``dc_motor/truth``: the default drivetrain with the outer loop's horizontal position and
  velocity from truth (``horizontal_source = truth``), and in 3D and take-off the height too
  (``height_source = truth``), on the same seeds and gusts;
* ``paper/vision``: the vision loop under ``conditions = "paper"`` (the gust conditions under
  which the model gives the paper's gust swings: scripts/paper_gusts.py).

Usage::

    python3 scripts/paper_table.py                                # seeds 0-9, table on stdout
    python3 scripts/paper_table.py --workers 2 --json out/paper_table.json \\
        --markdown out/paper_table.md
    python3 scripts/paper_table.py --seeds 0:2 --cases snapshot-2d,takeoff \\
        --variants dc_motor/vision                                # a subset
    python3 scripts/paper_table.py --seeds 0:1 --duration 2       # smoke test only

``--seeds`` takes ``A:B`` (seeds A..B-1), a comma list or one seed. ``--duration`` overrides
every scenario's duration (for testing only: the paper's metrics need the full runs).
A progress bar over the runs goes to stderr; each run is deterministic per seed, so the table
does not depend on ``--workers``.

The table has one row per (scenario, metric) and the columns: the paper's report (docs/model.md §
The scenarios and what the paper reports), the acceptance bound (docs/model.md § Acceptance
bounds; empty for metrics that are only reported), then the median
and the worst over the seeds for each variant, and ``pass`` for the acceptance rows.
"Worst" is the worst in the direction that matters: the largest error, range, speed or
distance; for the signed take-off height error, the value with the largest magnitude.
A run that did not complete (status not ``ok``) counts as failing and all its metrics as NaN
(missing, never small); a worst cell with any missing value reads ``missing (n)`` and fails;
a median is taken over the runs that have the value and says how many are missing. Rows of
vision estimate errors are ``--`` in the truth column (the estimates are not in the loop
there; the JSON keeps them).

Truth feedback with the vision runs' structure (``--truth-hold snapshot``, the default): the
vision scenarios damp with velocity only until the snapshot and then hold the snapshot point,
but a truth-fed loop holds the origin with position feedback from t = 0 (the C++ loop resets
its reference to the origin at the snapshot). So each truth run is done twice: first until the
snapshot with velocity-only feedback (a ``position_feedback`` event off at t = 0), to find
where the vehicle is at the snapshot; then again from an initial position shifted by minus
that point, so that it is at the origin at the snapshot and the position hold switched on there
holds the snapshot point. The horizontal dynamics, gusts and controller do not depend on the
absolute position (the flat ground; velocity-only feedback before the snapshot), so the two
passes fly the same trajectory; the JSON records the residual (``hold_offset_m``).
``--truth-hold start`` instead just switches the sources: position held at the start point
from t = 0.

Pass/fail and exit status: the acceptance is judged per vision variant (``pass`` shows
``dc_motor / ideal``); the exit status is 1 if any acceptance row fails for ``dc_motor/vision``
(the default model; if that variant is not run, for any vision variant that is), else 0.
``--json PATH`` writes every run's metrics (strict JSON, NaN -> null), the rows and the
verdicts; ``--markdown PATH`` writes the results page (docs/results/paper_table.md): the header
of scripts/results_header.py (the command, commit, date and machine), what the columns are, the
table and the completion count.
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import math
import multiprocessing
import pathlib
import sys
import time
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
from results_header import command_line, page_header, write_page

from snaphover import acceptance

W20 = 5.0  # m/s, the scenarios' default; checked in every gust run

# Cases: id -> (scenario name, wind on, label in the table).
CASES: Dict[str, Tuple[str, bool, str]] = {
    "snapshot-2d": ("snapshot-2d", True, "2D snapshot, W20 = 5 m/s"),
    "snapshot-3d": ("snapshot-3d", True, "3D snapshot, W20 = 5 m/s"),
    "takeoff": ("takeoff", True, "take-off, W20 = 5 m/s"),
    "snapshot-2d-calm": ("snapshot-2d", False, "2D snapshot, calm air"),
}

# Variants: id -> (drivetrain, feedback, column label).
VARIANTS: Dict[str, Tuple[str, str, str]] = {
    "dc_motor/vision": ("dc_motor", "vision", "dc_motor vision"),
    "ideal/vision": ("ideal", "vision", "ideal vision"),
    "dc_motor/truth": ("dc_motor", "truth", "dc_motor truth fb"),
    "paper/vision": ("dc_motor", "vision", "paper conditions vision"),
}
# Variants flown under named conditions (settings CONDITIONS): the others under "baseline".
VARIANT_CONDITIONS: Dict[str, str] = {"paper/vision": "paper"}
GATE_VARIANT = "dc_motor/vision"


@dataclass(frozen=True)
class Row:
    """One (case, metric) row of the table."""

    case: str
    key: str            # SimResult.summary() key, or "completed"
    label: str
    paper: str          # what the paper reports (the model page's table of the scenarios), "" if nothing
    acceptance: str     # the acceptance bound as text (docs/model.md § Acceptance bounds), "" if reported only
    unit: str           # display unit: "cm", "cm/s", "m/s", "deg", "%", "runs"
    digits: int = 1
    worst: str = "max"  # "max": the largest is worst; "absmax": the largest magnitude
    limit: Optional[float] = None     # acceptance limit in summary() units (m, m/s, deg, -)
    strict: bool = False              # acceptance: worst < limit (else worst <= limit)
    estimate: bool = False            # a vision estimate error (not shown for truth feedback)


ROWS: List[Row] = [
    # 2D in gusts: the estimate and the hold are acceptance; the swings are reported.
    Row("snapshot-2d", "speed_at_1s", "speed at t = 1 s, from 2 m/s", "< 1 m/s within 1 s", "", "m/s", 2),
    Row("snapshot-2d", "height_range", "height range, whole run", "~10 cm", "", "cm"),
    Row("snapshot-2d", "height_range_after_snapshot", "height range after the snapshot", "~2 cm", "", "cm"),
    Row("snapshot-2d", "heading_range_deg", "heading range", "< 4 deg", "", "deg"),
    Row("snapshot-2d", "snapshot_position_rms_error", "snapshot estimate error, rms",
        "tracks truth within a few cm", "<= 1 cm rms", "cm", 2, limit=acceptance.SNAPSHOT_RMS_2D, estimate=True),
    Row("snapshot-2d", "max_distance_from_snapshot", "max distance from the snapshot point", "",
        "<= 8 cm", "cm", limit=acceptance.HOLD),
    Row("snapshot-2d", "completed", "runs completed", "", "all", "runs"),
    # 3D in gusts.
    Row("snapshot-3d", "height_estimate_rms_error", "height estimate error, rms", "follows truth",
        "<= 2 cm rms", "cm", 2, limit=acceptance.HEIGHT_RMS_3D, estimate=True),
    Row("snapshot-3d", "vertical_velocity_estimate_rms_error", "climb-rate estimate error, rms",
        "follows truth", "", "cm/s", 1, estimate=True),
    Row("snapshot-3d", "snapshot_position_rms_error", "snapshot estimate error, rms", "", "", "cm", 2,
        estimate=True),
    Row("snapshot-3d", "max_distance_from_snapshot", "max distance from the snapshot point",
        "held within a few cm", "", "cm"),
    Row("snapshot-3d", "height_range", "height range", "", "", "cm"),
    Row("snapshot-3d", "heading_range_deg", "heading range", "", "", "deg"),
    Row("snapshot-3d", "completed", "runs completed", "", "all", "runs"),
    # Take-off in gusts.
    Row("takeoff", "height_estimate_error_at_snapshot_relative", "height estimate error at the snapshot",
        "usable at snapshot time", "within 10 %", "%", 1, worst="absmax", limit=acceptance.TAKEOFF_HEIGHT_ERROR,
        estimate=True),
    Row("takeoff", "height_estimate_rms_error", "height estimate error, rms, whole run", "", "", "cm", 2,
        estimate=True),
    Row("takeoff", "snapshot_position_rms_error", "snapshot estimate error, rms", "", "", "cm", 2,
        estimate=True),
    Row("takeoff", "max_distance_from_snapshot", "max distance from the snapshot point",
        "hover held afterwards", "", "cm"),
    Row("takeoff", "height_range_after_snapshot", "height range after the snapshot", "", "", "cm"),
    Row("takeoff", "heading_range_deg", "heading range", "", "", "deg"),
    Row("takeoff", "completed", "runs completed", "", "all", "runs"),
    # 2D in calm air: the paper's numbers are acceptance.
    Row("snapshot-2d-calm", "speed_at_1s", "speed at t = 1 s, from 2 m/s", "< 1 m/s within 1 s",
        "< 1 m/s", "m/s", 2, limit=acceptance.CALM_SPEED_AT_1S, strict=True),
    Row("snapshot-2d-calm", "height_range", "height range, whole run", "~10 cm", "<= 10 cm", "cm",
        limit=acceptance.CALM_HEIGHT_RANGE),
    Row("snapshot-2d-calm", "height_range_after_snapshot", "height range after the snapshot", "~2 cm",
        "<= 2 cm", "cm", limit=acceptance.CALM_HEIGHT_RANGE_AFTER),
    Row("snapshot-2d-calm", "heading_range_deg", "heading range", "< 4 deg", "< 4 deg", "deg",
        limit=acceptance.CALM_HEADING_RANGE_DEG, strict=True),
    Row("snapshot-2d-calm", "snapshot_position_rms_error", "snapshot estimate error, rms",
        "tracks truth within a few cm", "", "cm", 2, estimate=True),
    Row("snapshot-2d-calm", "max_distance_from_snapshot", "max distance from the snapshot point", "", "",
        "cm"),
    Row("snapshot-2d-calm", "completed", "runs completed", "", "all", "runs"),
]

_SCALE = {"cm": 100.0, "cm/s": 100.0, "m/s": 1.0, "deg": 1.0, "%": 100.0, "runs": 1.0}


# Running -----------------------------------------------------------------------------------
def build_scenario(case: str, variant: str, seed: int, duration: Optional[float] = None, backend: str = ""):
    """The configured :class:`snaphover.scenarios.Scenario` of one run (truth shift not applied);
    backend: the render backend ("" = the default: $SNAPHOVER_GL, else auto)."""
    import snaphover as sh

    name, wind, _ = CASES[case]
    drivetrain, feedback, _ = VARIANTS[variant]
    s = sh.scenarios.get(name, seed)
    if variant in VARIANT_CONDITIONS:
        s.set("conditions", VARIANT_CONDITIONS[variant])
    c = s.config
    if wind:
        if not c.wind_enabled or c.wind.w20 != W20:
            raise RuntimeError(f"{name}: expected Dryden W20 = {W20} m/s by default, got "
                               f"wind_enabled={c.wind_enabled}, w20={c.wind.w20}")
    else:
        c.wind_enabled = False
    if not c.vibration_enabled:
        raise RuntimeError(f"{name}: expected the rotor vibration on")
    if duration is not None:
        c.duration = float(duration)
    if backend:
        s.set("render.backend", backend)
    # pybind11 structs: set the copy back and check it took effect.
    params = c.helicopter
    params.drivetrain = drivetrain
    c.helicopter = params
    if c.helicopter.drivetrain != drivetrain:
        raise RuntimeError(f"drivetrain {drivetrain!r} did not take effect (got {c.helicopter.drivetrain!r})")
    if feedback == "truth":
        c.horizontal_source = sh.HorizontalSource.truth
        if name != "snapshot-2d":
            c.height_source = sh.HeightSource.truth
        if c.horizontal_source != sh.HorizontalSource.truth:
            raise RuntimeError("horizontal_source = truth did not take effect")
    return s


def _truth_structured(s, result_from_loop) -> Tuple[Any, Dict[str, Any]]:
    """Truth feedback shaped like the vision run: velocity only until the snapshot, then hold
    the snapshot point (two passes; see the module docstring). Returns (result, info)."""
    import snaphover as sh

    c = s.config
    events = list(c.events)
    events.append(sh.Event(0.0, sh.EventKind.position_feedback, 0.0))
    c.events = events
    # Pass 1: until the snapshot (or the end).
    loop = s.build()
    while not loop.finished and not loop.has_snapshot:
        loop.run(5)
    first = result_from_loop(loop, s.name, s.seed, s.settings())
    k = first.snapshot_index()
    point = None if k is None else np.asarray(first.position[k, :2], dtype=float)
    if point is None or not np.all(np.isfinite(point)):
        # No snapshot (the run ended or diverged first): pass 1 is the run.
        loop.run()
        return result_from_loop(loop, s.name, s.seed, s.settings()), {"truth_passes": 1, "hold_offset_m": None}
    # Pass 2: shifted so the vehicle is at the origin (the truth loop's reference) at the snapshot.
    c.initial_position_ne = np.asarray(c.initial_position_ne, dtype=float) - point
    result = s.run()
    k2 = result.snapshot_index()
    offset = mismatch = None
    if k2 is not None and len(result.position) > k2:
        offset = float(np.hypot(*result.position[k2, :2]))
        n = min(k + 1, k2 + 1, len(first.velocity))
        mismatch = float(np.max(np.abs(result.velocity[:n] - first.velocity[:n])))
    # hold_offset_m: distance of the vehicle from the held point at the snapshot (~0);
    # pass_mismatch_mps: largest velocity difference between the passes up to the snapshot (~0).
    return result, {"truth_passes": 2, "hold_offset_m": offset, "pass_mismatch_mps": mismatch,
                    "snapshot_point_m": point.tolist()}


def run_one(job: Tuple[str, str, int, Optional[float], str]) -> Dict[str, Any]:
    """Run one (case, variant, seed) and return its record (plain Python, picklable)."""
    case, variant, seed, duration, truth_hold, *rest = job
    backend = rest[0] if rest else ""
    from snaphover.scenarios import result_from_loop

    drivetrain, feedback, _ = VARIANTS[variant]
    record: Dict[str, Any] = {"case": case, "scenario": CASES[case][0], "variant": variant,
                              "drivetrain": drivetrain, "feedback": feedback, "seed": int(seed),
                              "wind": CASES[case][1]}
    t0 = time.perf_counter()
    try:
        s = build_scenario(case, variant, seed, duration, backend)
        record["duration_s"] = float(s.config.duration)
        record["backend"] = backend
        if feedback == "truth" and truth_hold == "snapshot":
            result, info = _truth_structured(s, result_from_loop)
            record.update(info)
        else:
            result = s.run()
        summary = result.summary()
        record["status"] = result.status
        record["summary"] = summary
    except Exception as exc:  # noqa: BLE001 - a run that raises is a run that did not complete
        record["status"] = f"error: {type(exc).__name__}: {exc}"
        record["summary"] = {}
    record["elapsed_s"] = time.perf_counter() - t0
    record["completed"] = record["status"] == "ok"
    # The table's metrics: everything numeric NaN for a run that did not complete.
    metrics = {}
    for row in ROWS:
        if row.case != case or row.key == "completed":
            continue
        value = record["summary"].get(row.key, math.nan)
        value = float(value) if isinstance(value, (int, float)) and value is not None else math.nan
        metrics[row.key] = value if record["completed"] else math.nan
    record["metrics"] = metrics
    return record


def run_all(jobs: Sequence[Tuple[str, str, int, Optional[float], str]], workers: int = 1,
            progress: bool = True) -> List[Dict[str, Any]]:
    """Run every job in a process pool; the records come back in job order."""
    from tqdm.auto import tqdm

    records: List[Optional[Dict[str, Any]]] = [None] * len(jobs)
    context = multiprocessing.get_context("spawn")  # no OSMesa/thread state inherited by fork
    with cf.ProcessPoolExecutor(max_workers=max(1, int(workers)), mp_context=context) as pool:
        futures = {pool.submit(run_one, job): i for i, job in enumerate(jobs)}
        with tqdm(total=len(jobs), desc="paper table", unit="run", file=sys.stderr, disable=not progress) as bar:
            for future in cf.as_completed(futures):
                i = futures[future]
                case, variant, seed = jobs[i][:3]
                try:
                    records[i] = future.result()
                except Exception as exc:  # noqa: BLE001 - e.g. a worker that crashed
                    records[i] = {"case": case, "scenario": CASES[case][0], "variant": variant,
                                  "drivetrain": VARIANTS[variant][0], "feedback": VARIANTS[variant][1],
                                  "seed": int(seed), "wind": CASES[case][1],
                                  "status": f"error: {type(exc).__name__}: {exc}", "completed": False,
                                  "summary": {}, "metrics": {r.key: math.nan for r in ROWS
                                                             if r.case == case and r.key != "completed"}}
                bar.set_postfix_str(f"{case} {variant} seed {seed}", refresh=False)
                bar.update(1)
    return [r for r in records if r is not None]


# Statistics --------------------------------------------------------------------------------
def _badness(row: Row, value: float) -> float:
    return abs(value) if row.worst == "absmax" else value


def cell_stats(row: Row, values: Sequence[float]) -> Dict[str, Any]:
    """Median and worst over seeds; missing (NaN) values are counted, never taken as small."""
    values = [float(v) for v in values]
    finite = [v for v in values if math.isfinite(v)]
    missing = len(values) - len(finite)
    median = float(np.median(finite)) if finite else math.nan
    worst = max(finite, key=lambda v: _badness(row, v)) if finite else math.nan
    passed = None
    if row.limit is not None:
        if missing or not values:
            passed = False
        else:
            bad = _badness(row, worst)
            passed = bool(bad < row.limit) if row.strict else bool(bad <= row.limit)
    return {"n": len(values), "missing": missing, "median": median,
            "worst": math.nan if missing else worst, "worst_of_present": worst, "pass": passed}


def completed_stats(records: Sequence[Dict[str, Any]]) -> Dict[str, Any]:
    done = sum(1 for r in records if r["completed"])
    return {"n": len(records), "completed": done, "pass": bool(records) and done == len(records)}


def table_rows(records: Sequence[Dict[str, Any]], cases: Sequence[str], variants: Sequence[str]) -> List[Dict[str, Any]]:
    """Per row: the cells of every variant and the verdicts."""
    out = []
    for row in ROWS:
        if row.case not in cases:
            continue
        cells = {}
        for variant in variants:
            runs = [r for r in records if r["case"] == row.case and r["variant"] == variant]
            if row.key == "completed":
                cells[variant] = completed_stats(runs)
            else:
                cells[variant] = cell_stats(row, [r["metrics"].get(row.key, math.nan) for r in runs])
        acceptance = bool(row.acceptance)
        verdicts = {v: cells[v]["pass"] for v in variants if acceptance and VARIANTS[v][1] == "vision"}
        out.append({"case": row.case, "metric": row.key, "label": row.label, "paper": row.paper,
                    "acceptance": row.acceptance, "unit": row.unit, "limit": row.limit,
                    "worst_direction": row.worst, "cells": cells, "pass": verdicts})
    return out


def gate_variants(variants: Sequence[str]) -> List[str]:
    if GATE_VARIANT in variants:
        return [GATE_VARIANT]
    return [v for v in variants if VARIANTS[v][1] == "vision"]


def overall_pass(rows: Sequence[Dict[str, Any]], variants: Sequence[str]) -> bool:
    gate = gate_variants(variants)
    return all(r["pass"].get(v) is not False for r in rows for v in gate)


# Formatting --------------------------------------------------------------------------------
def _fmt(row: Row, value: float) -> str:
    if not math.isfinite(value):
        return "missing"
    v = value * _SCALE[row.unit]
    sign = "+" if row.worst == "absmax" and v > 0 else ""
    return f"{sign}{v:.{row.digits}f}"


def _unit(row: Row) -> str:
    return "" if row.unit == "runs" else f" ({row.unit})"


def format_cells(row: Row, cell: Dict[str, Any], feedback: str) -> Tuple[str, str]:
    if row.key == "completed":
        return f"{cell['completed']}/{cell['n']}", ""
    if row.estimate and feedback == "truth":
        return "--", "--"
    if cell["n"] == 0:
        return "", ""
    if cell["missing"] == cell["n"]:
        return "missing", f"missing ({cell['missing']})"
    median = _fmt(row, cell["median"])
    if cell["missing"]:
        median += f" ({cell['missing']} missing)"
        worst = f"missing ({cell['missing']})"
    else:
        worst = _fmt(row, cell["worst"])
    return median, worst


def markdown_table(rows: Sequence[Dict[str, Any]], records: Sequence[Dict[str, Any]],
                   variants: Sequence[str], seeds: Sequence[int], duration: Optional[float],
                   backend: str = "") -> str:
    by_key = {(r.case, r.key): r for r in ROWS}
    vision = [v for v in variants if VARIANTS[v][1] == "vision"]
    header = ["scenario", "metric", "paper reports", "acceptance"]
    for v in variants:
        header += [f"{VARIANTS[v][2]} median", f"{VARIANTS[v][2]} worst"]
    header.append("pass (" + " / ".join(v.split("/")[0] for v in vision) + ")")
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    previous_case = None
    for r in rows:
        row = by_key[(r["case"], r["metric"])]
        label = CASES[row.case][2] if row.case != previous_case else ""
        previous_case = row.case
        cells = [label, row.label + _unit(row), row.paper, row.acceptance]
        for v in variants:
            cells += list(format_cells(row, r["cells"][v], VARIANTS[v][1]))
        verdict = ""
        if r["pass"]:
            verdict = " / ".join("pass" if r["pass"][v] else "**FAIL**" for v in vision if v in r["pass"])
        cells.append(verdict)
        lines.append("| " + " | ".join(cells) + " |")
    done = sum(1 for rec in records if rec["completed"])
    seeds = list(seeds)
    if len(seeds) == 1:
        seeds_text = f"seed {seeds[0]}"
    elif seeds == list(range(seeds[0], seeds[-1] + 1)):
        seeds_text = f"seeds {seeds[0]}-{seeds[-1]}"
    else:
        seeds_text = "seeds " + ", ".join(str(s) for s in seeds)
    notes = [
        "",
        f"Runs completed: {done}/{len(records)} ({seeds_text}"
        + (f"; duration overridden to {duration:g} s, for testing only" if duration is not None else "")
        + (f"; rendered with the {backend} backend" if backend else "")
        + "). Median and worst over the seeds; worst = largest error, range, speed or distance "
          "(take-off height error: largest magnitude); a run that did not complete counts as failing "
          "and its metrics as missing. `--`: a vision estimate, not in the loop with truth feedback.",
    ]
    failed = [rec for rec in records if not rec["completed"]]
    if failed:
        notes.append("")
        notes.append("Runs that did not complete:")
        for rec in failed:
            notes.append(f"- {rec['case']} {rec['variant']} seed {rec['seed']}: {rec['status']}")
    return "\n".join(lines + notes) + "\n"


PAGE_TITLE = "The paper's numbers against the simulator's"


def results_page(table: str, command: str, elapsed: float, workers: int) -> str:
    """The results page: the header, what is run and what the columns are, then the table."""
    intro = (
        "The paper's three experiments in Dryden gusts of W20 = 5 m/s, the 2D snapshot (`snapshot-2d`), the 3D "
        "snapshot hover (`snapshot-3d`) and the bootstrapped take-off (`takeoff`), and the 2D run in calm air "
        "(wind off, vibration on), each over seeds and in four variants, the column groups: "
        f"*{VARIANTS['dc_motor/vision'][2]}*, the default DC-motor drivetrain with the scenario's vision loop; "
        f"*{VARIANTS['ideal/vision'][2]}*, the infinitely stiff drivetrain, flown with the gains tuned for the "
        f"DC motor; *{VARIANTS['dc_motor/truth'][2]}*, the outer loop's position and velocity (in 3D and "
        "take-off the height too) from truth on the same seeds and gusts, damping until the snapshot and then "
        f"holding the snapshot point as the vision runs do; *{VARIANTS['paper/vision'][2]}*, the vision loop "
        "under `conditions = \"paper\"`, the gust conditions under which the model gives the paper's gust "
        "swings ([the gust study](paper_gusts.md)).")
    columns = (
        "Columns: what the paper reports; the acceptance bound the simulator must meet (the model page, "
        "section *Acceptance bounds*; empty for a metric that is only reported); then the median and the worst "
        "over the seeds for each variant; and whether the acceptance rows pass, per vision variant. The exit "
        "status of the script is 1 if any acceptance row fails for `dc_motor/vision`.")
    timing = f"The runs took {elapsed / 60:.1f} min of wall time with {workers} worker process(es)."
    return page_header(PAGE_TITLE, command, [intro, columns, timing]) + "\n" + table


# Command line ------------------------------------------------------------------------------
def parse_seeds(text: str) -> List[int]:
    text = text.strip()
    if ":" in text:
        a, b = text.split(":", 1)
        seeds = list(range(int(a), int(b)))
    else:
        seeds = [int(s) for s in text.split(",") if s.strip()]
    if not seeds:
        raise argparse.ArgumentTypeError(f"no seeds in {text!r}")
    return seeds


def _parse_list(text: str, known: Sequence[str], what: str) -> List[str]:
    items = [s.strip() for s in text.split(",") if s.strip()]
    for item in items:
        if item not in known:
            raise argparse.ArgumentTypeError(f"unknown {what} {item!r}; choose from {', '.join(known)}")
    if not items:
        raise argparse.ArgumentTypeError(f"no {what} given")
    return [k for k in known if k in items]  # table order


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     epilog="See the module docstring (scripts/paper_table.py) for details.")
    parser.add_argument("--seeds", type=parse_seeds, default=list(range(10)), help="A:B, a comma list or one seed (default 0:10)")
    parser.add_argument("--workers", type=int, default=1, help="processes running the scenarios (default 1)")
    parser.add_argument("--cases", type=lambda t: _parse_list(t, list(CASES), "case"), default=list(CASES),
                        help="comma list of " + ", ".join(CASES) + " (default all)")
    parser.add_argument("--variants", type=lambda t: _parse_list(t, list(VARIANTS), "variant"),
                        default=list(VARIANTS), help="comma list of " + ", ".join(VARIANTS) + " (default all)")
    parser.add_argument("--truth-hold", choices=("snapshot", "start"), default="snapshot",
                        help="truth feedback: hold the snapshot point after velocity-only damping, as the "
                             "vision runs do (default), or hold the start point from t = 0")
    parser.add_argument("--duration", type=float, default=None,
                        help="override every scenario's duration (s); for testing only")
    parser.add_argument("--json", type=pathlib.Path, default=None, help="write all per-run metrics (strict JSON)")
    parser.add_argument("--markdown", type=pathlib.Path, default=None, help="write the Markdown table")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    parser.add_argument("--backend", default="",
                        help="render backend of every run (cpu, egl, osmesa, ...; default: $SNAPHOVER_GL, else auto); "
                             "results are deterministic per backend")
    args = parser.parse_args(argv)
    if args.workers < 1:
        parser.error("--workers must be at least 1")
    if args.duration is not None and not (math.isfinite(args.duration) and args.duration > 0):
        parser.error("--duration must be positive")

    from snaphover.results import dumps_json

    if args.backend:
        import snaphover as sh

        if args.backend not in sh.render.GL_BACKEND_CHOICES:
            parser.error(f"--backend must be one of {', '.join(sh.render.GL_BACKEND_CHOICES)}, got {args.backend!r}")
    jobs = [(case, variant, seed, args.duration, args.truth_hold, args.backend)
            for case in args.cases for variant in args.variants for seed in args.seeds]
    t0 = time.perf_counter()
    records = run_all(jobs, workers=args.workers, progress=not args.no_progress)
    elapsed = time.perf_counter() - t0
    rows = table_rows(records, args.cases, args.variants)
    passed = overall_pass(rows, args.variants)
    text = markdown_table(rows, records, args.variants, args.seeds, args.duration, args.backend)
    sys.stdout.write(text)
    gate = gate_variants(args.variants)
    failing = [f"{r['case']}: {r['label']}" for r in rows for v in gate if r["pass"].get(v) is False]
    sys.stdout.write(("\nAcceptance: all rows pass" if passed else
                      f"\nAcceptance: {len(failing)} row(s) fail for {', '.join(gate)}") + "\n")
    if args.markdown is not None:
        write_page(args.markdown, results_page(text, command_line(argv, __file__), elapsed, args.workers))
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        done = sum(1 for r in records if r["completed"])
        payload = {
            "seeds": list(args.seeds), "cases": list(args.cases), "variants": list(args.variants),
            "duration_override": args.duration, "truth_hold": args.truth_hold, "w20": W20,
            "workers": args.workers, "elapsed_s": elapsed,
            "completed": done, "total": len(records), "gate_variants": gate, "passed": passed,
            "rows": rows, "runs": records,
        }
        args.json.write_text(dumps_json(payload, indent=1) + "\n")
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
