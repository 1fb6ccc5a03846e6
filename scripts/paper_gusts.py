#!/usr/bin/env python3
"""Which of the paper's unstated assumptions gives its smaller gust swings: a study on sh.sweep.

The 2D snapshot run in W20 = 5 m/s gusts swings the height ~27 cm here (median, seeds 0-9)
against the paper's ~10 cm (~2 cm after the snapshot) and its heading < 4 deg. This script flies
that run under each candidate assumption the paper does not state, one at a time, then in the
combinations the single factors point to, each variant with its height and yaw loops retuned
by the project's ITAE tuner (snaphover.tuning.tune_itae) on that variant's own linearisation:

* the gust convection speed: the airspeed as the vehicle flies (wind.convection = airspeed,
  floor 0.5 m/s), or fixed at 0.5, 1, 2 m/s (the default 5 m/s);
* the height at which the scale lengths and intensities are evaluated: the true 1 m, or a
  20 ft floor (default MIL-F-8785C's 10 ft);
* where the gusts act: without the vertical gust (through the rotor disc), or without the
  horizontal ones;
* the drivetrain: ideal, or the DC motor with tau_Omega 0.05 / 0.2 s (default 0.1 s);
* the 40 ms delay on the rotor-speed and tail channels, or none;
* the yaw inertia Izz x0.5 and x2.

Each variant runs seeds 0-9 with vision feedback and with truth feedback (horizontal_source =
truth); the model as it ships with the default gains of the scenario ("baseline, shipped gains")
is flown once as the link to the paper table (docs/results/paper_table.md). Reported per
variant and feedback: the height range over the whole run and after the snapshot, the heading
range, the hold error (largest distance from the snapshot point) and the snapshot estimate's
rms error, each as median and worst.

Writes the table (Parquet), the figure and the results page; resumable (the runs are kept
under --work and skipped when run again).

    python3 scripts/paper_gusts.py                      # seeds 0-9, 2 local workers
    python3 scripts/paper_gusts.py --scheduler tcp://host:8786
    python3 scripts/paper_gusts.py --figures-only       # redraw from the table
"""
from __future__ import annotations

import argparse
import math
import pathlib
import sys
from typing import Any

from results_header import REPO, command_line, git_output, page_header, write_page

import snaphover as sh
from snaphover.gust_study import (
    COMBINED,
    FEEDBACK,
    METRICS,
    PAPER_CONDITIONS,
    RETUNED,
    SINGLE,
    TABLE_FILE,
    figure,
    retuned_gains,
    summarise,
)

CONDITIONS_FILE = REPO / "python" / "snaphover" / "data" / "paper_conditions.json"


def write_conditions(path: pathlib.Path) -> None:
    """The ``conditions="paper"`` preset: the variant's settings and its retuned gains."""
    import json

    settings = next(v for _, name, v in COMBINED if name == PAPER_CONDITIONS)
    data = {"about": f"scripts/paper_gusts.py: the variant '{PAPER_CONDITIONS}', with its height and yaw loops "
                     "retuned by ITAE (disturbance rejection) on its own linearisation",
            "settings": {**settings, **retuned_gains(settings)}}
    path.write_text(json.dumps(data, indent=2) + "\n")


def slug(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name).strip("_").lower()


def run(args) -> "Any":
    import pandas as pd

    variants = SINGLE + (COMBINED if not args.single_only else [])
    common = {"render.backend": args.backend, **({} if args.duration is None else {"duration": args.duration})}
    jobs = [("baseline", "baseline, shipped gains", {}, {})]
    for factor, name, settings in variants:
        jobs.append((factor, name, settings, retuned_gains(settings)))
    if args.scheduler:
        from distributed import Client

        executor = Client(args.scheduler)
    else:
        executor = sh.sweeps.local_pool(args.workers)
    tables = []
    try:
        for factor, name, settings, gains in jobs:
            grid = [dict(feedback) for feedback in FEEDBACK.values()]
            table = sh.sweep("snapshot-2d", seeds=args.seeds, grid=grid, settings={**common, **settings, **gains},
                             executor=executor, out=pathlib.Path(args.work) / slug(name), save_telemetry=False,
                             progress=not args.quiet)
            table.insert(0, "variant", name)
            table.insert(0, "factor", factor)
            table["feedback"] = table["horizontal_source"]
            for key, value in gains.items():
                table[key] = value
            tables.append(table)
            print(f"{name}: {int(table['completed'].sum())}/{len(table)} completed", file=sys.stderr)
    finally:
        if not args.scheduler:
            executor.shutdown()
        else:
            executor.close()
    keep = ["factor", "variant", "feedback", "seed", "status", "completed", *METRICS,
            *[f"controller.{loop}.{g}" for loop in RETUNED for g in ("kp", "ki", "kd")]]
    merged = pd.concat(tables, ignore_index=True)
    return merged[[c for c in keep if c in merged.columns]]


