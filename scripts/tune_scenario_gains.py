#!/usr/bin/env python3
"""Reproduces the scenario gains (python/snaphover/data/scenario_gains.json).

The scenarios fly the shipped (ITAE, linear-model) gains with these changes on top:

* outer loop, both axes: the longitudinal ITAE position gains (x PID of the shipped file) with
  integral action ki = 1.5 (see FIXED), tilt limit 0.15 rad, no derivative low-pass (the IMU-aided flow velocity is
  smooth without lag). The lateral ITAE gains are stiffer than the vision loop takes. Not
  searched: copied from the shipped file by this script.
* yaw and height PIDs and the rotor-load gust feedforward's yaw lead and lag: searched here with
  Nelder-Mead (scipy) on the nonlinear model in Dryden W20 = 5 m/s gusts with truth feedback
  (``snaphover.control.fly_truth``, 10 s hovers at 1 m, seeds 0-5, common random numbers).
  The cost per run is (heading range / 4 deg)^2 + (height range / 5 cm)^2 (the paper's 4 deg
  heading; 5 cm, the height swing a gust-free height loop leaves with truth feedback, rather
  than the paper's 2 cm, which would sacrifice the heading), averaged over the seeds and two
  plants: the default vehicle and one with 30 % more yaw inertia and a 30 % slower tail motor
  (both are assumptions: docs/model.md § The H-610 and its parameters), so the gains keep a
  margin instead of sitting on the edge of the nominal plant. A run that diverges
  costs 1e3. The search runs from START (the shipped yaw and height gains) with up to
  --maxfev evaluations (Nelder-Mead, adaptive), so a run reproduces the file. The linear yaw and height loops (snaphover.tuning's models of them) must keep a
  damping ratio of 0.3 (MIN_DAMPING): each 0.01 below it costs 1.

    python3 scripts/tune_scenario_gains.py              # tune from START, write the file
    python3 scripts/tune_scenario_gains.py --check      # tune and compare with the shipped file
    python3 scripts/tune_scenario_gains.py --maxfev 50  # a quick look

Bounds: none are imposed except positivity (the search runs on the logarithms of the gains);
the tail-thrust and rotor-speed authority (output limits) are set here, not searched.
Not used (tried, worse on the vision scenarios): the gust thrust correction (see FIXED) and
ControllerConfig.rotor_command_lag (it lets the yaw feedforward cancel large rotor-speed steps,
but the height loop it lags then swings more in gusts).
"""
from __future__ import annotations

import argparse
import json
import math
import pathlib
import sys
import time

import numpy as np
import scipy.optimize

import snaphover as sh
from snaphover.tuning.loop import _LoopMatrices, _poles  # internals under test

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUTPUT = ROOT / "python" / "snaphover" / "data" / "scenario_gains.json"
SHIPPED = ROOT / "python" / "snaphover" / "data" / "controller_gains.json"

#: Searched, in this order (all positive: searched as logarithms).
SEARCHED = ("yaw.kp", "yaw.ki", "yaw.kd", "gust.yaw_lead", "gust.yaw_lag",
            "height.kp", "height.ki", "height.kd")
