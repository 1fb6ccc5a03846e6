"""Closed-loop scenarios: real-time factor and where the time goes.

For each scenario (the paper set-ups, 400 x 400 camera, flow and snapshot every frame) this
times ``ClosedLoop.run()`` alone (start-up incl. the renderer's set-up, and plotting, reported
separately), prints the real-time factor (simulated seconds per wall second) and the split
between rendering, vision, dynamics (incl. IMU and inner loop), the rest of the C++ frame
(estimators, outer loop, telemetry) and Python. The runs, best of --repeats each, in the same
process: the cpu backend overlapped (rendering on the loop's worker thread while the vision
runs) and serial (results are bit-identical), llvmpipe serial (egl, else osmesa: the baseline
every ratio is taken against, so machines of this kind compare), and without the camera (truth
feedback: the cost of everything but the camera).

Targets: 2D >= 20x, 3D and take-off >= 12x real time overlapped on a 2-core machine.

    python benchmarks/closed_loop.py [--repeats 5] [--scenarios snapshot-2d,snapshot-3d,takeoff] [--stepped]
                                     [--markdown PATH]
"""
from __future__ import annotations

import argparse
import time

from _report import Report, add_markdown_option, cpu_model, options_note

from snaphover import plotting, scenarios


def timed_run(scenario):
    t0 = time.perf_counter()
    loop = scenario.build()
    startup = time.perf_counter() - t0
    t0 = time.perf_counter()
    loop.run()
    wall = time.perf_counter() - t0
    return loop, startup, wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--scenarios", default="snapshot-2d,snapshot-3d,takeoff")
    parser.add_argument("--stepped", action="store_true", help="also time the 2D run stepped from Python")
    add_markdown_option(parser)
    args = parser.parse_args()

    import os

    from snaphover import render

    report = Report("Benchmark: the closed loop's real-time factor")
    gl = next((b for b in ("egl", "osmesa") if b in render.gl_backends()), None)
    report.text(f"{os.cpu_count()} CPUs ({cpu_model()}); each run the best of {args.repeats}; llvmpipe baseline: "
                f"{gl or 'none'}; LP_NUM_THREADS={os.environ.get('LP_NUM_THREADS', 'unset')}. Targets: 2D >= 20x, "
                "3D and take-off >= 12x real time overlapped. Times in s: `run` inside run(), `start` building the "
                "loop (the renderer's set-up), then the loop's own split: render (on the worker thread when "
                "overlapped), vision, dynamics, other (estimators, outer loop, telemetry), wait (the main thread "
                "waiting for the overlapped render), Python (run() outside the C++ loop); `serial`: frames rendered "
                "on the main thread (1 when the overlap works).")
    columns = ["mode", "sim s", "run s", "x real", "start s", "render", "vision", "dynamics", "other",
               "wait", "python", "serial", "status"]
    for name in args.scenarios.split(","):
        report.section(name)
        table, notes = [], []
        rows = {}
        modes = [("overlap", {"render.backend": "cpu"}),
                 ("serial", {"render.backend": "cpu", "overlap_render": False})]
        if gl is not None:
            modes.append((f"{gl} ser", {"render.backend": gl, "overlap_render": False}))
        modes.append(("no camera", {"camera_enabled": False, "horizontal_source": "truth", "height_source": "truth"}))
        for mode, overrides in modes:
            best = None
            for _ in range(args.repeats):
                scenario = scenarios.get(name, seed=0, overrides=overrides)
                loop, startup, wall = timed_run(scenario)
                if best is None or wall < best[2]:
                    best = (loop, startup, wall)
            loop, startup, wall = best
            if mode == "overlap":
                best_overlap = loop
            t = loop.timing
            duration = loop.time
            python = max(wall - t["wall"], 0.0)
            rows[mode] = wall
            table.append([mode, f"{duration:.2f}", f"{wall:.3f}", f"{duration / wall:.1f}", f"{startup:.3f}",
                          f"{t['render']:.3f}", f"{t['vision']:.3f}", f"{t['dynamics']:.3f}", f"{t['other']:.3f}",
                          f"{t['render_wait']:.3f}", f"{python:.4f}", f"{t['serial_renders']:d}", loop.status[:40]])
        # The per-stage split of the overlapped run, ms per frame (the stages of sim/closed_loop.hpp).
        t = best_overlap.timing
        frames = max(t["frames"], 1)
        ms = lambda key, t=t, frames=frames: 1e3 * t[key] / frames  # noqa: E731
        notes.append(f"Per frame, overlapped: render {ms('render'):.2f} ms (worker), wait {ms('render_wait'):.2f}; "
                     f"vision {ms('vision'):.2f} = prepare {ms('vision_prepare'):.2f} + flow "
                     f"{ms('vision_flow'):.2f} + snapshot {ms('vision_snapshot'):.2f}; estimation "
                     f"{ms('estimation'):.3f}; controller + telemetry {ms('other'):.3f} (telemetry "
                     f"{ms('telemetry'):.3f}); dynamics {ms('dynamics'):.3f} ms.")
        result = scenarios.result_from_loop(best[0], name, 0, {})
        t0 = time.perf_counter()
        figs = plotting.figures(result)
        for fig in figs.values():
            fig.canvas.draw()
        plot_time = time.perf_counter() - t0
        if name == "snapshot-2d" and args.stepped:
            # The same run stepped frame by frame from Python (no external input).
            best_stepped = None
            for _ in range(args.repeats):
                loop = scenarios.get(name, seed=0, overrides={"render.backend": "cpu"}).build()
                t0 = time.perf_counter()
                while not loop.finished:
                    loop.step_frame()
                wall = time.perf_counter() - t0
                best_stepped = wall if best_stepped is None else min(best_stepped, wall)
            notes.append(f"Stepped from Python (step_frame per frame): {best_stepped:.3f} s, "
                         f"{loop.time / best_stepped:.1f}x real time, {best_stepped / rows['overlap']:.2f}x the wall "
                         "time of run().")
            # ... and with a trivial Python estimator in the loop (the frame's truth, one frame late).
            # Its run flies another trajectory (truth-fed), so the wall times differ by the vision's
            # work too: the Python side (reading the observation, set_estimate) is timed apart.
            best_estimator = None
            for _ in range(args.repeats):
                loop = scenarios.get(name, seed=0, overrides={"horizontal_source": "external",
                                                              "render.backend": "cpu"}).build()
                python_side = 0.0
                t0 = time.perf_counter()
                while not loop.finished:
                    obs = loop.step_frame()
                    p0 = time.perf_counter()
                    truth = obs.truth
                    loop.set_estimate(position_ne=truth["position"][:2], velocity_ne=truth["velocity"][:2])
                    python_side += time.perf_counter() - p0
                wall = time.perf_counter() - t0
                if best_estimator is None or wall < best_estimator[0]:
                    best_estimator = (wall, python_side, loop.timing["frames"])
            wall, python_side, frames = best_estimator
            notes.append(f"Stepped with a Python estimator (set_estimate per frame): {wall:.3f} s; its Python side "
                         f"{1e6 * python_side / frames:.0f} us a frame = {100 * python_side / rows['overlap']:.1f} % "
                         "of run()'s wall time.")
        versus = (f"; overlapped / serial {gl}: {rows[f'{gl} ser'] / rows['overlap']:.2f}x, serial cpu / serial {gl}: "
                  f"{rows[f'{gl} ser'] / rows['serial']:.2f}x") if gl else ""
        notes.append(f"Overlap speed-up over serial: {rows['serial'] / rows['overlap']:.2f}x{versus}; "
                     f"plotting {len(figs)} figures: {plot_time:.2f} s.")
        report.table(columns, table, align="lrrrrrrrrrrrl")
        for note in notes:
            report.text(note)
    report.write(args.markdown, options_note(parser, args))


if __name__ == "__main__":
    main()
