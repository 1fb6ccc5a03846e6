"""The study of the paper's gust swings: which of its unstated assumptions gives them.

The 2D snapshot run in W20 = 5 m/s gusts swings the height and heading more here than in the
paper. :data:`~snaphover.gust_study.SINGLE` and :data:`~snaphover.gust_study.COMBINED` are the
candidate assumptions, each as settings of the scenario;
:func:`~snaphover.gust_study.retuned_gains` retunes a variant's height and yaw loops for its own
vehicle; :func:`~snaphover.gust_study.study_table` is the study's table (package data, written by
``scripts/paper_gusts.py``), :func:`~snaphover.gust_study.summarise` its medians and worsts,
:func:`~snaphover.gust_study.figure` its figure. The variant
:data:`~snaphover.gust_study.PAPER_CONDITIONS` is what ``conditions="paper"`` applies
(:data:`snaphover.settings.CONDITIONS`; :ref:`model-scenarios`).
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Tuple

import numpy as np

from . import _core

if TYPE_CHECKING:  # pandas (the sweep extra's) and matplotlib are imported where used
    import matplotlib.figure
    import pandas as pd

__all__ = ["PAPER", "SINGLE", "COMBINED", "PAPER_CONDITIONS", "FEEDBACK", "METRICS", "RETUNED", "variants",
           "retuned_gains", "study_table", "summarise", "figure"]

IZZ = _core.HelicopterParams().izz  # the default vehicle's yaw inertia, kg m^2
#: The study's table in the package's data folder (written by ``scripts/paper_gusts.py``).
TABLE_FILE = "paper_gusts.parquet"

#: The paper's gust numbers for the 2D run (Fig 8 and its text): height range over the run,
#: after the snapshot, and the heading range.
PAPER = {"height_range": 0.10, "height_range_after_snapshot": 0.02, "heading_range_deg": 4.0}

#: (factor, variant, settings): the single factors, one at a time. The first, ``"baseline"``, is
#: the model as it ships (retuned like every variant; ``scripts/paper_gusts.py`` also flies it with
#: the scenario's own gains, as ``"baseline, shipped gains"``).
SINGLE: List[Tuple[str, str, Dict[str, Any]]] = [
    ("baseline", "baseline", {}),
    ("convection", "V = airspeed (floor 0.5)", {"wind.convection": "airspeed"}),
    ("convection", "V = 0.5 m/s", {"wind.airspeed": 0.5}),
    ("convection", "V = 1 m/s", {"wind.airspeed": 1.0}),
    ("convection", "V = 2 m/s", {"wind.airspeed": 2.0}),
    ("scale height", "h = 1 m (true)", {"wind.min_model_height": 0.0}),
    ("scale height", "h floor 20 ft", {"wind.min_model_height": 6.096}),
    ("gusts act", "no vertical gust", {"wind.vertical_gusts": False}),
    ("gusts act", "no horizontal gust", {"wind.horizontal_gusts": False}),
    ("drivetrain", "ideal drivetrain", {"helicopter.drivetrain": "ideal"}),
    ("drivetrain", "DC motor 0.05 s", {"helicopter.rotor_speed_tau": 0.05}),
    ("drivetrain", "DC motor 0.2 s", {"helicopter.rotor_speed_tau": 0.2}),
    ("delay", "no rotor/tail delay", {"helicopter.delay_rotor_and_tail": False}),
    ("yaw inertia", "Izz x0.5", {"helicopter.izz": 0.5 * IZZ}),
    ("yaw inertia", "Izz x2", {"helicopter.izz": 2.0 * IZZ}),
]

#: The combinations the single factors point to (see the results page for why these).
COMBINED: List[Tuple[str, str, Dict[str, Any]]] = [
    ("combined", "V = airspeed + no rotor/tail delay",
     {"wind.convection": "airspeed", "helicopter.delay_rotor_and_tail": False}),
    ("combined", "V = airspeed + no vertical gust",
     {"wind.convection": "airspeed", "wind.vertical_gusts": False}),
    ("combined", "no vertical gust + no rotor/tail delay",
     {"wind.vertical_gusts": False, "helicopter.delay_rotor_and_tail": False}),
    ("combined", "V = airspeed + no vertical gust + no rotor/tail delay",
     {"wind.convection": "airspeed", "wind.vertical_gusts": False, "helicopter.delay_rotor_and_tail": False}),
]

#: The variant shipped as ``conditions="paper"`` (data/paper_conditions.json).
PAPER_CONDITIONS = "V = airspeed + no vertical gust + no rotor/tail delay"

#: The two feedbacks each variant is flown with: name -> its settings.
FEEDBACK = {"vision": {"horizontal_source": "vision"}, "truth": {"horizontal_source": "truth"}}
#: The summary metrics the study reports (m, m, deg, m, m).
METRICS = ("height_range", "height_range_after_snapshot", "heading_range_deg", "max_distance_from_snapshot",
           "snapshot_position_rms_error")
#: The loops retuned for each variant's own vehicle.
RETUNED = ("height", "yaw")
#: The retuning minimises the ITAE of the response to a disturbance step (tuning's
#: objective="disturbance"): the study measures gust rejection. The height kp cap of the
#: tuner's defaults (150 (rad/s)/m) is lifted: it encodes a heading trade-off chosen for the
#: shipped gains, which the study reports rather than imposes (the tuned kp is ~310).
TUNING_BOUNDS = {"height": {"inner_kp": (0.1, 1000.0)}}
#: Not reported with truth feedback: it holds its start point, not the snapshot point, and has
#: no vision estimate.
VISION_ONLY = ("max_distance_from_snapshot", "snapshot_position_rms_error")


def retuned_gains(settings: Dict[str, Any]) -> Dict[str, float]:
    """The height and yaw PIDs tuned by ITAE (disturbance rejection) on a variant's own vehicle.

    Parameters
    ----------
    settings : dict
        The variant's settings (:func:`~snaphover.gust_study.variants`).

    Returns
    -------
    dict
        ``{"controller.<loop>.<gain>": value}`` for kp, ki, kd of the loops of
        :data:`~snaphover.gust_study.RETUNED`.
    """
    from . import scenarios, tuning

    vehicle = scenarios.get("snapshot-2d", overrides=settings).config.helicopter
    out: Dict[str, float] = {}
    for loop in RETUNED:
        result = tuning.tune_itae(loop, params=vehicle, progress=False, objective="disturbance",
                                  bounds=TUNING_BOUNDS.get(loop))
        gains = result.gains[loop]
        out.update({f"controller.{loop}.kp": gains.kp, f"controller.{loop}.ki": gains.ki,
                    f"controller.{loop}.kd": gains.kd})
    return out



def variants() -> Dict[str, Dict[str, Any]]:
    """Every variant of the study by name.

    Returns
    -------
    dict
        ``{variant: settings}``, the settings before the retuned gains.
    """
    return {name: dict(settings) for _, name, settings in SINGLE + COMBINED}


def study_table() -> pd.DataFrame:
    """The study's table, one row per run (package data written by ``scripts/paper_gusts.py``).

    Needs pandas (and pyarrow).

    Returns
    -------
    pandas.DataFrame
        factor, variant, feedback, seed, status, the metrics of
        :data:`~snaphover.gust_study.METRICS` and the retuned gains.
    """
    import io
    from importlib import resources

    import pandas as pd

    data = resources.files("snaphover").joinpath("data", TABLE_FILE).read_bytes()
    return pd.read_parquet(io.BytesIO(data))


def summarise(table: pd.DataFrame) -> pd.DataFrame:
    """Median and worst of every metric per variant and feedback.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`~snaphover.gust_study.study_table` or a table like it.

    Returns
    -------
    pandas.DataFrame
        One row per (variant, feedback): factor, variant, feedback, runs, completed and
        ``<metric>.median``, ``<metric>.worst``; NaN where any run is missing the metric or
        did not complete (a missing sample is not a smaller number).
    """
    import pandas as pd

    rows = []
    for (variant, feedback), group in table.groupby(["variant", "feedback"], sort=False):
        row: Dict[str, Any] = {"factor": group["factor"].iloc[0], "variant": variant, "feedback": feedback,
                               "runs": len(group), "completed": int(group["completed"].sum())}
        for m in METRICS:
            if row["completed"] < row["runs"] or (feedback == "truth" and m in VISION_ONLY):
                # A variant whose runs stopped has no swing to report (its stopped runs' numbers
                # are over part of the run); truth feedback has no snapshot hold or estimate.
                row[f"{m}.median"] = row[f"{m}.worst"] = math.nan
                continue
            values = group[m].to_numpy(dtype=float)
            finite = np.isfinite(values).all() and len(values) > 0
            row[f"{m}.median"] = float(np.median(values)) if finite else math.nan
            row[f"{m}.worst"] = float(np.max(values)) if finite else math.nan
        rows.append(row)
    return pd.DataFrame(rows)


def figure(summary: pd.DataFrame, path: Optional[str] = None) -> matplotlib.figure.Figure:
    """Swing against each variant: the height range over the run, after the snapshot, and the
    heading range; median (marker) and worst (bar end) per feedback, the paper's numbers dashed.

    Parameters
    ----------
    summary : pandas.DataFrame
        :func:`~snaphover.gust_study.summarise`'s table.
    path : str, optional
        Where to save it.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    panels = [("height_range", "height range, whole run (cm)", 100.0),
              ("height_range_after_snapshot", "height range after the snapshot (cm)", 100.0),
              ("heading_range_deg", "heading range (deg)", 1.0)]
    names = list(dict.fromkeys(summary["variant"]))
    y = np.arange(len(names))
    fig, axes = plt.subplots(1, 3, figsize=(15, 0.38 * len(names) + 1.6), sharey=True)
    for ax, (metric, label, scale) in zip(axes, panels):
        for feedback, colour, offset in (("vision", "C0", -0.15), ("truth", "C1", 0.15)):
            s = summary[summary["feedback"] == feedback].set_index("variant").reindex(names)
            ax.errorbar(s[f"{metric}.median"] * scale, y + offset,
                        xerr=[np.zeros(len(names)), (s[f"{metric}.worst"] - s[f"{metric}.median"]) * scale],
                        fmt="o", color=colour, capsize=2, label=f"{feedback} feedback: median, bar to worst")
        ax.axvline(PAPER[metric] * scale, color="k", ls="--", label="the paper")
        stopped = summary[summary["feedback"] == "vision"].set_index("variant").reindex(names)
        for k, name in enumerate(names):
            if stopped.loc[name, "completed"] < stopped.loc[name, "runs"]:
                ax.text(0.5, k, f"runs stopped ({stopped.loc[name, 'completed']}/{stopped.loc[name, 'runs']} "
                        "completed)", va="center", fontsize=7, color="C3")
        ax.set_xlabel(label)
        ax.set_xlim(left=0)
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(y, names)
    axes[0].invert_yaxis()
    axes[0].legend(loc="lower right", fontsize=7)
    fig.suptitle("2D snapshot run in W20 = 5 m/s gusts, seeds 0-9: swings under each assumption "
                 "(height and yaw loops retuned per variant)")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig
