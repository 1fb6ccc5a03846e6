"""Renderer speed of every backend, and aliasing against OpenCV's warpPerspective.

    python benchmarks/render.py [--frames 500]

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
    args = parser.parse_args()
    if args.worker:
        print(json.dumps(worker(args.frames, args.worker)))
        return

    import platform

    import snaphover as sh

    backends = [b for b in ("egl", "osmesa") if b in sh._core.gl_backends_built()]
    cpu_model = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
                     platform.processor()) if os.path.exists("/proc/cpuinfo") else platform.processor()
    print(f"400 x 400 gray frames, {args.frames} hover poses, best of 3 passes; {os.cpu_count()} CPUs ({cpu_model})")
    print(f"{'LP_NUM_THREADS':>15} {'backend':>14} {'wall ms':>8} {'cpu ms':>8} {'cpu-1 wall / this cpu':>22}"
          f" {'/ warpPersp':>12} {'create ms':>10}")
    summary = []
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
                print(f"{label:>15} {name:>14} {t['wall_ms']:>8.3f} {t['cpu_ms']:>8.3f} {one / t['cpu_ms']:>22.2f}"
                      f" {t['wall_ms'] / r['warp_ms']:>12.2f} {t['create_ms']:>10.1f}")
            summary.append((label, backend, one, r[f"{backend}/1"]["cpu_ms"], r[f"{backend}/1"]["wall_ms"]))
    print(f"(cpu-1 = the cpu backend on one thread, timed in the same process; OpenCV uses {r['opencv_threads']} "
          "threads for warpPerspective)")
    for label, backend, one, gl_cpu, gl_wall in summary:
        print(f"cpu backend, one thread: {one:.3f} ms a frame (target <= 0.5 ms) = {one / gl_cpu:.2f}x {backend}'s CPU time "
              f"(target <= 0.25x) and {one / gl_wall:.2f}x its wall time, LP_NUM_THREADS {label}")

    a = aliasing()
    e, s = a["rms_vs_reference"], a["rms_third_px_step"]
    print("\naliasing at 3 m (4.3 texels/px), 8 poses, gray levels RMS "
          f"(reference std {a['reference_std']:.1f}):")
    print(f"  vs 4x4 supersampled reference: render mipmapped {e['render']:.2f}, warpPerspective {e['warp']:.2f}"
          f"  -> render {'closer' if e['render'] < e['warp'] else 'NOT closer'} ({e['warp'] / e['render']:.2f}x)")
    print(f"  change for a 1/3 px camera step: render {s['render']:.2f}, warpPerspective {s['warp']:.2f},"
          f" reference {s['reference']:.2f}")


if __name__ == "__main__":
    main()
