#!/usr/bin/env python3
"""How closely the cpu backend draws OpenGL's picture: every texture of the tests, random poses.

For each texture of tests/test_render_cpu.py (the shipped grass, the procedural scenes, colour,
tiles, an odd-sized texture, the marker map, the seam ramp and the noise tiles) and each GL
backend that starts here, the same random poses (heights 0.1-5 m, tilts up to 45 deg in any
direction, any heading, over tile seams) are rendered by both, gray and RGB, and compared:
the largest and the mean absolute difference (gray levels) and the share of values that differ
by more than one level. The backend promises max <= 2 and mean <= 0.1 (the test's bounds).

    python3 scripts/render_agreement.py [--poses 50] [--markdown FILE]
"""
from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np
from results_header import command_line, page_header, write_page

REPO = pathlib.Path(__file__).resolve().parents[1]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--poses", type=int, default=50)
    parser.add_argument("--seed", type=int, default=24)
    parser.add_argument("--markdown", type=pathlib.Path, default=None, help="write the table as Markdown")
    args = parser.parse_args()

    sys.path.insert(0, str(REPO / "tests"))
    from test_render_cpu import MAX_DIFFERENCE, MEAN_DIFFERENCE, TEXTURES, random_poses

    import snaphover as sh

    gl = [b for b in ("osmesa", "egl") if b in sh.render.gl_backends()]
    if not gl:
        print("no OpenGL backend starts here: nothing to compare with")
        return 1
    camera = sh.Camera()
    lines = ["| texture | size | against | max | mean | share > 1 level |", "|---|---|---|---:|---:|---:|"]
    ok = True
    for name, ground in TEXTURES.items():
        cpu = sh.Renderer(camera, ground, backend="cpu")
        texture = ground.texture
        size = f"{texture.shape[0]} x {texture.shape[1]}" + (" RGB" if texture.ndim == 3 else "")
        for backend in gl:
            renderer = sh.Renderer(camera, ground, backend=backend)
            worst, total, over, count = 0, 0.0, 0, 0
            for position, euler in random_poses(ground, args.poses, seed=args.seed):
                for rgb in (False, True):
                    d = np.abs(cpu.render(position, euler, rgb=rgb).astype(np.int16)
                               - renderer.render(position, euler, rgb=rgb).astype(np.int16))
                    worst = max(worst, int(d.max()))
                    total += float(d.sum())
                    over += int((d > 1).sum())
                    count += d.size
            mean = total / count
            ok &= worst <= MAX_DIFFERENCE and mean <= MEAN_DIFFERENCE
            lines.append(f"| {name} | {size} | {backend} | {worst} | {mean:.4f} | {over / count:.1e} |")
            print(lines[-1], flush=True)
    text = "\n".join([
        page_header("The cpu backend against OpenGL", command_line()),
        f"{args.poses} random poses per texture (0.1-5 m, tilts up to 45 deg, any heading, over tile seams), "
        "each rendered gray and RGB; differences in gray levels over every value of every image. "
        f"Bounds: max <= {MAX_DIFFERENCE}, mean <= {MEAN_DIFFERENCE}.",
        "",
        *lines,
        "",
        f"All within the bounds: {'yes' if ok else 'NO'}.",
        "",
    ])
    if args.markdown is not None:
        write_page(args.markdown, text)
    print(f"all within the bounds: {ok}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
