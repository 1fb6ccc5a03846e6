#!/usr/bin/env python3
"""The robustness picture: the 2D and 3D snapshot scenarios over seeds.

Four sweeps, run in this order (each resumable, so an interrupted run picks up where it
stopped when started again with the same ``--work``):

1. ``2d-wind``: ``snapshot-2d`` at W20 = 0, 2.5, 5, 7.5 m/s (our configuration: accurate I2A,
   derotation on), seeds 0..N-1;
2. ``2d-modes``: ``snapshot-2d`` at W20 = 2.5 m/s with the paper's single-step I2A
   (``i2a_mode = "paper"``), without derotation (``derotate = False``), and with both (the
   paper's own configuration); our configuration at 2.5 m/s is in part 1;
3. ``3d-wind``: part 1 for ``snapshot-3d``;
4. ``3d-modes``: part 2 for ``snapshot-3d``.

Each run's row and telemetry go to ``--work`` (default ``out/robustness``, not in the repo);
the table of every run (the settings, seed, the hold and estimate metrics, status) is written
to ``python/snaphover/data/robustness.parquet`` (small; package data, so that
``notebooks/09_robustness.ipynb`` finds it wherever it runs, through
``snaphover.sweeps.robustness_table()``; the notebook re-runs a few of its rows to check they
reproduce bit for bit) and the figures to ``docs/images/robustness_*.png`` (the results page, docs/results/robustness.md).

Usage::

    python3 scripts/robustness_sweep.py                          # 50 seeds, one worker
    python3 scripts/robustness_sweep.py --seeds 0:100 --workers 2
    python3 scripts/robustness_sweep.py --scheduler tcp://host:8786
    python3 scripts/robustness_sweep.py --parts 2d-wind --seeds 0:2 --table /tmp/t.parquet \\
        --figures /tmp/fig                                       # a smoke test
    python3 scripts/robustness_sweep.py --figures-only           # redraw from the table
    python3 scripts/robustness_sweep.py --markdown docs/results/robustness.md   # the results page, from the table

``--markdown PATH`` writes the results page from ``--table`` and stops: no runs, the figures
untouched (the tables are :func:`snaphover.sweeps.robustness_levels` and
:func:`snaphover.sweeps.robustness_modes`, which the notebook shows too).
"""
from __future__ import annotations

import argparse
import pathlib
import sys

from results_header import REPO, git_output, markdown_table, page_header, text_table, write_page

from snaphover import acceptance
from snaphover.sweeps import ROBUSTNESS_CONFIGURATIONS, ROBUSTNESS_MODES_W20

#: W20 (m/s) of the wind sweeps; the mode comparisons at MODES_W20.
WIND_LEVELS = (0.0, 2.5, 5.0, 7.5)
MODES_W20 = ROBUSTNESS_MODES_W20
#: Our configuration (the scenarios' default) and the paper's options.
OURS = {"i2a_mode": "accurate", "derotate": True}
MODE_ROWS = (
    {"i2a_mode": "paper", "derotate": True},
    {"i2a_mode": "accurate", "derotate": False},
    {"i2a_mode": "paper", "derotate": False},
)
SCENARIO_OF = {"2d": "snapshot-2d", "3d": "snapshot-3d"}
PARTS = ("2d-wind", "2d-modes", "3d-wind", "3d-modes")
#: The columns kept in the repo's table (the full rows stay in --work).
KEPT_METRICS = (
    "max_distance_from_snapshot", "final_distance_from_snapshot", "snapshot_position_rms_error",
    "snapshot_position_max_error", "snapshot_position_finite_fraction", "snapshot_lost_frames",
    "height_range", "height_range_after_snapshot", "heading_range_deg", "speed_at_1s",
    "height_estimate_rms_error", "vertical_velocity_estimate_rms_error", "height_estimate_finite_fraction",
    "summary.duration",
)