#: Set, not searched.
FIXED = {
    # Integral action on position (beyond the ITAE file, whose integral is off): a gust's slowly
    # varying mean needs a steady tilt that proportional action alone pays for with a standing
    # position error (2D seed 3: a 1.1 m/s cross-gust change moved the vehicle 9 cm from the
    # snapshot point, past the 8 cm acceptance bound; with ki = 1.5 rad/(m s), 7.4 cm).
    "x.ki": 1.5, "x.tau_d": 0.0, "x.output_limit": 0.15,
    "y.ki": 1.5, "y.tau_d": 0.0, "y.output_limit": 0.15,
    "yaw.output_limit": 0.15, "yaw.integral_limit": 0.05,
    # The gust thrust correction goes into the rotor-speed command, whose every fast change the
    # DC-motor drivetrain turns into a yaw reaction I_r Omega' (docs/model.md § Drivetrain): with
    # it the heading diverges in W20 = 5 m/s, so the height feedforward stays off and the height
    # PID alone holds the height. The torque correction (tail thrust) stays on.
    "gust.yaw": True, "gust.height": False,
}
#: The search starts from the shipped (linear-model ITAE) yaw and height gains and a neutral
#: yaw-correction lead-lag (lead = lag: a plain gain of 1).
START = {"yaw.kp": 0.01744, "yaw.ki": 0.0341, "yaw.kd": 0.00438, "gust.yaw_lead": 0.05, "gust.yaw_lag": 0.05,
         "height.kp": 150.0, "height.ki": 3.0, "height.kd": 50.6}
SEEDS = tuple(range(6))
W20 = 5.0
DURATION = 10.0
HEADING_SCALE_DEG, HEIGHT_SCALE_M = 4.0, 0.05
DIVERGED_COST = 1e3


apply = sh.scenarios.with_gains  # dotted keys into a ControllerConfig (a copy)


def base_settings() -> dict:
    """The fixed part: the shipped longitudinal position gains on both axes, plus FIXED."""
    shipped = sh.ControllerConfig.load(SHIPPED)
    out = {"x.kp": shipped.x.kp, "x.kd": shipped.x.kd, "y.kp": shipped.x.kp, "y.kd": shipped.x.kd}
    out.update(FIXED)
    # Rotor-speed authority of the height PID (rad/s about trim). Downwards the ESC can slow the
    # rotor far (to 0 V); a limit of 80 pinned the command at trim - 80 for most of a second in
    # the strong updrafts of W20 = 5 m/s (2D seed 3 climbed 45 cm, 3D seed 3 54 cm, and the
    # height estimate's errors grow with the swing). Upwards the battery voltage limits the
    # motor to ~53 rad/s above trim whatever the command (the ESC clamps).
    out["height.output_limit"] = 150.0
    return out


def plants():
    nominal = sh.HelicopterParams()
    margin = sh.HelicopterParams(izz=1.3 * nominal.izz, tail_rotor_tau=1.3 * nominal.tail_rotor_tau)
    return (nominal, margin)


def run_cost(config: sh.ControllerConfig, params, seed: int) -> float:
    hist = sh.control.fly_truth(config, DURATION, w20=W20, seed=seed, params=params)
    if not hist.finite or hist.status != "ok":
        return DIVERGED_COST
    heading = math.degrees(float(np.ptp(np.unwrap(hist["psi"]))))
    height = float(np.ptp(hist["z"]))
    return (heading / HEADING_SCALE_DEG) ** 2 + (height / HEIGHT_SCALE_M) ** 2


#: Least damping ratio the linear yaw and height loops must keep (the shipped ITAE tuning's
#: min_damping): truth-feedback hovers alone reward gains whose poles sit close to the imaginary
#: axis, which then ring when the camera loop adds its own excitation.
MIN_DAMPING = 0.3
DAMPING_WEIGHT = 100.0


def linear_damping(config: sh.ControllerConfig) -> dict:
    """Least damping ratio of the yaw and height loops on the model's linearisation (servo lag,
    delay and 1 kHz PID as snaphover.tuning models them); -inf for an unstable loop."""
    from snaphover import tuning

    out = {}
    for channel in ("yaw", "height"):
        spec = tuning.loop_spec(channel, base=config)
        mats = _LoopMatrices(spec)
        g = getattr(config, channel)
        phi, _, _, _ = mats.lifted([g.kp, g.ki, g.kd])
        poles, _ = _poles(phi, spec.outer_period)
        out[channel] = -math.inf if poles.real.max() >= 0 else float(tuning.damping_ratios(poles).min())
    return out


