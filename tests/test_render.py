"""Renderer geometry against the pinhole model, texture tiling, gray conversion, bad input.

Expectations are independent of the renderer: Camera.project is checked against hand-derived
projections, and renders against marker positions, an explicit CPU ray cast of the mirrored
map, and the scale law of a pinhole camera (doubling the height halves the texture's scale).
"""
from __future__ import annotations

import math
import threading

import numpy as np
import pytest
from scipy import ndimage

import snaphover as sh
from snaphover import _core

F60 = 200.0 / math.tan(math.radians(30.0))  # focal length of the default camera, px

# Every renderer test runs on every backend of this build (CI builds both): a backend that is
# built but cannot start fails here rather than being skipped.
BACKENDS = list(_core.gl_backends_built())
GL_BACKENDS = [b for b in BACKENDS if b != "cpu"]


@pytest.fixture(scope="module", params=BACKENDS)
def backend(request):
    return request.param


@pytest.fixture(scope="module")
def camera():
    return sh.Camera()


@pytest.fixture(scope="module")
def grass_renderer(camera, backend):
    renderer = sh.Renderer(camera, sh.Ground.default(), backend=backend)
    assert renderer.backend == backend
    return renderer


# ----- Camera ------------------------------------------------------------------------------

def test_camera_intrinsics(camera):
    assert camera.shape == (400, 400)
    assert camera.focal_px == pytest.approx(F60, rel=1e-12)
    assert camera.principal_point == (200.0, 200.0)
    assert sh.Camera(640, 480, fov=np.pi / 2).focal_px == pytest.approx(320.0, rel=1e-12)


def test_project_level_camera_by_hand(camera):
    h = 1.5
    points = np.array([[0.0, 0.0, 0.0], [0.3, 0.0, 0.0], [0.0, 0.3, 0.0], [-0.2, -0.1, 0.0]])
    uv = camera.project(points, position=(0.0, 0.0, -h), euler=(0.0, 0.0, 0.0))
    expected = np.array([[200, 200], [200, 200 - F60 * 0.3 / h], [200 + F60 * 0.3 / h, 200],
                         [200 - F60 * 0.1 / h, 200 + F60 * 0.2 / h]])
    np.testing.assert_allclose(uv, expected, atol=1e-9)


def test_project_yaw_roll_pitch_by_hand(camera):
    h = 1.0
    # Yaw +90 deg: body forward = east, so a point east of the camera is straight up the image.
    uv = camera.project(np.array([[0.0, 0.2, 0.0]]), (0, 0, -h), (0, 0, math.pi / 2))
    np.testing.assert_allclose(uv, [[200, 200 - F60 * 0.2]], atol=1e-9)
    # Roll right by a: the optical axis swings left, so the nadir appears right by f tan(a).
    a = math.radians(10)
    uv = camera.project(np.array([[0.0, 0.0, 0.0]]), (0, 0, -h), (a, 0, 0))
    np.testing.assert_allclose(uv, [[200 + F60 * math.tan(a), 200]], atol=1e-9)
    # Pitch nose up by a: the axis swings forward, the nadir appears down the image by f tan(a).
    uv = camera.project(np.array([[0.0, 0.0, 0.0]]), (0, 0, -h), (0, a, 0))
    np.testing.assert_allclose(uv, [[200, 200 + F60 * math.tan(a)]], atol=1e-9)
    # A point above the camera is behind it: NaN.
    assert np.isnan(camera.project(np.array([[0.0, 0.0, -2.0]]), (0, 0, -h), (0, 0, 0))).all()


def test_camera_translation_moves_content_as_the_model_page_says(camera):
    """docs/model.md § Frames and signs: a body translation (dx_b, dy_b) at height h moves
    ground content by (+cols, +rows) = (-f dy_b / h, +f dx_b / h) for a level camera; yaw rotates
    it."""
    h, dx_b, dy_b, yaw = 0.9, 0.012, -0.007, 0.6
    points = np.array([[0.1, -0.2, 0.0], [-0.3, 0.25, 0.0]])
    start = np.array([1.0, 2.0, -h])
    move_ned = np.array([dx_b * math.cos(yaw) - dy_b * math.sin(yaw), dx_b * math.sin(yaw) + dy_b * math.cos(yaw), 0])
    before = camera.project(points, start, (0, 0, yaw))
    after = camera.project(points, start + move_ned, (0, 0, yaw))
    np.testing.assert_allclose(after - before, [[-F60 * dy_b / h, F60 * dx_b / h]] * 2, atol=1e-9)