def part_grid(part: str):
    """(scenario name, explicit grid rows) of one part."""
    dim, kind = part.split("-")
    if kind == "wind":
        rows = [{"wind.w20": w, **OURS} for w in WIND_LEVELS]
    else:
        rows = [{"wind.w20": MODES_W20, **r} for r in MODE_ROWS]
    return SCENARIO_OF[dim], rows


def small_table(tables):
    """The repo's table: the kept columns of every part's rows, with the part's name."""
    import pandas as pd

    frames = []
    for part, table in tables.items():
        t = table.copy()
        t.insert(0, "part", part)
        keep = ["part", "scenario", "wind.w20", "i2a_mode", "derotate", "render.backend", "seed",
                *[m for m in KEPT_METRICS if m in t], "status", "completed", "error", "wall_time", "key"]
        frames.append(t[keep])
    return pd.concat(frames, ignore_index=True)


#: The acceptance bounds in gusts (for every seed 0-9 at W20 = 5 m/s; docs/model.md § Acceptance
#: bounds, snaphover.acceptance), drawn on the figures.
ACCEPTANCE_BOUNDS = {
    ("snapshot-2d", "max_distance_from_snapshot"): acceptance.HOLD,
    ("snapshot-2d", "snapshot_position_rms_error"): acceptance.SNAPSHOT_RMS_2D,
    ("snapshot-3d", "height_estimate_rms_error"): acceptance.HEIGHT_RMS_3D,
}
#: What each figure row shows, per scenario: the hold and the estimate error.
FIGURE_METRICS = {
    "snapshot-2d": ("max_distance_from_snapshot", "snapshot_position_rms_error", "height_range_after_snapshot"),
    "snapshot-3d": ("max_distance_from_snapshot", "height_estimate_rms_error", "snapshot_position_rms_error"),
}


def config_label(i2a_mode: str, derotate: bool) -> str:
    """A short name of a vision configuration."""
    return {("accurate", True): "ours\n(accurate I2A,\nderotation)",
            ("paper", True): "paper I2A,\nderotation",
            ("accurate", False): "accurate I2A,\nno derotation",
            ("paper", False): "paper's own\n(paper I2A,\nno derotation)"}[(i2a_mode, bool(derotate))]


def mode_rows(table, scenario: str):
    """The rows at MODES_W20 of one scenario, ours (from its wind part) and the paper's options,
    with a ``configuration`` column (the figures' labels), on the seeds every configuration has."""
    import pandas as pd

    from snaphover import sweeps

    t = sweeps.robustness_mode_runs(table, scenario)
    t["configuration"] = pd.Categorical([config_label(m, d) for m, d in zip(t["i2a_mode"], t["derotate"])],
                                        categories=[config_label(m, d) for m, d in ROBUSTNESS_CONFIGURATIONS])
    return t


def _bound(ax, scenario: str, metric: str) -> None:
    bound = ACCEPTANCE_BOUNDS.get((scenario, metric))
    if bound is not None:
        ax.axhline(bound, color="C3", ls="--", lw=0.9, label=f"acceptance bound ({bound * 100:g} cm)")
        ax.legend(loc="upper left", fontsize="small")


