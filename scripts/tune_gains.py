#!/usr/bin/env python3
"""Reproduces the controller gains the package ships.

Runs snaphover.tuning.tune_itae for the lateral (roll + y) and longitudinal (pitch + x)
channels, prints each result and the tuning time, and writes the shipped configuration
python/snaphover/data/controller_gains.json (height, yaw, limits and trim are kept from the
current file). The C++ built-in defaults (cpp/control/cascaded.cpp) must hold the same numbers:
the script prints the initialiser lines, and tests/test_control.py checks that they agree.

    python3 scripts/tune_gains.py            # tune, print, write the JSON
    python3 scripts/tune_gains.py --check    # tune and compare with the shipped file only
"""
from __future__ import annotations

import argparse
import json
import pathlib
import sys
import time

import numpy as np

import snaphover as sh
from snaphover import tuning

ROOT = pathlib.Path(__file__).resolve().parent.parent
SHIPPED = ROOT / "python" / "snaphover" / "data" / "controller_gains.json"


def _cpp_line(name: str, g: sh.PidGains) -> str:
    def num(v: float) -> str:
        return "kInf" if np.isinf(v) else repr(float(v))

    return f"      {name}(make_gains({num(g.kp)}, {num(g.ki)}, {num(g.kd)}, {num(g.tau_d)}, {num(g.integral_limit)}, {num(g.output_limit)})),"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="compare with the shipped file instead of writing it")
    parser.add_argument("--output", type=pathlib.Path, default=SHIPPED)
    parser.add_argument("--source", default="auto", choices=("auto", "model", "paper"))
    args = parser.parse_args(argv)

    base = sh.ControllerConfig.load(SHIPPED) if SHIPPED.exists() else sh.ControllerConfig()
    config = base.copy()
    t_all = time.perf_counter()
    for channel in ("lateral", "longitudinal"):
        res = tuning.tune_itae(channel, source=args.source, base=base, progress=sys.stderr.isatty())
        config = res.apply(config)
        inner, outer, _ = tuning.CHANNELS[channel]
        print(f"{channel}: linear model from {res.spec.source}; ITAE {res.initial_itae:.4f} -> {res.itae:.4f} s^2 "
              f"({res.nit} iterations, {res.nfev} evaluations, {res.elapsed:.1f} s)")
        for name in (inner, outer):
            g = res.gains[name]
            print(f"  {name:6s} kp={g.kp:.6g} ki={g.ki:.6g} kd={g.kd:.6g}")
        print(f"  slowest poles {np.round(res.closed_loop_poles[:3], 3)}, min damping {res.damping:.3f}, "
              f"2 % settling {res.settling_time():.3f} s (initial gains: {res.settling_time(initial=True):.3f} s)")
    print(f"tuning time {time.perf_counter() - t_all:.1f} s")
    print("C++ defaults (cpp/control/cascaded.cpp, ControllerConfig::ControllerConfig):")
    for name in sh.control.PID_NAMES:
        print(_cpp_line(name, getattr(config, name)))

    if args.check:
        shipped = sh.ControllerConfig.load(SHIPPED)
        ok = True
        for name in sh.control.PID_NAMES:
            a, b = getattr(shipped, name), getattr(config, name)
            for field in ("kp", "ki", "kd"):
                if not np.isclose(getattr(a, field), getattr(b, field), rtol=1e-6, atol=0):
                    print(f"differs: {name}.{field} shipped {getattr(a, field)!r} tuned {getattr(b, field)!r}")
                    ok = False
        print("shipped gains reproduced" if ok else "shipped gains NOT reproduced")
        return 0 if ok else 1
    data = config.to_dict()
    data["provenance"] = ("lateral/longitudinal PIDs: scripts/tune_gains.py (ITAE, Nelder-Mead, "
                          f"linear model: {res.spec.source}); height/yaw: hand-set")
    args.output.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