def test_project_single_point(camera):
    uv = camera.project([0.3, 0.0, 0.0], (0, 0, -1.5), (0, 0, 0))
    assert uv.shape == (2,)
    np.testing.assert_allclose(uv, [200, 200 - F60 * 0.3 / 1.5], atol=1e-9)


def test_project_mounting_offset_and_rotation():
    # Camera 5 cm forward of the CG: the CG's nadir is 5 cm behind the optical axis.
    cam = sh.Camera(mount_offset=(0.05, 0.0, 0.0))
    uv = cam.project(np.array([[0.0, 0.0, 0.0]]), (0, 0, -1.0), (0, 0, 0))
    np.testing.assert_allclose(uv, [[200, 200 + F60 * 0.05]], atol=1e-9)
    # A camera mounted rolled by a on a level body sees what a rolled body sees.
    a = math.radians(7)
    pts = np.array([[0.1, -0.2, 0.0], [0.4, 0.3, 0.0]])
    np.testing.assert_allclose(sh.Camera(mount_euler=(a, 0, 0)).project(pts, (0, 0, -1), (0, 0, 0)),
                               sh.Camera().project(pts, (0, 0, -1), (a, 0, 0)), atol=1e-9)


# ----- Renderer geometry -------------------------------------------------------------------

def _marker_ground():
    """Black 2048 x 2048 map, 2.5 mm texels, with a 4 x 4 white block at texels 1024..1027.

    Its mirrored copies are 5 m away, out of every view of the test."""
    texture = np.zeros((2048, 2048), np.uint8)
    texture[1024:1028, 1024:1028] = 255
    mpt = 0.0025
    centre = np.array([-1026 * mpt, 1026 * mpt, 0.0])  # block centre: x south-negative, y east
    return sh.Ground.from_image(texture, metres_per_texel=mpt), centre, 4 * mpt


def test_marker_lands_where_project_says(camera, backend):
    ground, marker, size = _marker_ground()
    renderer = sh.Renderer(camera, ground, backend=backend)
    rng = np.random.default_rng(20240601)
    errors = []
    for _ in range(20):
        h = rng.uniform(0.3, 2.0)
        euler = (math.radians(rng.uniform(-15, 15)), math.radians(rng.uniform(-15, 15)),
                 rng.uniform(-math.pi, math.pi))
        while True:  # put the marker somewhere inside the central 70 % of the image
            position = np.array([*(marker[:2] + rng.uniform(-0.4, 0.4, 2) * h), -h])
            uv = camera.project(marker[None], position, euler)[0]
            if np.all(np.abs(uv - 200) < 140):
                break
        image = renderer.render(position=position, euler=euler).astype(float)
        radius = int(math.ceil(1.5 * F60 * size / h)) + 4
        c0, r0 = int(uv[0]), int(uv[1])
        window = image[r0 - radius:r0 + radius + 1, c0 - radius:c0 + radius + 1]
        rows, cols = np.mgrid[r0 - radius:r0 + radius + 1, c0 - radius:c0 + radius + 1]
        assert window.sum() > 255 * 2, f"marker missing near {uv} at h={h:.2f}"
        # The image elsewhere is black: the marker is all there is in the window.
        assert image.sum() == pytest.approx(window.sum(), rel=1e-9)
        centroid = np.array([(cols * window).sum(), (rows * window).sum()]) / window.sum() + 0.5
        errors.append(np.linalg.norm(centroid - uv))
    print("marker error px: max %.3f mean %.3f" % (max(errors), np.mean(errors)))
    assert max(errors) < 0.5, errors


