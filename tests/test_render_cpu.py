"""The cpu backend against OpenGL, its determinism, threads and vector paths.

OpenGL (llvmpipe, through OSMesa and EGL) is the reference the cpu backend is held to: the same
mip pyramid byte for byte, and the same picture on random poses within the bounds the backend
promises (max |difference| <= 2 gray levels, mean <= 0.1; measured: at most 1 level, in well
under 1 % of the pixels). The geometry every backend must draw (markers against
``Camera.project``, the pinhole scale law, the mirrored tiling, bad input) is in
tests/test_render.py, which runs on the cpu backend always.
"""
from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest

import snaphover as sh
from snaphover import testing

GL = [b for b in ("osmesa", "egl") if b in sh.render.gl_backends()]
needs_gl = pytest.mark.skipif(not GL, reason="no OpenGL backend starts here")

# Bounds of the agreement with OpenGL (the backend's promise, not today's numbers).
MAX_DIFFERENCE = 2     # gray levels, any pixel
MEAN_DIFFERENCE = 0.1  # gray levels, mean over every pixel of every pose


def _gray(kind: str, size: int = 640, seed: int = 0) -> np.ndarray:
    return np.clip(np.round(testing.procedural_texture(kind, size=size, seed=seed)), 0, 255).astype(np.uint8)


def _textures():
    """Every kind of texture the tests use: the shipped grass, the procedural scenes, colour,
    tiles, a non-square texture whose levels turn odd, and hard-edged markers."""
    rng = np.random.default_rng(7)
    colour = np.stack([_gray("pink", 256, 1), _gray("band", 256, 2), _gray("blobs", 256, 3)], axis=-1)
    marker = np.pad(np.full((4, 4), 255, np.uint8), 1022)  # tests/test_render.py's marker map
    ramp = np.tile(np.arange(0, 256, 4, dtype=np.uint8), (64, 1))  # and its seam ramp
    noise = [rng.integers(0, 256, (16, 24), dtype=np.uint8) for _ in range(6)]  # and its tiles
    return {
        "grass": sh.Ground.default(),
        "pink": sh.Ground.from_image(_gray("pink")),
        "band": sh.Ground.from_image(_gray("band")),
        "blobs": sh.Ground.from_image(_gray("blobs")),
        "smooth": sh.Ground.from_image(_gray("smooth")),
        "shapes": sh.Ground.from_image(_gray("shapes")),
        "colour": sh.Ground.from_image(colour, metres_per_texel=0.004),
        "tiles": sh.Ground.from_tiles([_gray("pink", 64, k) for k in range(36)], grid=(6, 6)),
        "odd": sh.Ground.from_image(rng.integers(0, 256, (300, 212), dtype=np.uint8), metres_per_texel=0.003),
        "marker": sh.Ground.from_image(marker, metres_per_texel=0.0025),
        "ramp": sh.Ground.from_image(ramp, metres_per_texel=0.004),
        "noise tiles": sh.Ground.from_tiles(noise, grid=(2, 3), metres_per_texel=0.01),
    }


TEXTURES = _textures()


def random_poses(ground: sh.Ground, count: int, seed: int):
    """Heights 0.1-5 m, tilts up to 45 deg in any direction, any heading, over tile seams."""
    rng = np.random.default_rng(seed)
    tile_north, tile_east = ground.tile_size
    for _ in range(count):
        h = math.exp(rng.uniform(math.log(0.1), math.log(5.0)))
        tilt, azimuth = math.radians(45.0) * math.sqrt(rng.uniform()), rng.uniform(0, 2 * math.pi)
        # Near a corner of the tiling (a seam in both directions in view), anywhere up to 20 tiles out.
        north = tile_north * rng.integers(-20, 21) + rng.normal(0.0, 0.3 * h)
        east = tile_east * rng.integers(-20, 21) + rng.normal(0.0, 0.3 * h)
        yield (north, east, -h), (tilt * math.cos(azimuth), tilt * math.sin(azimuth), rng.uniform(-math.pi, math.pi))


@pytest.fixture(scope="module")
def camera():
    return sh.Camera()


@needs_gl
@pytest.mark.parametrize("name", list(TEXTURES))
def test_mip_pyramid_is_the_gl_one_byte_for_byte(camera, name):
    # Catches: another rounding of the 2 x 2 average ((a+b+c+d+2)/4 differs from llvmpipe's
    # nested rounding in 37 % of the texels of level 1), odd sides resampled differently, the
    # wrong number of levels.
    ground = TEXTURES[name]
    cpu = sh.Renderer(sh.Camera(16, 16), ground, backend="cpu").mip_levels()
    for backend in GL:
        reference = sh.Renderer(sh.Camera(16, 16), ground, backend=backend).mip_levels()
        assert [level.shape for level in cpu] == [level.shape for level in reference]
        for k, (a, b) in enumerate(zip(cpu, reference)):
            np.testing.assert_array_equal(a, b, err_msg=f"{backend} level {k}")


