"""Renderer speed of every backend, and aliasing against OpenCV's warpPerspective.

    python benchmarks/render.py [--frames 500] [--markdown PATH]

Speed: ms per 400 x 400 gray frame over the same 500 random hover poses (height 0.5-1.5 m,
roll/pitch +-10 deg, any yaw): wall time and process CPU time (all threads). Each GL backend
of the build (EGL, OSMesa: llvmpipe here) runs with LP_NUM_THREADS unset (snaphover's default,
two rasteriser threads per CPU), 0 (none) and 2; llvmpipe reads it when its first context is
created, so each setting and backend runs in its own subprocess, and the cpu backend (one
thread, two threads) is timed in that same process on the same poses, so the ratios
"cpu / llvmpipe" compare like with like. The baseline in each subprocess is OpenCV
warpPerspective (bilinear, no mipmaps, mirrored border = the same endless field) of the
texture by the ground-to-image homography, output the same size.

Aliasing: at 3 m height (4.3 texels per pixel) both are compared with a 4 x 4 supersampled
reference (warpPerspective to 1600 x 1600, then each 4 x 4 block averaged): RMS gray-level
error, and the RMS of the difference between two views 1/3 px apart (shimmer under motion).
Benchmarks run while other work compiles are noisy; compare the ratios, not the absolutes.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
from _report import Report, add_markdown_option, cpu_model, options_note


def hover_poses(n: int, seed: int = 7):
    rng = np.random.default_rng(seed)
    h = rng.uniform(0.5, 1.5, n)
    xy = rng.uniform(-3.0, 3.0, (n, 2))
    euler = np.column_stack([np.radians(rng.uniform(-10, 10, (n, 2))), rng.uniform(-math.pi, math.pi, n)])
    return [((x, y, -z), tuple(e)) for (x, y), z, e in zip(xy, h, euler)]


def texel_to_image(sh, camera, ground, position, euler, supersample: int = 1) -> np.ndarray:
    """Homography from texel indices (col j, row i; centres at integers, OpenCV's convention)
    to image pixel indices of an image `supersample` times larger."""
    mpt = ground.metres_per_texel
    texel_to_ground = np.array([[0.0, -mpt, -0.5 * mpt], [mpt, 0.0, 0.5 * mpt], [0.0, 0.0, 1.0]])
    s = float(supersample)
    image_to_index = np.array([[s, 0.0, -0.5], [0.0, s, -0.5], [0.0, 0.0, 1.0]])  # (c + 0.5) -> s c' + ...
    return image_to_index @ sh.render.ground_to_image_homography(camera, position, euler) @ texel_to_ground


def warp(cv2, texture, m, shape):
    return cv2.warpPerspective(texture, m, (shape[1], shape[0]), flags=cv2.INTER_LINEAR,
                               borderMode=cv2.BORDER_REFLECT)


def time_renderer(renderer, poses, out) -> dict:
    """Best of three passes over the poses: wall and process CPU ms per frame."""
    for p in poses[:20]:
        renderer.render(*p, out=out)
    wall, cpu = [], []
    for _ in range(3):
        t0, c0 = time.perf_counter(), time.process_time()
        for p in poses:
            renderer.render(*p, out=out)
        wall.append(1e3 * (time.perf_counter() - t0) / len(poses))
        cpu.append(1e3 * (time.process_time() - c0) / len(poses))
    return {"wall_ms": min(wall), "cpu_ms": min(cpu)}


def worker(frames: int, backend: str) -> dict:
    import cv2

    import snaphover as sh

    camera = sh.Camera(400, 400, fov=np.radians(60.0))
    ground = sh.Ground.default()
    poses = hover_poses(frames)
    out = np.empty(camera.shape, np.uint8)
    result = {"opencv_threads": cv2.getNumThreads()}
    for name, threads in ((backend, 1), ("cpu", 1), ("cpu", 2)):
        t0 = time.perf_counter()
        renderer = sh.Renderer(camera, ground, backend=name, threads=threads)
        create_ms = 1e3 * (time.perf_counter() - t0)
        timing = time_renderer(renderer, poses, out)
        timing.update(create_ms=create_ms, renderer=renderer.gl_info["renderer"])
        result[f"{name}/{threads}"] = timing
    texture = ground.texture
    matrices = [texel_to_image(sh, camera, ground, *p) for p in poses]
    dst = np.empty(camera.shape, np.uint8)
    warp_best = []
    for _ in range(3):
        t0 = time.perf_counter()
        for m in matrices:
            cv2.warpPerspective(texture, m, (400, 400), dst=dst, flags=cv2.INTER_LINEAR,
                                borderMode=cv2.BORDER_REFLECT)
        warp_best.append(1e3 * (time.perf_counter() - t0) / frames)
    result["warp_ms"] = min(warp_best)
    return result


def aliasing() -> dict:
    import cv2

    import snaphover as sh

    camera = sh.Camera(400, 400, fov=np.radians(60.0))
    ground = sh.Ground.default()
    renderer = sh.Renderer(camera, ground, backend="cpu")  # the GL backends draw the same within a level
    texture = ground.texture
    rng = np.random.default_rng(3)
    err = {"render": [], "warp": []}
    shimmer = {"render": [], "warp": [], "reference": []}
    shift = (3.0 / camera.focal_px) / 3.0  # 1/3 px at 3 m, metres
    for _ in range(8):
        pos = (rng.uniform(-2, 2), rng.uniform(-2, 2), -3.0)
        euler = (math.radians(rng.uniform(-10, 10)), math.radians(rng.uniform(-10, 10)), rng.uniform(-3, 3))
        views = {}
        for k, p in enumerate([pos, (pos[0] + shift, pos[1], pos[2])]):
            big = warp(cv2, texture, texel_to_image(sh, camera, ground, p, euler, 4), (1600, 1600))
            ref = big.reshape(400, 4, 400, 4).astype(float).mean(axis=(1, 3))
            views[k] = {"reference": ref, "render": renderer.render(p, euler).astype(float),
                        "warp": warp(cv2, texture, texel_to_image(sh, camera, ground, p, euler), (400, 400)).astype(float)}
        inner = np.s_[8:-8, 8:-8]
        for name in ("render", "warp"):
            err[name].append(np.sqrt(np.mean((views[0][name] - views[0]["reference"])[inner] ** 2)))
        for name in ("render", "warp", "reference"):
            shimmer[name].append(np.sqrt(np.mean((views[1][name] - views[0][name])[inner] ** 2)))
    return {"rms_vs_reference": {k: float(np.mean(v)) for k, v in err.items()},
            "rms_third_px_step": {k: float(np.mean(v)) for k, v in shimmer.items()},
            "reference_std": float(np.std(views[0]["reference"]))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--frames", type=int, default=500)
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    add_markdown_option(parser)
    args = parser.parse_args()
    if args.worker:
        print(json.dumps(worker(args.frames, args.worker)))
        return

    import snaphover as sh

    report = Report("Benchmark: the renderer")
    backends = [b for b in ("egl", "osmesa") if b in sh._core.gl_backends_built()]
    report.section("Speed")
    report.text(f"400 x 400 gray frames, {args.frames} hover poses, best of 3 passes; {os.cpu_count()} CPUs "
                f"({cpu_model()}). Each LP_NUM_THREADS setting and GL backend in its own process, with the cpu "
                "backend (one and two threads) and OpenCV's warpPerspective timed in that same process. "
                "`cpu-1 wall / this cpu`: the cpu backend's wall time on one thread over this row's CPU time; "
                "`/ warpPersp`: this row's wall time over warpPerspective's.")
    rows, summary = [], []
    for lp_threads in (None, "0", "2"):
        for backend in backends:
            env = {k: v for k, v in os.environ.items() if k != "LP_NUM_THREADS"}
            env["SNAPHOVER_GL"] = backend
            if lp_threads is not None:
                env["LP_NUM_THREADS"] = lp_threads
            result = subprocess.run([sys.executable, __file__, "--worker", backend, "--frames", str(args.frames)],
                                    env=env, check=True, capture_output=True, text=True)
            r = json.loads(result.stdout.strip().splitlines()[-1])
            one = r["cpu/1"]["wall_ms"]
            label = "unset" if lp_threads is None else lp_threads
            for key in (f"{backend}/1", "cpu/1", "cpu/2"):
                t = r[key]
                name = backend if key.startswith(backend) else key.replace("/", ", ") + " thr"
                rows.append([label, name, f"{t['wall_ms']:.3f}", f"{t['cpu_ms']:.3f}", f"{one / t['cpu_ms']:.2f}",
                             f"{t['wall_ms'] / r['warp_ms']:.2f}", f"{t['create_ms']:.1f}"])
            summary.append((label, backend, one, r[f"{backend}/1"]["cpu_ms"], r[f"{backend}/1"]["wall_ms"]))
    report.table(["LP_NUM_THREADS", "backend", "wall ms", "cpu ms", "cpu-1 wall / this cpu", "/ warpPersp",
                  "create ms"], rows, align="llrrrrr")
    report.text(f"OpenCV used {r['opencv_threads']} threads for warpPerspective. Targets for the cpu backend on one "
                "thread: <= 0.5 ms a frame and <= 0.25x llvmpipe's CPU time.")
    report.table(["LP_NUM_THREADS", "against", "cpu backend, one thread (ms)", "x its CPU time", "x its wall time"],
                 [[label, backend, f"{one:.3f}", f"{one / gl_cpu:.2f}", f"{one / gl_wall:.2f}"]
                  for label, backend, one, gl_cpu, gl_wall in summary], align="llrrr")

    a = aliasing()
    e, s = a["rms_vs_reference"], a["rms_third_px_step"]
    report.section("Aliasing")
    report.text(f"At 3 m (4.3 texels a pixel), 8 poses, gray levels rms (the reference's standard deviation "
                f"{a['reference_std']:.1f}): against a 4 x 4 supersampled reference, and the change for a 1/3 px "
                f"camera step (shimmer). The mipmapped render is {'closer' if e['render'] < e['warp'] else 'NOT closer'} "
                f"to the reference than warpPerspective ({e['warp'] / e['render']:.2f}x).")
    report.table(["view", "vs the 4x4 supersampled reference", "change for a 1/3 px step"],
                 [["render (mipmapped)", f"{e['render']:.2f}", f"{s['render']:.2f}"],
                  ["warpPerspective", f"{e['warp']:.2f}", f"{s['warp']:.2f}"],
                  ["reference", "", f"{s['reference']:.2f}"]], align="lrr")
    report.write(args.markdown, options_note(parser, args))


if __name__ == "__main__":
    main()