def robustness_figures(table, directory: pathlib.Path):
    """``robustness_wind.png`` (hold, estimate error and completion against W20, 2D and 3D) and
    ``robustness_modes.png`` (the paper's I2A and derotation options at MODES_W20)."""
    from matplotlib.figure import Figure

    from snaphover import plotting

    directory.mkdir(parents=True, exist_ok=True)
    written = []
    wind = table[table["part"].str.endswith("-wind")]
    scenarios = [s for s in ("snapshot-2d", "snapshot-3d") if (wind["scenario"] == s).any()]
    if scenarios:
        fig = Figure(figsize=(6.0 * len(scenarios), 12.5), layout="constrained")
        axes = fig.subplots(4, len(scenarios), squeeze=False)
        for col, scenario in enumerate(scenarios):
            t = wind[wind["scenario"] == scenario]
            seeds = t["seed"].nunique()
            for row, metric in enumerate(FIGURE_METRICS[scenario]):
                ax = axes[row, col]
                plotting.sweep_distribution(t, metric, ["wind.w20"], ax=ax,
                                            title=f"{scenario}, {seeds} seeds" if row == 0 else None)
                if row < 2:
                    ax.set_yscale("log")   # calm air's millimetres beside 7.5 m/s's decimetres
                _bound(ax, scenario, metric)
            plotting.sweep_completion(t, ["wind.w20"], ax=axes[3, col], title="runs that completed (status ok)")
        path = directory / "robustness_wind.png"
        fig.savefig(path, dpi=100)
        written.append(path)
    modes = [s for s in ("snapshot-2d", "snapshot-3d") if (table["part"] == f"{s[-2:]}-modes").any()]
    if modes:
        fig = Figure(figsize=(7.0 * len(modes), 12.5), layout="constrained")
        axes = fig.subplots(4, len(modes), squeeze=False)
        for col, scenario in enumerate(modes):
            t = mode_rows(table, scenario)
            seeds = t["seed"].nunique()
            # (the error metrics are missing for a run with any lost frame: the finite fraction
            # says how much of the snapshot estimate exists)
            for row, metric in enumerate((*FIGURE_METRICS[scenario][:2], "snapshot_position_finite_fraction")):
                ax = axes[row, col]
                plotting.sweep_distribution(t, metric, ["configuration"], ax=ax,
                                            title=f"{scenario}, W20 = {MODES_W20} m/s, {seeds} seeds" if row == 0 else None)
                if row < 2:
                    ax.set_yscale("log")
                _bound(ax, scenario, metric)
                ax.set_xlabel("")
            plotting.sweep_completion(t, ["configuration"], ax=axes[3, col], title="runs that completed (status ok)")
            axes[3, col].set_xlabel("")
        path = directory / "robustness_modes.png"
        fig.savefig(path, dpi=100)
        written.append(path)
    return written


def _cm(value: float, digits: int = 1) -> str:
    import math

    return "missing" if not math.isfinite(value) else f"{value:.{digits}f}"


def summary_tables(table):
    """The page's two tables, (columns, rows, align) each: per scenario and W20 (the wind parts),
    and per scenario and vision configuration at MODES_W20 (the mode parts)."""
    from snaphover import sweeps

    levels = sweeps.robustness_levels(table)
    wind = (["scenario", "W20 (m/s)", "completed", "hold median (cm)", "hold p90 (cm)", "hold worst (cm)",
             "within 8 cm", "estimate median (cm)", "estimate worst (cm)", "estimate missing",
             "estimate within bound", "snapshot lost (runs)"],
            [[r["scenario"], f"{r['W20 (m/s)']:g}", f"{r['completed']}/{r['runs']}", _cm(r["hold median (cm)"]),
              _cm(r["hold p90 (cm)"]), _cm(r["hold worst (cm)"]), f"{100 * r['within 8 cm']:.0f} %",
              _cm(r["estimate median (cm)"], 2), _cm(r["estimate worst (cm)"], 2), r["estimate missing"],
              f"{100 * r['estimate within bound']:.0f} %", r["snapshot lost (runs)"]] for _, r in levels.iterrows()],
            "lr" + "r" * 10)
    modes = sweeps.robustness_modes(table).reset_index()
    # beside the function's columns: the hold's 90th percentile and the share of frames after the
    # snapshot that have a snapshot estimate (median over the runs)
    extra = {}
    for scenario in modes["scenario"].unique():
        for config, rows in sweeps.robustness_mode_runs(table, scenario).groupby("configuration", observed=True):
            extra[(scenario, config)] = (100 * rows["max_distance_from_snapshot"].quantile(0.9),
                                         100 * rows["snapshot_position_finite_fraction"].median())
    mode = (["scenario", "configuration", "completed", "hold median (cm)", "hold p90 (cm)", "hold worst (cm)",
             "snapshot estimate exists (frames, median)", "estimate median (cm)", "estimate missing (runs)",
             "snapshot lost (runs)"],
            [[r["scenario"], r["configuration"], f"{r['completed']}/{r['runs']}", _cm(r["hold_median_cm"]),
              _cm(extra[(r["scenario"], r["configuration"])][0]), _cm(r["hold_worst_cm"]),
              f"{extra[(r['scenario'], r['configuration'])][1]:.0f} %", _cm(r["estimate_median_cm"], 2),
              r["estimate_missing"], r["snapshot_lost_runs"]] for _, r in modes.iterrows()],
            "ll" + "r" * 8)
    return wind, mode


