#!/usr/bin/env python3
"""Reproduces the controller gains the package ships.

Runs snaphover.tuning.tune_itae for the lateral (roll + y PIDs), longitudinal (pitch + x),
height and yaw channels, prints each result and the tuning time, and writes the shipped configuration
python/snaphover/data/controller_gains.json (limits and derivative filters are kept from the
current file; the trim is the default model's hover trim). The C++ built-in defaults (cpp/control/cascaded.cpp) must hold the same numbers:
the script prints the initialiser lines, and tests/test_control.py checks that they agree.

    python3 scripts/tune_gains.py            # tune, print, write the JSON
    python3 scripts/tune_gains.py --write-cpp  # ... and the C++ built-in defaults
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

    return f"      {name}(PidGains{{{num(g.kp)}, {num(g.ki)}, {num(g.kd)}, {num(g.tau_d)}, {num(g.integral_limit)}, {num(g.output_limit)}}}),"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="compare with the shipped file instead of writing it")
    parser.add_argument("--output", type=pathlib.Path, default=SHIPPED)
    parser.add_argument("--write-cpp", action="store_true",
                        help="also rewrite the C++ built-in defaults in cpp/control/cascaded.cpp")
    parser.add_argument("--source", default="model", choices=("model", "paper"))
    args = parser.parse_args(argv)

    base = sh.ControllerConfig.load(SHIPPED) if SHIPPED.exists() else sh.ControllerConfig()
    heli = sh.Helicopter()
    trim = heli.trim_hover()
    config = base.with_trim(trim, heli.linearize(trim), heli.params)  # the default model's hover at 1 m
    t_all = time.perf_counter()
    for channel in tuning.ALL_CHANNELS:
        res = tuning.tune_itae(channel, source=args.source, base=base, progress=sys.stderr.isatty())
        config = res.apply(config)
        print(f"{channel}: linear model from {res.spec.source}; ITAE {res.initial_itae:.4f} -> {res.itae:.4f} s^2 "
              f"({res.nit} iterations, {res.nfev} evaluations, {res.elapsed:.1f} s)")
        for name in tuning.pid_names(channel):
            g = res.gains[name]
            print(f"  {name:6s} kp={g.kp:.6g} ki={g.ki:.6g} kd={g.kd:.6g}")
        for name, why in tuning.bounds_that_bind(res).items():
            print(f"  {name} on its {why}")
        print(f"  slowest poles {np.round(res.closed_loop_poles[:3], 3)}, min damping {res.damping:.3f}, "
              f"2 % settling {res.settling_time():.3f} s (initial gains: {res.settling_time(initial=True):.3f} s)")
    print(f"tuning time {time.perf_counter() - t_all:.1f} s")
    print("C++ defaults (cpp/control/cascaded.cpp, ControllerConfig::ControllerConfig):")
    for name in sh.control.PID_NAMES:
        print(_cpp_line(name, getattr(config, name)))
    for field in sh.control.TRIM_FIELDS:  # drop round-off (e.g. 1e-30 rad of cyclic)
        if abs(getattr(config.trim, field)) < 1e-12:
            setattr(config.trim, field, 0.0)
    print("C++ ControllerTrim defaults (cpp/control/cascaded.hpp):")
    for field in sh.control.TRIM_FIELDS:
        print(f"  {field} = {getattr(config.trim, field)!r}")

    if args.check:
        shipped = sh.ControllerConfig.load(SHIPPED)
        ok = True
        for name in sh.control.PID_NAMES:
            a, b = getattr(shipped, name), getattr(config, name)  # noqa: E501
            for field in ("kp", "ki", "kd"):
                if not np.isclose(getattr(a, field), getattr(b, field), rtol=1e-6, atol=0):
                    print(f"differs: {name}.{field} shipped {getattr(a, field)!r} tuned {getattr(b, field)!r}")
                    ok = False
        print("shipped gains reproduced" if ok else "shipped gains NOT reproduced")
        return 0 if ok else 1
    data = config.to_dict()
    data["provenance"] = ("all PID gains: scripts/tune_gains.py (ITAE, Nelder-Mead, linear model: "
                          f"{res.spec.source}); limits and filters hand-set; trim: default model hover at 1 m")
    args.output.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    print(f"wrote {args.output}")
    if args.write_cpp:
        path = ROOT / "cpp" / "control" / "cascaded.cpp"
        text = path.read_text(encoding="utf-8")
        begin = text.index("    // BEGIN TUNED DEFAULTS")
        end = text.index("  // END TUNED DEFAULTS")
        lines = ["    // BEGIN TUNED DEFAULTS (scripts/tune_gains.py)"]
        pids = [_cpp_line(name, getattr(config, name)) for name in sh.control.PID_NAMES]
        pids[0] = "    :" + pids[0].lstrip()[0:0] + " " + pids[0].lstrip()
        pids[-1] = pids[-1][:-1] + " {"
        lines += pids
        # The rotor speed is not written: the C++ defaults take it from the model's trim
        # (default_controller_trim()), after the block.
        lines += [f"  trim.{field} = {getattr(config.trim, field)!r};" for field in sh.control.TRIM_FIELDS
                  if field != "rotor_speed"]
        path.write_text(text[:begin] + "\n".join(lines) + "\n" + text[end:], encoding="utf-8")
        print(f"wrote {path} (rebuild: bash scripts/dev-install.sh)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