def _scale_between(fine: np.ndarray, coarse: np.ndarray, factors: np.ndarray) -> float:
    """Factor k such that coarse(p) best matches fine(c + k (p - c)) on coarse's centre."""
    smooth = ndimage.gaussian_filter(fine.astype(float), 1.0)
    rows, cols = np.mgrid[120:280, 120:280] + 0.5
    target = coarse[120:280, 120:280].astype(float).ravel()
    target = (target - target.mean()) / target.std()
    scores = []
    for k in factors:
        sample = ndimage.map_coordinates(smooth, [200 + k * (rows - 200) - 0.5, 200 + k * (cols - 200) - 0.5],
                                         order=1).ravel()
        scores.append(np.mean((sample - sample.mean()) / sample.std() * target))
    i = int(np.argmax(scores))
    assert 0 < i < len(factors) - 1, "scale peak at the edge of the search range"
    y0, y1, y2 = scores[i - 1], scores[i], scores[i + 1]
    return float(factors[i] + 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2) * (factors[1] - factors[0]))


def test_doubling_height_halves_texture_scale(grass_renderer):
    position = np.array([0.37, -0.81, 0.0])
    fine = grass_renderer.render(position=position + (0, 0, -0.4), euler=(0, 0, 0.3))
    coarse = grass_renderer.render(position=position + (0, 0, -0.8), euler=(0, 0, 0.3))
    k = _scale_between(fine, coarse, np.linspace(1.6, 2.4, 41))
    assert k == pytest.approx(2.0, abs=0.02)
    # And the same measure of two equal heights gives 1 (the measurement itself is sound).
    assert _scale_between(fine, fine, np.linspace(0.8, 1.2, 41)) == pytest.approx(1.0, abs=0.01)


def _ray_cast_mirrored_map(camera, texture: np.ndarray, mpt: float, position, euler) -> np.ndarray:
    """CPU reference: bilinear sample of an explicitly mirrored mosaic at each pixel centre."""
    hgt, wid = texture.shape
    # Texel indices -hgt .. 3 hgt - 1 (and likewise east): the mirror period 2 hgt plus a margin.
    mosaic = np.pad(texture.astype(float), ((hgt, hgt), (wid, wid)), mode="symmetric")
    rows, cols = np.mgrid[0:camera.height, 0:camera.width] + 0.5
    f = camera.focal_px
    col0, row0 = camera.principal_point
    rays_cam = np.stack([row0 - rows, cols - col0, np.full_like(rows, f)], axis=-1)
    roll, pitch, yaw = euler
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    r = np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                  [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                  [-sp, cp * sr, cp * cr]])
    rays = rays_cam @ r.T
    t = -position[2] / rays[..., 2]
    x = position[0] + t * rays[..., 0]
    y = position[1] + t * rays[..., 1]
    tex_row = np.mod(-x / mpt - 0.5, 2 * hgt) + hgt  # texel centres at integer coordinates
    tex_col = np.mod(y / mpt - 0.5, 2 * wid) + wid
    return ndimage.map_coordinates(mosaic, [tex_row, tex_col], order=1, mode="nearest")


@pytest.mark.parametrize("position, euler", [
    ((0.0, 0.0, -0.3), (0.0, 0.0, 0.0)),                       # over the four-tile corner at the origin
    ((-1.024, 1.024, -0.3), (0.0, 0.0, 0.4)),                  # the diagonally opposite corner, yawed
    ((-0.05, 0.08, -0.32), (0.12, -0.2, 2.0)),                 # tilted
])
def test_render_matches_ray_cast_of_mirrored_map(camera, grass_renderer, position, euler):
    """Magnified view (texel > pixel footprint, so GL samples bilinearly) across tile borders."""
    texture = sh.Ground.default().texture
    reference = _ray_cast_mirrored_map(camera, texture, 0.002, position, euler)
    image = grass_renderer.render(position=position, euler=euler).astype(float)
    diff = np.abs(image - reference)
    assert np.percentile(diff, 99.9) <= 2.0 and diff.mean() < 0.5, (diff.max(), diff.mean())