def cost(config: sh.ControllerConfig, seeds=SEEDS) -> float:
    zeta = linear_damping(config)
    if min(zeta.values()) == -math.inf:
        return DIVERGED_COST
    penalty = DAMPING_WEIGHT * sum(max(0.0, MIN_DAMPING - z) for z in zeta.values())
    runs = np.array([run_cost(config, p, s) for p in plants() for s in seeds])
    return float(runs.mean()) + penalty


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="compare with the shipped file instead of writing it")
    parser.add_argument("--output", type=pathlib.Path, default=OUTPUT)
    parser.add_argument("--maxfev", type=int, default=1500)
    parser.add_argument("--height-scale", type=float, default=None,
                        help=f"height range (m) that costs as much as HEADING_SCALE_DEG of heading "
                             f"(default {HEIGHT_SCALE_M})")
    parser.add_argument("--start", type=pathlib.Path, default=None,
                        help="start from this file's searched values (default: START, so that a run "
                             "reproduces the shipped file)")
    args = parser.parse_args(argv)
    if args.height_scale is not None:
        globals()["HEIGHT_SCALE_M"] = args.height_scale

    shipped = sh.ControllerConfig.load(SHIPPED)
    base = apply(shipped, base_settings())
    start = START if args.start is None else json.loads(args.start.read_text(encoding="utf-8"))["gains"]
    x0 = np.array([start[k] for k in SEARCHED], float)
    evaluations = []

    def objective(logx: np.ndarray) -> float:
        value = cost(apply(base, dict(zip(SEARCHED, np.exp(logx)))))
        evaluations.append(value)
        if sys.stderr.isatty() and len(evaluations) % 10 == 0:
            print(f"  {len(evaluations)} evaluations, best {min(evaluations):.4f}", file=sys.stderr)
        return value

    t0 = time.perf_counter()
    initial = objective(np.log(x0))
    result = scipy.optimize.minimize(objective, np.log(x0), method="Nelder-Mead",
                                     options={"maxfev": args.maxfev, "xatol": 1e-3, "fatol": 1e-4,
                                              "initial_simplex": None, "adaptive": True})
    tuned = dict(zip(SEARCHED, map(float, np.exp(result.x))))
    print(f"cost {initial:.4f} -> {result.fun:.4f} ({result.nfev} evaluations, {time.perf_counter() - t0:.0f} s)")
    for key in SEARCHED:
        print(f"  {key:18s} {tuned[key]:.6g}")
    settings = {**base_settings(), **tuned}
    final = apply(shipped, settings)
    for p, name in zip(plants(), ("nominal", "margin")):
        ranges = []
        for s in SEEDS:
            hist = sh.control.fly_truth(final, DURATION, w20=W20, seed=s, params=p)
            ranges.append((math.degrees(np.ptp(np.unwrap(hist["psi"]))), 100 * np.ptp(hist["z"])))
        r = np.array(ranges)
        print(f"  {name} plant, seeds {SEEDS[0]}-{SEEDS[-1]}: heading range median {np.median(r[:, 0]):.1f} "
              f"worst {r[:, 0].max():.1f} deg; height range median {np.median(r[:, 1]):.1f} worst {r[:, 1].max():.1f} cm")
    if args.check:
        shipped_file = json.loads(OUTPUT.read_text(encoding="utf-8"))["gains"]
        ok = all(math.isclose(shipped_file[k], tuned[k], rel_tol=1e-3) for k in SEARCHED)
        print("scenario gains reproduced" if ok else "scenario gains NOT reproduced")
        return 0 if ok else 1
    data = {
        "provenance": ("scripts/tune_scenario_gains.py: Nelder-Mead on fly_truth hovers, W20 = 5 m/s, seeds "
                       f"{SEEDS[0]}-{SEEDS[-1]}, nominal and margin plants; x/y from the shipped longitudinal gains "
                       "plus position integral action (FIXED)"),
        "cost": result.fun,
        "gains": settings,
    }
    args.output.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
