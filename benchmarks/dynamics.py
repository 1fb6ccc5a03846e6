"""Nonlinear H-610 model: RK4 steps per second at 1 kHz with the controls held, one core.

Target: >= 1,000,000 steps/s. For orientation, on the same kind of machine JSBSim's
ah1s helicopter at a 1 ms step runs about 80,000 steps/s and RotorPy about 700.

Baselines run in this process: the same C++ model stepped one call per step from Python
(what a Python-driven loop costs), and a pure-Python RK4 driving the C++ derivative function.

    python benchmarks/dynamics.py [--steps 2000000] [--repeats 5] [--markdown PATH]
"""
from __future__ import annotations

import argparse
import time

from _report import Report, add_markdown_option, cpu_model, options_note

import snaphover as sh


def best_rate(fn, steps: int, repeats: int, clock=time.perf_counter) -> float:
    best = float("inf")
    for _ in range(repeats):
        t0 = clock()
        fn()
        best = min(best, clock() - t0)
    return steps / best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=2_000_000)
    parser.add_argument("--repeats", type=int, default=5)
    add_markdown_option(parser)
    args = parser.parse_args()
    report = Report("Benchmark: the nonlinear model's RK4 steps")

    heli = sh.Helicopter()
    trim = heli.trim_hover()
    controls = trim.controls.to_array()

    # Near hover: the hover is unstable (doubling time 2.4 s), so with controls held the state
    # is put back to trim every 2 s of simulated time; 1000 calls per 2M steps cost nothing.
    chunk = 2000

    def cpp_loop():
        for _ in range(args.steps // chunk):
            heli.reset(trim)
            heli.advance(chunk, controls)

    def cpp_free_flight():  # one call: the helicopter diverges, tumbles and falls
        heli.reset(trim)
        heli.advance(args.steps, controls)

    def cpp_loop_recorded():
        for _ in range(args.steps // 4 // chunk):
            heli.reset(trim)
            heli.run(chunk, controls)

    py_steps = max(args.steps // 200, 1000)
    ctrl = trim.controls

    def python_stepping():
        heli.reset(trim)
        step = heli.step
        for _ in range(py_steps):
            step(ctrl)

    x_trim = heli.state_vector
    u_trim = controls
    rk_steps = max(args.steps // 1000, 200)

    def python_rk4():
        x = x_trim.copy()
        f = heli.derivatives
        dt = 1e-3
        for _ in range(rk_steps):
            k1 = f(x, u_trim)
            k2 = f(x + 0.5 * dt * k1, u_trim)
            k3 = f(x + 0.5 * dt * k2, u_trim)
            k4 = f(x + dt * k3, u_trim)
            x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    rate = best_rate(cpp_loop, args.steps, args.repeats)
    rate_cpu = best_rate(cpp_loop, args.steps, args.repeats, clock=time.process_time)
    rate_free = best_rate(cpp_free_flight, args.steps, max(args.repeats // 2, 1))
    rate_rec = best_rate(cpp_loop_recorded, args.steps // 4, args.repeats)
    rate_py = best_rate(python_stepping, py_steps, max(args.repeats // 2, 1))
    rate_rk = best_rate(python_rk4, rk_steps, max(args.repeats // 2, 1))
    report.text(f"H-610 nonlinear model, RK4, dt = 1 ms, controls held at trim ({args.steps:,} steps, best of "
                f"{args.repeats}), one core of {cpu_model()}. Target: >= 1,000,000 steps/s.")
    report.table(["stepping", "steps/s", "against advance(n)", "note"], [
        ["C++ advance(n), near hover", f"{rate:,.0f}", "1", f"target 1,000,000: {'met' if rate >= 1e6 else 'NOT met'}"],
        ["C++ advance(n), per CPU second", f"{rate_cpu:,.0f}", f"{rate_cpu / rate:.2f}",
         "process time: less sensitive to a busy machine"],
        ["C++ advance(n), free divergence", f"{rate_free:,.0f}", f"{rate_free / rate:.2f}",
         "tumbling and falling: large angles, slower libm paths"],
        ["C++ run(n) recording 20 states", f"{rate_rec:,.0f}", f"{rate_rec / rate:.2f}", ""],
        ["Python loop of step() calls", f"{rate_py:,.0f}", f"1/{rate / rate_py:.0f}", "baseline: a Python-driven loop"],
        ["Python RK4 on C++ derivatives()", f"{rate_rk:,.0f}", f"1/{rate / rate_rk:.0f}",
         "baseline: the integrator in Python"],
    ], align="lrrl")
    report.text(f"Real-time factor of advance(n): {rate / 1000:,.0f}x.")
    report.write(args.markdown, options_note(parser, args))

if __name__ == "__main__":
    main()