def test_mipmaps_reduce_aliasing_at_height(camera, grass_renderer):
    """At 3 m a pixel spans 4.3 texels: the render must be close to a 4 x 4 supersampled ray
    cast, and much closer than a single bilinear sample per pixel (which aliases)."""
    position, euler = (0.31, -0.42, -3.0), (0.05, -0.08, 0.7)
    texture = sh.Ground.default().texture
    fine = sh.Camera(1600, 1600)
    reference = _ray_cast_mirrored_map(fine, texture, 0.002, position, euler).reshape(400, 4, 400, 4).mean(axis=(1, 3))
    point_sampled = _ray_cast_mirrored_map(camera, texture, 0.002, position, euler)
    image = grass_renderer.render(position=position, euler=euler).astype(float)
    rms_render = np.sqrt(np.mean((image - reference) ** 2))
    rms_point = np.sqrt(np.mean((point_sampled - reference) ** 2))
    assert rms_render < 0.65 * rms_point, (rms_render, rms_point)
    print(f"rms vs supersampled: render {rms_render:.2f}, point-sampled {rms_point:.2f}")


def test_no_seam_at_tile_borders(camera, backend):
    """A ramp texture mirrored into a triangle wave: continuous, so no step at the borders."""
    ramp = np.tile(np.arange(0, 256, 4, dtype=np.uint8), (64, 1))  # 64 x 64, 0..252 east
    mpt = 0.004
    renderer = sh.Renderer(camera, sh.Ground.from_image(ramp, metres_per_texel=mpt), backend=backend)
    # Level camera at 0.5 m over the border y = 64 texels: 1 px = 0.36 mm, 4 gray levels per texel.
    image = renderer.render(position=(-0.1, 64 * mpt, -0.5), euler=(0, 0, 0)).astype(int)
    steps = np.abs(np.diff(image, axis=1))
    slope = 4 * (0.5 / F60) / mpt  # gray levels per pixel of the ramp
    assert steps.max() <= math.ceil(slope) + 1
    # The border itself (col 200) is the ramp's peak: values rise on the left, fall on the right.
    assert image[:, 190].mean() < image[:, 200].mean() > image[:, 210].mean()
    assert image[:, 200].mean() > 240