def page(summary, command: str, notes, figure_name: str, answer: str) -> str:
    lines = [page_header("The paper's gust swings: which unstated assumption gives them", command, notes),
             "The 2D snapshot run in W20 = 5 m/s Dryden gusts, each variant flown with its height and yaw "
             "loops retuned by the ITAE tuner (disturbance rejection) on its own linearisation (the other "
             "loops: the scenario's; \"baseline, shipped gains\": the scenario as it ships). "
             "Median and worst over the seeds; cm and deg. The paper: height range ~10 cm over the run, "
             "~2 cm after the snapshot, heading < 4 deg.", "",
             f"![swings against each assumption]({figure_name})", "",
             "| factor | variant | feedback | height range | after snapshot | heading range | hold error | "
             "snapshot rms error | completed |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|"]

    def cell(row, metric, scale):
        med, worst = row[f"{metric}.median"], row[f"{metric}.worst"]
        if not (math.isfinite(med) and math.isfinite(worst)):
            return "n/a"
        return f"{med * scale:.1f} / {worst * scale:.1f}"

    for _, row in summary.iterrows():
        lines.append(f"| {row['factor']} | {row['variant']} | {row['feedback']} | {cell(row, 'height_range', 100)} | "
                     f"{cell(row, 'height_range_after_snapshot', 100)} | {cell(row, 'heading_range_deg', 1)} | "
                     f"{cell(row, 'max_distance_from_snapshot', 100)} | "
                     f"{cell(row, 'snapshot_position_rms_error', 100)} | {row['completed']}/{row['runs']} |")
    lines += ["", "Each cell: median / worst. The hold error is the largest distance from the snapshot point "
              "after it is taken; the snapshot rms error is that of the vision estimate. Both are n/a with "
              "truth feedback, which holds its start point from t = 0 and has no vision estimate; every cell "
              "is n/a where a run stopped (its numbers cover part of a run, and a missing sample is not a "
              "smaller number).", "", "## The answer", "", answer, ""]
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", default="0:10", help="seeds, 'A:B' or a comma list (default 0:10)")
    p.add_argument("--workers", type=int, default=2, help="local worker processes (default 2)")
    p.add_argument("--scheduler", default=None, help="a Dask scheduler address, e.g. tcp://host:8786")
    p.add_argument("--work", default=str(REPO / "out" / "paper_gusts"), help="the runs' rows, for resuming")
    p.add_argument("--table", default=str(REPO / "python" / "snaphover" / "data" / TABLE_FILE),
                   help="the table of every run (default: the package's data, read by snaphover.gust_study)")
    p.add_argument("--figure", default=str(REPO / "docs" / "results" / "paper_gusts.png"))
    p.add_argument("--page", default=str(REPO / "docs" / "results" / "paper_gusts.md"))
    p.add_argument("--answer", default=str(REPO / "docs" / "results" / "paper_gusts_answer.md"),
                   help="the answer's paragraph, kept apart so that a re-run keeps it")
    p.add_argument("--conditions", default=str(CONDITIONS_FILE),
                   help="where the conditions='paper' preset is written (after a full study)")
    p.add_argument("--backend", default="cpu", help="render backend of every run (default cpu)")
    p.add_argument("--duration", type=float, default=None, help="override every run's duration (smoke tests)")
    p.add_argument("--single-only", action="store_true", help="the single factors only")
    p.add_argument("--figures-only", action="store_true", help="redraw the figure and page from --table")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    args = p.parse_args(argv)

    import pandas as pd

    table_path = pathlib.Path(args.table)
    if args.figures_only:
        table = pd.read_parquet(table_path)
    else:
        table = run(args)
        table_path.parent.mkdir(parents=True, exist_ok=True)
        table.to_parquet(table_path, index=False)
        if not args.single_only and args.duration is None:
            write_conditions(pathlib.Path(args.conditions))
    summary = summarise(table)
    import matplotlib

    matplotlib.use("Agg")
    figure_path = pathlib.Path(args.figure)
    figure_path.parent.mkdir(parents=True, exist_ok=True)
    figure(summary, str(figure_path))
    answer_path = pathlib.Path(args.answer)
    answer = answer_path.read_text().strip() if answer_path.exists() else "(not written yet)"
    page_path = pathlib.Path(args.page)
    notes = []
    if args.figures_only:  # the runs were made earlier: say which, and when the table last changed
        seeds = sorted(int(s) for s in table["seed"].unique())
        made = git_output("log", "-1", "--format=commit %h, %as", "--", str(table_path)) or "not committed"
        notes.append(f"From the stored table ({len(table)} runs, seeds {seeds[0]}-{seeds[-1]}; last changed at "
                     f"{made}), made by `python3 scripts/paper_gusts.py --seeds {seeds[0]}:{seeds[-1] + 1}`.")
    write_page(page_path, page(summary, command_line(argv, __file__), notes, figure_path.name, answer))
    print(summary.to_string(), file=sys.stderr)
    print(f"wrote {'' if args.figures_only else f'{table_path}, '}{figure_path}, {page_path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