def robustness_text(table) -> str:
    """The summary tables as aligned text (what a sweep prints at its end)."""
    return "\n\n".join(text_table(*t) for t in summary_tables(table))


def robustness_page(table, table_path: pathlib.Path, command: str) -> str:
    """The results page (docs/results/robustness.md): the tables of the stored sweep and its figures."""
    from snaphover import acceptance

    (wind_cols, wind_rows, wind_align), (mode_cols, mode_rows_, mode_align) = summary_tables(table)
    hold, bound_2d, bound_3d = (100 * acceptance.HOLD, 100 * acceptance.SNAPSHOT_RMS_2D,
                                100 * acceptance.HEIGHT_RMS_3D)
    try:
        shown = table_path.resolve().relative_to(REPO)
    except ValueError:
        shown = table_path
    made = git_output("log", "-1", "--format=commit %h, %as", "--", str(table_path)) or "not committed"
    seeds = {part: rows["seed"].nunique() for part, rows in table.groupby("part")}
    runs = len(table)
    backends = ", ".join(sorted(table["render.backend"].astype(str).unique()))
    notes = [f"From the stored table `{shown}` ({runs} runs of 10 s; last changed at {made}; "
             + ", ".join(f"{part}: {n} seeds" for part, n in seeds.items())
             + f"; rendered with the {backends} backend), written by `python3 scripts/robustness_sweep.py "
             "--workers 2` in two calls, `--parts 2d-wind,2d-modes,3d-wind` then `--parts 3d-modes "
             "--mode-seeds 0:30` (resumable). The figures are the script's, drawn from the same table."]
    lines = [page_header("Robustness over seeds, gust strength and vision options", command, notes),
             "The 2D (`snapshot-2d`) and 3D (`snapshot-3d`) snapshot scenarios at several Dryden gust strengths "
             "W20 in their own configuration (accurate I2A, derotation), and at W20 = "
             f"{MODES_W20:g} m/s with the paper's single-step I2A and without derotation, each alone and both "
             "together. A run that stopped (status not ok) counts as outside every bound; an estimate error is "
             "missing for a run with any frame without the estimate. Notebook 09 plots the same table, checks "
             "what its text says and re-runs stored rows bit for bit.", "",
             "## Against gust strength", "",
             "The hold: the largest distance from the snapshot point after the snapshot (truth). The estimate "
             f"error, rms over the frames after the snapshot: 2D the snapshot position (bound {bound_2d:g} cm), "
             f"3D the height (bound {bound_3d:g} cm). `within {hold:g} cm`, `estimate within bound`: the share of "
             "all runs that completed within the bound (the acceptance bounds, stated for seeds 0-9 at W20 = "
             "5 m/s). Median, 90th percentile and worst over the runs that have the value.", "",
             markdown_table(wind_cols, wind_rows, wind_align), "",
             "![Hold, estimate error and completed runs against W20, 2D and 3D](../images/robustness_wind.png)", "",
             f"## The paper's vision options at W20 = {MODES_W20:g} m/s", "",
             "Each option switched back alone, and both, on the seeds every configuration has; the rest of the "
             "configuration (the similarity registration, its lock check, the IMU-aided flow) stays.", "",
             markdown_table(mode_cols, mode_rows_, mode_align), "",
             "![The paper's I2A and derotation options](../images/robustness_modes.png)", ""]
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", default="0:50", help="seeds, 'A:B' or a comma list (default 0:50)")
    p.add_argument("--mode-seeds", default=None, help="seeds of the mode comparisons (default: --seeds)")
    p.add_argument("--parts", default=",".join(PARTS), help=f"comma list of {', '.join(PARTS)}")
    p.add_argument("--workers", type=int, default=1, help="local worker processes (default 1)")
    p.add_argument("--scheduler", default=None, help="a Dask scheduler address, e.g. tcp://host:8786")
    p.add_argument("--work", default=str(REPO / "out" / "robustness"), help="rows and telemetry of every run")
    p.add_argument("--no-telemetry", action="store_true", help="keep only the rows in --work")
    p.add_argument("--table", default=str(REPO / "python" / "snaphover" / "data" / "robustness.parquet"),
                   help="the table of every run (default: the package's data/robustness.parquet)")
    p.add_argument("--figures", default=str(REPO / "docs" / "images"))
    p.add_argument("--duration", type=float, default=None, help="override every run's duration (smoke tests only)")
    p.add_argument("--backend", default="cpu",
                   help="render backend of every run, recorded in the table (default cpu: what auto picks "
                        "without a GPU; determinism holds per backend)")
    p.add_argument("--figures-only", action="store_true", help="redraw the figures from --table")
    p.add_argument("--markdown", type=pathlib.Path, default=None, metavar="PATH",
                   help="write the results page from --table and stop (no runs, no figures)")
    args = p.parse_args(argv)

    import pandas as pd

    from snaphover import sweeps

    table_path = pathlib.Path(args.table)
    if args.markdown is not None:
        from results_header import command_line

        write_page(args.markdown, robustness_page(pd.read_parquet(table_path), table_path,
                                                  command_line(argv, __file__)))
        print(f"wrote {args.markdown}", file=sys.stderr)
        return 0
    if not args.figures_only:
        parts = [s.strip() for s in args.parts.split(",") if s.strip()]
        unknown = sorted(set(parts) - set(PARTS))
        if unknown:
            p.error(f"unknown parts {unknown}; choose from {PARTS}")
        client = None
        if args.scheduler:
            from distributed import Client

            client = Client(args.scheduler)
        tables = {}
        for part in parts:
            name, rows = part_grid(part)
            seeds = args.mode_seeds if (args.mode_seeds and part.endswith("-modes")) else args.seeds
            tables[part] = sweeps.sweep(name, seeds=seeds, grid=rows, executor=client, workers=args.workers,
                                        settings={"render.backend": args.backend,
                                                  **({} if args.duration is None else {"duration": args.duration})},
                                        out=pathlib.Path(args.work) / part, save_telemetry=not args.no_telemetry)
            print(f"{part}: {len(tables[part])} runs, {int(tables[part]['completed'].sum())} completed "
                  f"({tables[part].attrs['executed']} run now, {tables[part].attrs['skipped']} already done)",
                  file=sys.stderr)
            table_path.parent.mkdir(parents=True, exist_ok=True)
            merged = small_table(tables)
            if table_path.exists():   # the parts not run now stay as they were
                old = pd.read_parquet(table_path)
                merged = pd.concat([old[~old["part"].isin(list(tables))], merged], ignore_index=True)
            merged.to_parquet(table_path, index=False)   # after every part: usable early
        if client is not None:
            client.close()
    table = pd.read_parquet(table_path)
    for path in robustness_figures(table, pathlib.Path(args.figures)):
        print(f"wrote {path}", file=sys.stderr)
    print(robustness_text(table))
    return 0


if __name__ == "__main__":
    sys.exit(main())
