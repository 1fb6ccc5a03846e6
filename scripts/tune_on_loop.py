#!/usr/bin/env python3
"""Tune the 2D snapshot hold's position gains on the vision-in-the-loop simulation.

The scenarios' horizontal position PIDs (x and y: kp, ki, kd, one value shared by both axes)
come from the linear model (``scripts/tune_gains.py``: ITAE on the linearisation, then
``scripts/tune_scenario_gains.py``'s integral gain and tilt limit). Here they are tuned by
:func:`snaphover.tuning.tune_scenario` on the full ``snapshot-2d`` scenario (camera, I2A,
IMU-aided flow, nonlinear helicopter, W20 = 5 m/s gusts, vibration), minimising the mean over
the tuning seeds of ``max_distance_from_snapshot`` (the hold the acceptance bounds limit to
8 cm, docs/model.md § Acceptance bounds), with Nelder-Mead from the linear-model gains; each
candidate flies the same seeds (common random numbers). The start and the best candidate are then flown on held-out seeds, which the
search never saw: that comparison is the result.

Deterministic: the same seeds and budget give the same search and result on any executor.

Usage::

    python3 scripts/tune_on_loop.py                     # seeds 0-7, held out 100-115, 24 evaluations
    python3 scripts/tune_on_loop.py --workers 2 --json out/tune_on_loop.json
    python3 scripts/tune_on_loop.py --scheduler tcp://host:8786 --max-evaluations 60
"""
from __future__ import annotations

import argparse
import pathlib
import sys

REPO = pathlib.Path(__file__).resolve().parents[1]
PARAMETERS = [("controller.x.kp", "controller.y.kp"), ("controller.x.ki", "controller.y.ki"),
              ("controller.x.kd", "controller.y.kd")]
OBJECTIVE = "max_distance_from_snapshot"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", default="0:8", help="tuning seeds (default 0:8)")
    p.add_argument("--held-out", default="100:116", help="held-out seeds (default 100:116)")
    p.add_argument("--max-evaluations", type=int, default=24)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--scheduler", default=None, help="a Dask scheduler address")
    p.add_argument("--json", default=str(REPO / "python" / "snaphover" / "data" / "tune_on_loop.json"),
                   help="where to write the result (default: the package's data/tune_on_loop.json, "
                   "which notebook 04 reads)")
    args = p.parse_args(argv)

    from snaphover import tuning
    from snaphover.results import dumps_json

    client = None
    if args.scheduler:
        from distributed import Client

        client = Client(args.scheduler)
    result = tuning.tune_scenario("snapshot-2d", parameters=PARAMETERS, seeds=args.seeds,
                                  held_out_seeds=args.held_out, objective=OBJECTIVE, executor=client,
                                  workers=args.workers, max_evaluations=args.max_evaluations)
    if client is not None:
        client.close()
    held = {k: result.tables[f"held_out_{k}"] for k in ("initial", "best")}
    report = {
        "scenario": result.scenario,
        "objective": f"mean over seeds of {OBJECTIVE} (m)",
        "parameters": [list(k) for k in result.parameters],
        "seeds": args.seeds, "held_out_seeds": result.held_out_seeds,
        "max_evaluations": args.max_evaluations, "evaluations": result.evaluations, "message": result.message,
        "initial_settings": result.initial_settings, "best_settings": result.best_settings,
        "initial_score": result.initial_score, "best_score": result.best_score,
        "held_out": result.held_out,
        "held_out_worst": {k: float(t[OBJECTIVE].max()) for k, t in held.items()},
        "held_out_completed": {k: int(t["completed"].sum()) for k, t in held.items()},
        "held_out_per_seed": {k: [float(v) for v in t[OBJECTIVE]] for k, t in held.items()},
        "held_out_snapshot_position_rms_error_mean": {k: float(t["snapshot_position_rms_error"].mean())
                                                      for k, t in held.items()},
        "improved": result.improved,
        "history": result.history.to_dict(orient="records"),
        "elapsed_s": result.elapsed,
    }
    path = pathlib.Path(args.json)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dumps_json(report, indent=1) + "\n")
    print(result.history.to_string(index=False))
    print(f"\n{result.message}; {result.evaluations} evaluations in {result.elapsed / 60:.1f} min")
    for keys in result.parameters:
        print(f"  {' = '.join(keys):40s} {result.initial_settings[keys[0]]:.4f} -> {result.best_settings[keys[0]]:.4f}")
    print(f"tuning seeds {args.seeds}: mean {OBJECTIVE} {result.initial_score * 100:.2f} -> {result.best_score * 100:.2f} cm")
    print(f"held-out seeds {args.held_out}: mean {result.held_out['initial'] * 100:.2f} -> "
          f"{result.held_out['best'] * 100:.2f} cm, worst {report['held_out_worst']['initial'] * 100:.2f} -> "
          f"{report['held_out_worst']['best'] * 100:.2f} cm; completed {report['held_out_completed']}")
    print("the tuned gains beat the linear-model gains on the held-out seeds" if result.improved
          else "the tuned gains do NOT beat the linear-model gains on the held-out seeds")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