def test_gray_is_exact_channel_average(camera, backend):
    rng = np.random.default_rng(5)
    colour = ndimage.gaussian_filter(rng.integers(0, 256, (256, 256, 3)).astype(float), (2, 2, 0))
    colour = np.clip((colour - colour.mean()) * 6 + 128, 0, 255).astype(np.uint8)
    renderer = sh.Renderer(camera, sh.Ground.from_image(colour), backend=backend)
    pose = dict(position=(0.1, 0.2, -0.7), euler=(0.1, -0.05, 0.3))
    rgb = renderer.render(rgb=True, **pose)
    gray = renderer.render(**pose)
    assert rgb.shape == (400, 400, 3) and gray.shape == (400, 400)
    assert rgb.std(axis=2).mean() > 10  # the channels really differ
    np.testing.assert_array_equal(gray, (rgb.astype(int).sum(axis=2) + 1) // 3)
    assert np.abs(gray - rgb.mean(axis=2)).max() <= 1 / 3 + 1e-12


def test_gray_texture_renders_equal_channels(camera, grass_renderer):
    rgb = grass_renderer.render(position=(0, 0, -1), euler=(0, 0, 0), rgb=True)
    assert (rgb[..., 0] == rgb[..., 1]).all() and (rgb[..., 1] == rgb[..., 2]).all()


def test_horizon_view_is_black_above_the_horizon(camera, grass_renderer):
    pitch = math.radians(80)  # nose up 80 deg: the horizon is 10 deg above the image centre
    image = grass_renderer.render(position=(0, 0, -1), euler=(0, pitch, 0))
    horizon_row = 200 - F60 * math.tan(math.radians(10))
    assert (image[: int(horizon_row) - 1] == 0).all()
    assert (image[int(horizon_row) + 30:] > 0).mean() > 0.99


def test_from_tiles_lays_a_row_major_grid(camera, backend):
    rng = np.random.default_rng(1)
    tiles = [rng.integers(0, 256, (16, 24), dtype=np.uint8) for _ in range(6)]
    ground = sh.Ground.from_tiles(tiles, grid=(2, 3), metres_per_texel=0.01)
    expected = np.block([tiles[0:3], tiles[3:6]])
    np.testing.assert_array_equal(ground.texture, expected)
    assert ground.tile_size == pytest.approx((0.32, 0.72))
    np.testing.assert_array_equal(sh.Ground.from_tiles(np.stack(tiles), grid=(2, 3)).texture, expected)
    a = sh.Renderer(camera, ground, backend=backend).render((0.1, 0.2, -1), (0, 0, 0))
    b = sh.Renderer(camera, sh.Ground.from_image(expected, 0.01), backend=backend).render((0.1, 0.2, -1), (0, 0, 0))
    np.testing.assert_array_equal(a, b)


def test_default_ground_is_the_shipped_grass():
    ground = sh.Ground.default()
    np.testing.assert_array_equal(sh.Ground.from_image(sh.render.default_texture_path()).texture, ground.texture)
    np.testing.assert_array_equal(sh.Ground.from_image(str(sh.render.default_texture_path())).texture, ground.texture)
    assert ground.texture.shape == (512, 512) and ground.metres_per_texel == 0.002
    assert ground.texture.std() > 20


# ----- Buffers, threads, several renderers --------------------------------------------------

def test_out_is_filled_and_returned(grass_renderer):
    out = np.zeros((400, 400), np.uint8)
    result = grass_renderer.render(position=(0, 0, -1), euler=(0, 0, 0), out=out)
    assert result is out
    np.testing.assert_array_equal(out, grass_renderer.render(position=(0, 0, -1), euler=(0, 0, 0)))
    out3 = np.zeros((400, 400, 3), np.uint8)
    assert grass_renderer.render((0, 0, -1), (0, 0, 0), out=out3, rgb=True) is out3


def test_several_renderers_and_threads(camera, backend):
    small = sh.Camera(160, 120, fov=np.radians(70.0))
    grass = sh.Ground.default()
    renderers = [sh.Renderer(camera, grass, backend=backend), sh.Renderer(small, grass, backend=backend),
                 sh.Renderer(camera, sh.Ground.from_image(np.flipud(grass.texture).copy()), backend=backend)]
    poses = [((0.01 * k, -0.02 * k, -0.5 - 0.05 * k), (0.01 * k, -0.01 * k, 0.1 * k)) for k in range(8)]
    serial = [[r.render(p, e) for p, e in poses] for r in renderers]
    assert not np.array_equal(serial[0][0], serial[2][0])
    results = {}

    def work(i, r):
        results[i] = [r.render(p, e) for p, e in poses * 3]

    # Two threads share renderer 0 (calls are serialised), one each for the others.
    threads = [threading.Thread(target=work, args=(i, renderers[j])) for i, j in enumerate([0, 0, 1, 2])]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i, j in enumerate([0, 0, 1, 2]):
        for k, image in enumerate(results[i]):
            np.testing.assert_array_equal(image, serial[j][k % len(poses)])


# ----- Bad input ------------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, words", [
    (dict(width=0), "width"), (dict(height=-3), "-3"), (dict(fov=0.0), "fov"),
    (dict(fov=np.pi), "180 deg"), (dict(fov=float("nan")), "nan"),
    (dict(mount_offset=(0, float("nan"), 0)), "mount_offset"), (dict(mount_euler=(1, 2)), "mount_euler"),
])
def test_bad_camera(kwargs, words):
    with pytest.raises(ValueError, match=words):
        sh.Camera(**kwargs)


def test_camera_fov_is_in_radians_like_the_closed_loop():
    # One unit for one setting: Camera(fov=) and ClosedLoopConfig.camera_fov are radians with
    # the same limits (1 to 150 deg); the old degrees keyword is gone.
    assert sh.Camera(fov=np.radians(60.0)).focal_px == pytest.approx(200.0 / np.tan(np.radians(30.0)))
    assert sh.Camera().fov == pytest.approx(_core.ClosedLoopConfig().camera_fov)
    with pytest.raises(TypeError):
        sh.Camera(fov_deg=60.0)
    for bad in (0.0, np.pi):
        with pytest.raises(ValueError, match="fov"):
            sh.Camera(fov=bad)