def test_mip_pyramid_by_hand():
    # Level sizes halve rounding down to 1 x 1; a 2 x 2 block's average is llvmpipe's
    # ((a + b + 1) // 2 + (c + d + 1) // 2 + 1) // 2; a constant texture stays constant.
    texture = np.array([[0, 1, 10, 10], [1, 1, 20, 21], [255, 0, 7, 7], [3, 4, 7, 8]], dtype=np.uint8)
    levels = sh.Renderer(sh.Camera(16, 16), sh.Ground.from_image(texture), backend="cpu").mip_levels()
    assert [level.shape for level in levels] == [(4, 4, 4), (2, 2, 4), (1, 1, 4)]
    by_hand = lambda a, b, c, d: ((a + b + 1) // 2 + (c + d + 1) // 2 + 1) // 2  # noqa: E731
    np.testing.assert_array_equal(levels[1][..., 0], [[by_hand(0, 1, 1, 1), by_hand(10, 10, 20, 21)],
                                                      [by_hand(255, 0, 3, 4), by_hand(7, 7, 7, 8)]])
    assert (levels[0][..., 3] == 255).all() and (levels[0][..., 0] == levels[0][..., 2]).all()
    flat = sh.Renderer(sh.Camera(16, 16), sh.Ground.from_image(np.full((37, 5), 77, np.uint8)), backend="cpu")
    assert [level.shape[:2] for level in flat.mip_levels()] == [(37, 5), (18, 2), (9, 1), (4, 1), (2, 1), (1, 1)]
    assert all((level[..., :3] == 77).all() for level in flat.mip_levels())


@needs_gl
@pytest.mark.parametrize("name", list(TEXTURES))
def test_cpu_draws_the_gl_picture_on_50_random_poses(camera, name):
    # Catches: a wrong level of detail (a true log2 instead of llvmpipe's piecewise-linear one
    # gives differences of 4-6 levels; the footprint from another pixel of the block, or the
    # isotropic rho as max |component|, shift the blend), the mirrored fold at the seams, a
    # transposed or flipped image, colour channels in another order, the horizon.
    ground = TEXTURES[name]
    cpu = sh.Renderer(camera, ground, backend="cpu")
    for backend in GL:
        gl = sh.Renderer(camera, ground, backend=backend)
        worst, total, over_one, pixels = 0, 0.0, 0, 0
        for position, euler in random_poses(ground, 50, seed=24):
            for rgb in (False, True):
                a = cpu.render(position, euler, rgb=rgb).astype(np.int16)
                b = gl.render(position, euler, rgb=rgb).astype(np.int16)
                difference = np.abs(a - b)
                worst = max(worst, int(difference.max()))
                total += float(difference.sum())
                over_one += int((difference > 1).sum())
                pixels += difference.size
        mean = total / pixels
        assert worst <= MAX_DIFFERENCE, f"{backend}: max {worst}"
        assert mean <= MEAN_DIFFERENCE, f"{backend}: mean {mean:.4f}"
        print(f"{name} vs {backend}: max {worst}, mean {mean:.5f}, share > 1 level {over_one / pixels:.2e}")


@needs_gl
def test_the_remaining_differences_are_single_levels_in_few_pixels():
    # What remains is rounding, not sampling: the cpu backend filters in float as llvmpipe does,
    # but llvmpipe fuses each lerp's multiply-add, scales texels by 1/255 and interpolates the
    # coordinates from its own plane equations, so a filtered value close to k + 1/2 can round
    # the other way. Such differences are one level, scattered, in under 1 % of the pixels.
    # Catches: anything systematic (a level of detail off, a seam texel, an edge row), which
    # gives differences of 2 and more or whole regions of 1s.
    camera = sh.Camera(200, 200)
    ground = sh.Ground.from_image(_gray("pink", 512, 5))
    cpu = sh.Renderer(camera, ground, backend="cpu")
    gl = sh.Renderer(camera, ground, backend=GL[0])
    differing = 0
    for position, euler in random_poses(ground, 30, seed=3):
        difference = cpu.render(position, euler).astype(int) - gl.render(position, euler).astype(int)
        assert set(np.unique(difference)) <= {-1, 0, 1}
        differing += int(np.count_nonzero(difference))
    assert differing <= 0.01 * 30 * camera.width * camera.height


@needs_gl
def test_hard_edges_differ_by_more_than_a_level_only_at_grazing_views():
    # A 0/255 checker is the worst case for coordinate rounding: a shift of a hundredth of a
    # texel across an edge is 2-3 gray levels. Up to 30 deg of tilt the backends agree within
    # one level; near 45 deg, at the far side of the image, llvmpipe's coordinates (interpolated
    # in float from its triangle setup) are off by about that much, and a few pixels in 10^4
    # differ by 2-3 levels. Catches: a sampling difference that is not rounding (those show at
    # every tilt), and the far-field difference growing.
    checker = np.kron((np.indices((8, 8)).sum(axis=0) % 2) * 255, np.ones((8, 8))).astype(np.uint8)
    ground = sh.Ground.from_image(checker, metres_per_texel=0.01)
    camera = sh.Camera()
    cpu = sh.Renderer(camera, ground, backend="cpu")
    gl = sh.Renderer(camera, ground, backend=GL[0])
    rng = np.random.default_rng(11)
    for max_tilt, worst_allowed, share_allowed in ((30.0, 1, 0.0), (45.0, 3, 1e-3)):
        worst, over_one, pixels = 0, 0, 0
        for _ in range(25):
            tilt, azimuth = math.radians(rng.uniform(0.8 * max_tilt, max_tilt)), rng.uniform(0, 2 * math.pi)
            euler = (tilt * math.cos(azimuth), tilt * math.sin(azimuth), rng.uniform(-math.pi, math.pi))
            position = (rng.uniform(-3, 3), rng.uniform(-3, 3), -math.exp(rng.uniform(math.log(0.1), math.log(5.0))))
            difference = np.abs(cpu.render(position, euler).astype(int) - gl.render(position, euler).astype(int))
            worst = max(worst, int(difference.max()))
            over_one += int((difference > 1).sum())
            pixels += difference.size
        assert worst <= worst_allowed, (max_tilt, worst)
        assert over_one <= share_allowed * pixels, (max_tilt, over_one / pixels)


def test_same_pose_same_bytes_for_every_thread_count(camera):
    # Catches: threads writing each other's rows, a row split that changes a block's level of
    # detail, uninitialised memory.
    ground = TEXTURES["colour"]
    poses = list(random_poses(ground, 6, seed=1))
    reference = [sh.Renderer(camera, ground, backend="cpu").render(p, e, rgb=True) for p, e in poses]
    for threads in (1, 2, 3, 7, 64):
        renderer = sh.Renderer(camera, ground, backend="cpu", threads=threads)
        assert renderer.threads == threads and f"{threads} thread" in renderer.gl_info["renderer"]
        for (p, e), expected in zip(poses, reference):
            np.testing.assert_array_equal(renderer.render(p, e, rgb=True), expected)
            np.testing.assert_array_equal(renderer.render(p, e, rgb=True), expected)  # and again


SIMD_SCRIPT = """
import sys, numpy as np, snaphover as sh
sys.path.insert(0, sys.argv[1])
from test_render_cpu import TEXTURES, random_poses
out = []
for name in ("grass", "colour", "odd"):
    ground = TEXTURES[name]
    r = sh.Renderer(sh.Camera(203, 157), ground, backend="cpu")
    for p, e in random_poses(ground, 8, seed=9):
        out.append(r.render(p, e, rgb=True))
np.save(sys.argv[2], np.stack(out))
print(r.gl_info["renderer"])
"""


def test_vector_and_scalar_paths_give_the_same_bytes(tmp_path):
    # Catches: the AVX2 path computing anything differently from the scalar one (a fused
    # multiply-add, another rounding, an odd image width's last pixels, a gathered index off by
    # one), which would make results depend on the CPU.
    here = os.path.dirname(__file__)
    outputs = []
    for simd in ("", "none"):
        path = tmp_path / f"simd{simd}.npy"
        env = dict(os.environ, SNAPHOVER_CPU_SIMD=simd)
        result = subprocess.run([sys.executable, "-c", SIMD_SCRIPT, here, str(path)], env=env, capture_output=True,
                                text=True, timeout=300)
        assert result.returncode == 0, result.stderr
        assert ("scalar" in result.stdout) == (simd == "none"), result.stdout
        outputs.append(np.load(path))
    np.testing.assert_array_equal(outputs[0], outputs[1])


def test_bad_thread_counts_are_refused(camera):
    for threads in (0, -1, 65):
        with pytest.raises(ValueError, match="threads must be in"):
            sh.Renderer(camera, sh.Ground.default(), backend="cpu", threads=threads)
    scenario = sh.scenarios.get("snapshot-2d", overrides={"duration": 0.1})
    with pytest.raises(ValueError, match="render.threads"):
        scenario.set("render.threads", 0).run()
    with pytest.raises(ValueError, match="render.threads"):
        scenario.set("render.threads", 1.5)


def test_render_threads_setting_gives_the_same_run():
    # Catches: the setting not reaching the renderer, or a thread count changing any pixel of a
    # closed-loop run (then telemetry would differ bit for bit).
    runs = [sh.scenarios.get("snapshot-2d", seed=2, overrides={"duration": 2.0, "render.backend": "cpu",
                                                                  "render.threads": n}).run() for n in (1, 2)]
    assert runs[1].config["gl"]["renderer"].endswith("2 threads)")
    for name in runs[0]:
        np.testing.assert_array_equal(runs[0][name], runs[1][name], err_msg=name)
