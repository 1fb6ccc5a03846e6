"""Renderer speed and aliasing against OpenCV's warpPerspective, in the same process.

    python benchmarks/render.py [--frames 500]

Speed: ms per 400 x 400 gray frame over the same 500 random hover poses (height 0.5-1.5 m,
roll/pitch +-10 deg, any yaw) with llvmpipe on one rasteriser thread (LP_NUM_THREADS=0) and
on two (LP_NUM_THREADS=2), for each OpenGL backend of the build side by side (EGL and OSMesa,
chosen with SNAPHOVER_GL; both llvmpipe here). llvmpipe reads LP_NUM_THREADS when the first
context is created, so each setting and backend runs in its own subprocess. The baseline in each subprocess is OpenCV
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


def worker(frames: int) -> dict:
    import cv2

    import snaphover as sh

    camera = sh.Camera(400, 400, fov=np.radians(60.0))
    ground = sh.Ground.default()
    t0 = time.perf_counter()
    renderer = sh.Renderer(camera, ground)
    create_ms = 1e3 * (time.perf_counter() - t0)
    backend = renderer.backend
    poses = hover_poses(frames)
    out = np.empty(camera.shape, np.uint8)
    t0 = time.perf_counter()
    renderer.render(*poses[0], out=out)
    first_ms = 1e3 * (time.perf_counter() - t0)
    for p in poses[:20]:
        renderer.render(*p, out=out)
    best, cpu = [], []
    for _ in range(3):  # best of three passes over the poses
        t0, c0 = time.perf_counter(), time.process_time()
        for p in poses:
            renderer.render(*p, out=out)
        best.append(1e3 * (time.perf_counter() - t0) / frames)
        cpu.append(1e3 * (time.process_time() - c0) / frames)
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
    return {"render_ms": min(best), "render_cpu_ms": min(cpu), "warp_ms": min(warp_best), "create_ms": create_ms,
            "first_frame_ms": first_ms, "opencv_threads": cv2.getNumThreads(), "backend": backend}


def aliasing() -> dict:
    import cv2

    import snaphover as sh

    camera = sh.Camera(400, 400, fov=np.radians(60.0))
    ground = sh.Ground.default()
    renderer = sh.Renderer(camera, ground)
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
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        print(json.dumps(worker(args.frames)))
        return

    import snaphover as sh

    backends = [b for b in ("egl", "osmesa") if b in sh._core.gl_backends_built()]
    print(f"400 x 400 gray frames, {args.frames} hover poses, best of 3 passes; backends: {', '.join(backends)}")
    print(f"{'LP_NUM_THREADS':>15} {'backend':>8} {'render ms':>10} {'(cpu ms)':>9} {'warpPersp ms':>13} {'ratio':>7}"
          f" {'target ms':>10} {'context+texture ms':>19} {'first frame ms':>15}")
    for threads, target in ((0, 2.0), (2, 1.5)):
        ms = {}
        for backend in backends:
            env = dict(os.environ, LP_NUM_THREADS=str(threads), SNAPHOVER_GL=backend)
            result = subprocess.run([sys.executable, __file__, "--worker", "--frames", str(args.frames)],
                                    env=env, check=True, capture_output=True, text=True)
            r = json.loads(result.stdout.strip().splitlines()[-1])
            assert r["backend"] == backend
            ms[backend] = r["render_ms"]
            print(f"{threads:>15} {backend:>8} {r['render_ms']:>10.3f} {r['render_cpu_ms']:>9.3f} {r['warp_ms']:>13.3f}"
                  f" {r['render_ms'] / r['warp_ms']:>7.2f} {target:>10.1f} {r['create_ms']:>19.1f}"
                  f" {r['first_frame_ms']:>15.1f}")
        if len(ms) == 2:
            print(f"{threads:>15} {'egl/osm':>8} {ms['egl'] / ms['osmesa']:>10.2f}")
    print(f"(ratio = render / OpenCV warpPerspective; egl/osm = EGL / OSMesa render time; OpenCV uses "
          f"{r['opencv_threads']} threads; cpu ms = process CPU time per frame, all threads: on a loaded machine the "
          "one-thread figure is the better estimate)")

    a = aliasing()  # on the default backend (auto); with llvmpipe both give the same pixels
    e, s = a["rms_vs_reference"], a["rms_third_px_step"]
    print("\naliasing at 3 m (4.3 texels/px), 8 poses, gray levels RMS "
          f"(reference std {a['reference_std']:.1f}):")
    print(f"  vs 4x4 supersampled reference: render mipmapped {e['render']:.2f}, warpPerspective {e['warp']:.2f}"
          f"  -> render {'closer' if e['render'] < e['warp'] else 'NOT closer'} ({e['warp'] / e['render']:.2f}x)")
    print(f"  change for a 1/3 px camera step: render {s['render']:.2f}, warpPerspective {s['warp']:.2f},"
          f" reference {s['reference']:.2f}")


if __name__ == "__main__":
    main()