@pytest.mark.parametrize("image, mpt, words", [
    (np.zeros((0, 10), np.uint8), 0.002, "empty"),
    (np.zeros((8, 8), np.float64), 0.002, "float64"),
    (np.zeros((8, 8), np.uint16), 0.002, "uint16"),
    (np.zeros((8, 8, 2), np.uint8), 0.002, r"\(8, 8, 2\)"),
    (np.zeros(8, np.uint8), 0.002, r"\(8,\)"),
    (np.zeros((8, 8), np.uint8), -0.001, "-0.001"),
    (np.zeros((8, 8), np.uint8), 0.0, "metres_per_texel"),
    ("/nonexistent/texture.png", 0.002, "nonexistent"),
    ([[1, 2], [3, 4]], 0.002, "list"),
])
def test_bad_ground(image, mpt, words):
    with pytest.raises(ValueError, match=words):
        sh.Ground.from_image(image, metres_per_texel=mpt)


def test_bad_tiles():
    tile = np.zeros((4, 4), np.uint8)
    with pytest.raises(ValueError, match="36 tiles, got 2"):
        sh.Ground.from_tiles([tile, tile])
    with pytest.raises(ValueError, match="needs 4294967297 tiles, got 2"):   # (counted without wrapping)
        sh.Ground.from_tiles([tile, tile], grid=(641, 6700417))
    with pytest.raises(ValueError, match="tile 1"):
        sh.Ground.from_tiles([tile, np.zeros((4, 5), np.uint8)], grid=(1, 2))
    with pytest.raises(ValueError, match="empty"):
        sh.Ground.from_tiles([])


@pytest.mark.parametrize("position, euler, words", [
    ((0, 0, 0.0), (0, 0, 0), "z = 0"), ((0, 0, 0.5), (0, 0, 0), "0.5"),
    ((0, float("nan"), -1), (0, 0, 0), "position"), ((0, 0, -1), (0, float("inf"), 0), "euler"),
    ((0, 0), (0, 0, 0), "position"),
])
def test_bad_pose(grass_renderer, position, euler, words):
    with pytest.raises(ValueError, match=words):
        grass_renderer.render(position=position, euler=euler)


@pytest.mark.parametrize("out, rgb, words", [
    (np.zeros((400, 400), np.float32), False, "float32"),
    (np.zeros((400, 399), np.uint8), False, r"\(400, 399\)"),
    (np.zeros((400, 400), np.uint8), True, r"\(400, 400, 3\)"),
    (np.zeros((400, 800), np.uint8)[:, ::2], False, "contiguous"),
])
def test_bad_out(grass_renderer, out, rgb, words):
    with pytest.raises(ValueError, match=words):
        grass_renderer.render(position=(0, 0, -1), euler=(0, 0, 0), out=out, rgb=rgb)


def test_bad_project_points(camera):
    with pytest.raises(ValueError, match=r"\(4, 2\)"):
        camera.project(np.zeros((4, 2)), (0, 0, -1), (0, 0, 0))


def test_render_releases_the_gil(backend):
    """While one thread is inside a long render, Python code in another thread keeps running.

    The switch interval is raised to 1 s so that the interpreter never preempts the rendering
    thread during the ~0.1 s call: the main thread can only run meanwhile if render() itself
    released the GIL."""
    import sys

    big = sh.Renderer(sh.Camera(2000, 2000), sh.Ground.default(), backend=backend)
    big.render((0, 0, -1), (0, 0, 0))  # compile the shaders outside the measurement
    started = threading.Event()

    def work():
        started.set()
        big.render((0, 0, -1), (0, 0, 0.1))

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1.0)
    try:
        thread = threading.Thread(target=work)
        thread.start()
        started.wait()
        spins = 0
        while thread.is_alive():
            spins += 1
        thread.join()
    finally:
        sys.setswitchinterval(interval)
    assert spins > 1000


@pytest.mark.skipif("osmesa" not in BACKENDS, reason="OSMesa not in this build")
def test_context_failure_names_library_and_package(tmp_path):
    """Mesa's OSMesa crashes on an unknown GALLIUM_DRIVER; the renderer refuses it with an
    install hint. (The EGL backend's failures: tests/test_gl_backends.py.)"""
    import os
    import subprocess
    import sys

    code = "import snaphover as sh\nsh.Renderer(sh.Camera(8, 8), sh.Ground.from_image(__import__('numpy').zeros((4, 4), 'uint8')))"
    result = subprocess.run([sys.executable, "-c", code], env=dict(os.environ, GALLIUM_DRIVER="no_such_driver", SNAPHOVER_GL="osmesa"),
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 1, result.stderr  # an exception, not a segfault
    assert "RuntimeError" in result.stderr
    for words in ("no_such_driver", "libOSMesa", "libosmesa6"):
        assert words in result.stderr


def test_colour_image_file_keeps_rgb_order(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rng = np.random.default_rng(2)
    colour = rng.integers(0, 256, (12, 20, 3), dtype=np.uint8)
    path = tmp_path / "colour.png"
    plt.imsave(path, colour)  # an RGBA PNG with opaque alpha
    np.testing.assert_array_equal(sh.Ground.from_image(path).texture, colour)


FORK_SCRIPT = """
import os, sys, numpy as np, snaphover as sh
r = sh.Renderer(sh.Camera(64, 64), sh.Ground.default())
a = r.render((0, 0, -1), (0, 0, 0))
pid = os.fork()
if pid == 0:
    for make in (lambda: r.render((0, 0, -1), (0, 0, 0)),
                 lambda: sh.Renderer(sh.Camera(64, 64), sh.Ground.default()).render((0, 0, -1), (0, 0, 0))):
        try:
            print("rendered", np.array_equal(a, make()), flush=True)
        except RuntimeError as e:
            print("refused", "worker process" in str(e), flush=True)
    del r
    os._exit(0)
os.waitpid(pid, 0)
print("parent", np.array_equal(a, r.render((0, 0, -1), (0, 0, 0))))
"""


@pytest.mark.skipif(not hasattr(__import__("os"), "fork"), reason="needs fork()")
@pytest.mark.parametrize("threads, child", [("2", "refused True"), ("0", "rendered True")])
@pytest.mark.parametrize("backend", GL_BACKENDS)
def test_forked_child_gets_an_error_not_a_hang(threads, child, backend):
    """llvmpipe's rasteriser threads stay in the parent: a child must refuse to render (with
    threads) instead of waiting forever; without threads it renders the same image."""
    import os
    import subprocess
    import sys

    result = subprocess.run([sys.executable, "-c", FORK_SCRIPT], env=dict(os.environ, LP_NUM_THREADS=threads, SNAPHOVER_GL=backend),
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split("\n")[:3] == [child, child, "parent True"], result.stdout


THREADS_SCRIPT = """
import os, snaphover as sh
sh.Renderer(sh.Camera(32, 32), sh.Ground.default()).render((0, 0, -1), (0, 0, 0))
names = [open(f"/proc/self/task/{t}/comm").read().strip() for t in os.listdir("/proc/self/task")]
print(sum(n.startswith("llvmpipe") for n in names))
"""


@pytest.mark.skipif(not __import__("os").path.isdir("/proc/self/task"), reason="needs Linux /proc")
@pytest.mark.parametrize("setting", [None, "1", "0"])
@pytest.mark.parametrize("backend", GL_BACKENDS)
def test_rasteriser_threads_default_two_per_cpu_unless_set(setting, backend):
    """Unset, snaphover asks llvmpipe for two rasteriser threads per CPU (the closed loop's
    vision shares the CPUs with them); a user's LP_NUM_THREADS is kept."""
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "LP_NUM_THREADS"}
    env["SNAPHOVER_GL"] = backend
    if setting is not None:
        env["LP_NUM_THREADS"] = setting
    result = subprocess.run([sys.executable, "-c", THREADS_SCRIPT], env=env, capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr
    cpus = os.cpu_count() or 1
    expected = int(setting) if setting is not None else (min(2 * cpus, 16) if cpus >= 2 else cpus)
    assert int(result.stdout.split()[-1]) == expected


@pytest.mark.skipif(not hasattr(__import__("os"), "fork"), reason="needs fork()")
def test_cpu_backend_renders_in_a_forked_child():
    # Catches: the cpu backend keeping threads across frames (they would not exist in a child).
    import os
    import subprocess
    import sys

    script = FORK_SCRIPT.replace("sh.Ground.default())", "sh.Ground.default(), threads=2)")
    result = subprocess.run([sys.executable, "-c", script], env=dict(os.environ, SNAPHOVER_GL="cpu"),
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split("\n")[:3] == ["rendered True", "rendered True", "parent True"], result.stdout
