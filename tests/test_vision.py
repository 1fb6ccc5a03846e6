"""I2A engine: sub-pixel shifts of real and procedural textures, the paper mode's theoretical
bias on a sinusoid, loom of a known scaling, bad input, determinism.

Every expected value comes from an independent construction: images are displaced by the
bilinear warp written below in NumPy (not the C++ warp), sinusoids are evaluated analytically,
and the paper-mode bias is Srinivasan's closed form x_hat = D sin(k s) / sin(k D).
"""
from __future__ import annotations

import importlib.resources

import numpy as np
import pytest

import snaphover as sh
from snaphover.testing import procedural_texture

N = 400  # image size used throughout (the paper's camera)


def shifted(texture: np.ndarray, dx: float, dy: float, scale: float = 1.0, n: int = N) -> np.ndarray:
    """Window of `texture` (centred) with content displaced by (dx, dy) px, magnified by
    `scale` about the window centre: out(r, c) = texture(c0 + (c - c0 - dx) / scale, ...)."""
    rows, cols = texture.shape
    top, left = (rows - n) // 2, (cols - n) // 2
    c0 = 0.5 * (n - 1)
    y = top + c0 + (np.arange(n)[:, None] - c0 - dy) / scale
    x = left + c0 + (np.arange(n)[None, :] - c0 - dx) / scale
    yi, xi = np.floor(y).astype(int), np.floor(x).astype(int)
    fy, fx = y - yi, x - xi
    t = texture
    top_row = (1 - fx) * t[yi, xi] + fx * t[yi, xi + 1]
    bottom_row = (1 - fx) * t[yi + 1, xi] + fx * t[yi + 1, xi + 1]
    return (1 - fy) * top_row + fy * bottom_row


def as_uint8(image: np.ndarray) -> np.ndarray:
    return np.clip(np.round(image), 0, 255).astype(np.uint8)


def grass() -> np.ndarray:
    from PIL import Image  # matplotlib's dependency

    path = importlib.resources.files("snaphover") / "data" / "grass.png"
    with importlib.resources.as_file(path) as p:
        image = np.asarray(Image.open(p).convert("L"), dtype=float)
    return np.pad(image, 200, mode="symmetric")  # room for 70 px shifts of a 400 px window


TEXTURES = {
    "grass": grass,
    "pink": lambda: procedural_texture("pink", 720, seed=11),
    "brown": lambda: procedural_texture("brown", 720, seed=12),
    "band": lambda: procedural_texture("band", 720, seed=13),
    "blobs": lambda: procedural_texture("blobs", 720, seed=14),
}


@pytest.fixture(scope="module", params=sorted(TEXTURES))
def texture(request) -> np.ndarray:
    return TEXTURES[request.param]()


@pytest.fixture(scope="module")
def accurate() -> sh.I2A:
    return sh.I2A.accurate()


@pytest.fixture(scope="module")
def paper() -> sh.I2A:
    return sh.I2A.paper()


def random_shifts(limit: float, n: int, seed: int):
    rng = np.random.default_rng(seed)
    angle = rng.uniform(0, 2 * np.pi, n)
    radius = limit * np.sqrt(rng.uniform(0.01, 1.0, n))
    return np.c_[radius * np.cos(angle), radius * np.sin(angle)]


# ------------------------------------------------------------------------------------------------
# Accuracy


@pytest.mark.parametrize("limit, tolerance", [(16.0, 0.05), (70.0, 0.1)])
def test_accurate_mode_recovers_subpixel_shifts(texture, accurate, limit, tolerance):
    reference = accurate.prepare(as_uint8(shifted(texture, 0.0, 0.0)))
    errors = []
    for dx, dy in random_shifts(limit, 8, seed=int(limit)):
        shift = accurate.translation(reference, as_uint8(shifted(texture, dx, dy)))
        assert shift.valid
        errors.append(np.hypot(shift.dx - dx, shift.dy - dy))
    assert max(errors) <= tolerance, errors


def test_accurate_mode_on_float_images_and_axis_signs(accurate):
    texture = TEXTURES["pink"]()
    reference = shifted(texture, 0.0, 0.0)
    for dx, dy in [(0.25, 0.0), (0.0, 0.25), (-3.6, 0.0), (0.0, -3.6), (12.3, -7.7)]:
        shift = accurate.translation(reference, shifted(texture, dx, dy))
        assert shift.dx == pytest.approx(dx, abs=0.02)
        assert shift.dy == pytest.approx(dy, abs=0.02)


def test_content_moving_right_and_down_is_positive(accurate, paper):
    texture = TEXTURES["blobs"]()
    ref = as_uint8(shifted(texture, 0, 0))
    # Integer shift by slicing: content at column c appears at column c + 5, row r at r + 3.
    big = as_uint8(shifted(texture, 0, 0, n=N + 20))
    cur = big[10 - 3:10 - 3 + N, 10 - 5:10 - 5 + N]
    ref = big[10:10 + N, 10:10 + N]
    for i2a in (accurate, paper):
        dx, dy = i2a.translation(ref, cur)
        assert dx > 4 and dy > 2
    dx, dy = accurate.translation(ref, cur)
    assert (dx, dy) == pytest.approx((5.0, 3.0), abs=0.02)


def test_zero_shift_gives_exactly_zero(texture, accurate, paper):
    image = as_uint8(shifted(texture, 0.0, 0.0))
    for i2a in (accurate, paper):
        shift = i2a.translation(image, image.copy())
        assert shift.valid and shift.dx == 0.0 and shift.dy == 0.0
        field = i2a.flow_field(image, image)
        assert field.count_valid() > 0
        assert np.all(field.u[field.valid] == 0.0) and np.all(field.v[field.valid] == 0.0)


def test_guess_does_not_change_the_answer_only_the_work(accurate):
    texture = TEXTURES["grass"]()
    ref = accurate.prepare(as_uint8(shifted(texture, 0, 0)))
    cur = accurate.prepare(as_uint8(shifted(texture, 31.4, -8.2)))
    cold = accurate.translation(ref, cur)
    warm = accurate.translation(ref, cur, guess=(31.0, -8.0))
    assert warm.dx == pytest.approx(cold.dx, abs=0.01) and warm.dy == pytest.approx(cold.dy, abs=0.01)
    # A guess far from the truth is recovered by the coarse search around it.
    assert accurate.translation(ref, cur, guess=(60.0, 10.0)).dx == pytest.approx(31.4, abs=0.05)


def test_warm_translation_from_level_2_lands_where_the_search_from_zero_does(accurate):
    # translation_from: the closed loop's frame-to-frame flow, started from the last frame's
    # flow at pyramid level 2 without the coarse search. From a guess a few px off it reaches
    # the same fixed point as the registration from zero (the same fine iterations; what is
    # left is the tolerance's residue), in fewer iterations. Catches: the guess taken in the
    # wrong level's px, a start level that skips the fine image, a warm start that is not one.
    texture = TEXTURES["grass"]()
    core = accurate.core
    ref = accurate.prepare(as_uint8(shifted(texture, 0, 0)))
    for truth, guess in (((3.3, -1.7), (3.0, -1.0)), ((14.2, 0.6), (11.0, 2.5)), ((-0.4, 0.2), (0.0, 0.0))):
        cur = accurate.prepare(as_uint8(shifted(texture, *truth)))
        cold = core.translation(ref, cur)
        warm = core.translation_from(ref, cur, guess, 2)
        assert warm.valid and cold.valid
        assert np.hypot(warm.dx - cold.dx, warm.dy - cold.dy) < 0.003
        assert np.hypot(warm.dx - truth[0], warm.dy - truth[1]) < 0.05
        assert warm.iterations < cold.iterations
    with pytest.raises(ValueError, match="start_level"):
        core.translation_from(ref, cur, (0.0, 0.0), -1)


def test_tracker_motion_moves_the_warm_start_not_the_answer():
    # SnapshotTracker.match(motion=): the content's motion since the last match (the loop passes
    # the frame-to-frame flow) moves the warm start, which saves iterations (a cost measured by
    # benchmarks, not here). With it, without it (NaN), or with a wrong one (6 px off) the
    # tracked similarity lands on the same fit within the tolerance's residue, still trusted.
    # Catches: a motion that enters the answer (added to the fit instead of its start) or the
    # check. Checked by hand: a motion of twice, or minus, 9.8 px a frame still tracks to 0.006 px
    # (level 2 captures that far), so the sign itself cannot be seen in the answer.
    texture = TEXTURES["pink"]()
    params = sh.I2A.accurate().params
    lock = sh.vision.LockParams()
    prep = sh.I2A.accurate().prepare
    frames = [prep(as_uint8(similar(texture, 1.5 * k, -0.8 * k, 0.004 * k, np.radians(0.1 * k))))
              for k in range(8)]
    fits = {}
    for name in ("none", "flow", "wrong"):
        tracker = sh._core.SnapshotTracker(params, lock, True)
        tracker.capture(frames[0])
        out = []
        for k in range(1, len(frames)):
            motion = {"none": (np.nan, np.nan), "flow": (1.5, -0.8), "wrong": (7.5, -0.8)}[name]
            m = tracker.match(frames[k], motion=motion)
            assert m.state == sh.vision.LockState.tracking
            out.append((m.fit.dx, m.fit.dy, m.fit.scale, m.fit.rotation))
        fits[name] = np.array(out)
    truth = np.array([(1.5 * k, -0.8 * k) for k in range(1, len(frames))])
    assert np.abs(fits["none"][:, :2] - truth).max() < 0.05
    for name in ("flow", "wrong"):
        assert np.abs(fits[name][:, :2] - fits["none"][:, :2]).max() < 0.01
        assert np.abs(fits[name][:, 2] - fits["none"][:, 2]).max() < 1e-4


def numpy_i2a(ref: np.ndarray, cur: np.ndarray, N: int, D: int, P: int):
    """The paper's single-step I2A (docs/model.md § I2A: the paper's single step and
    coarse-to-fine) written out in NumPy: boxcar prefilter, shifted references, patch sums,
    2x2 solve at every pixel where the patch fits. Returns u, v and the patch centres x, y."""
    def box(image, n):  # 'valid' n x n box sum
        c = np.pad(np.cumsum(np.cumsum(image, 0), 1), ((1, 0), (1, 0)))
        return c[n:, n:] - c[:-n, n:] - c[n:, :-n] + c[:-n, :-n]
    f0 = box(ref.astype(float), N) / N ** 2
    f = box(cur.astype(float), N) / N ** 2
    H, W = f0.shape
    g1 = f0[D:H - D, 0:W - 2 * D] - f0[D:H - D, 2 * D:W]  # f2 - f1 = f0(x - D) - f0(x + D)
    g2 = f0[0:H - 2 * D, D:W - D] - f0[2 * D:H, D:W - D]  # f4 - f3
    e = f[D:H - D, D:W - D] - f0[D:H - D, D:W - D]
    A, B, E, C, F = (box(q, P) for q in (g1 * g1, g1 * g2, g2 * g2, e * g1, e * g2))
    det = A * E - B * B
    u = 2 * D * (C * E - F * B) / det
    v = 2 * D * (A * F - B * C) / det
    j = np.arange(u.shape[1])
    i = np.arange(u.shape[0])
    x = D + j + (P - 1) / 2 + N / 2  # filtered index k is centred at image coordinate k + N/2
    y = D + i + (P - 1) / 2 + N / 2
    return u, v, x, y


@pytest.mark.parametrize("settings", [dict(prefilter=32, patch=128, shift=32),
                                      dict(prefilter=8, patch=48, shift=6),
                                      dict(prefilter=1, patch=30, shift=3)])
def test_per_pixel_solve_matches_a_numpy_transcription_of_the_spec(settings):
    texture = TEXTURES["pink"]()
    ref = shifted(texture, 0, 0, n=300)
    cur = shifted(texture, 1.7, -0.9, n=300)
    i2a = sh.I2A(**settings, grid=7)
    u, v, x, y = numpy_i2a(ref, cur, settings["prefilter"], settings["shift"], settings["patch"])
    dense = i2a.flow_field(ref, cur, dense=True)
    assert dense.u.shape == u.shape
    assert np.array_equal(dense.x[0], x) and np.array_equal(dense.y[:, 0], y)
    ok = dense.valid
    assert ok.mean() > 0.95
    assert np.allclose(dense.u[ok], u[ok], rtol=1e-4, atol=1e-4)
    assert np.allclose(dense.v[ok], v[ok], rtol=1e-4, atol=1e-4)
    # the grid is the dense field sampled at G x G patch positions; the translation their mean
    grid = i2a.flow_field(ref, cur)
    cols = np.searchsorted(x, grid.x[0])
    rows = np.searchsorted(y, grid.y[:, 0])
    assert np.array_equal(x[cols], grid.x[0]) and cols[0] == 0 and cols[-1] == len(x) - 1
    assert np.allclose(grid.u, u[np.ix_(rows, cols)], rtol=1e-4, atol=1e-4)
    dx, dy = i2a.translation(ref, cur)
    assert dx == pytest.approx(np.mean(u[np.ix_(rows, cols)]), rel=1e-4)
    assert dy == pytest.approx(np.mean(v[np.ix_(rows, cols)]), rel=1e-4)


# ------------------------------------------------------------------------------------------------
# Paper mode: the single step's bias is the theory's


@pytest.mark.parametrize("wavelength", [128.0, 128.0 / 3.0, 256.0 / 3.0])
@pytest.mark.parametrize("s", [0.5, 2.0, 5.0])
def test_paper_mode_bias_matches_sinusoid_theory(paper, wavelength, s):
    # f = sin(k x) + sin(k y). Every 128-px patch spans whole periods for the first two
    # wavelengths, so the cross terms vanish and each patch returns D sin(k s)/sin(k D).
    k = 2 * np.pi / wavelength
    r, c = np.mgrid[0:N, 0:N].astype(float)
    reference = np.sin(k * c) + np.sin(k * r)
    current = np.sin(k * (c - s)) + np.sin(k * (r - 0.5 * s))
    D = paper.params.shift
    expected_x = D * np.sin(k * s) / np.sin(k * D)
    expected_y = D * np.sin(k * 0.5 * s) / np.sin(k * D)
    dx, dy = paper.translation(reference, current)
    if wavelength == 256.0 / 3.0:  # 1.5 periods per patch: theory holds only on average
        assert np.sign(dx) == np.sign(expected_x)
        assert dx == pytest.approx(expected_x, rel=0.1)
    else:
        assert dx == pytest.approx(expected_x, rel=2e-3, abs=1e-4)
        assert dy == pytest.approx(expected_y, rel=2e-3, abs=1e-4)


def test_paper_mode_is_biased_on_grass_and_accurate_mode_is_not(paper, accurate):
    # the measurement: the single step errs by 15-40 % on broadband ground textures
    texture = TEXTURES["grass"]()
    image = as_uint8(shifted(texture, 0, 0))
    refs = {i2a: i2a.prepare(image) for i2a in (paper, accurate)}
    errors = {paper: [], accurate: []}
    for dx, dy in random_shifts(6.0, 8, seed=5):
        cur = as_uint8(shifted(texture, dx, dy))
        for i2a in (paper, accurate):
            est = i2a.translation(refs[i2a], cur)
            errors[i2a].append(np.hypot(est.dx - dx, est.dy - dy) / np.hypot(dx, dy))
    assert 0.1 < np.median(errors[paper]) < 0.6, errors[paper]
    assert max(errors[accurate]) < 0.01, errors[accurate]


# ------------------------------------------------------------------------------------------------
# Flow field and loom


def test_flow_field_of_a_translation(accurate, paper):
    texture = TEXTURES["band"]()
    ref = shifted(texture, 0, 0)
    cur = shifted(texture, 2.5, -1.25)
    for i2a in (accurate, paper):
        field = i2a.flow_field(ref, cur)
        G = i2a.params.grid
        assert field.u.shape == field.v.shape == field.x.shape == field.valid.shape == (G, G)
        assert field.count_valid() >= 0.8 * G * G
        # grid symmetric about the image centre, x along columns, y along rows
        assert np.mean(field.x) == pytest.approx(N / 2, abs=1.0)
        assert np.mean(field.y) == pytest.approx(N / 2, abs=1.0)
        assert np.all(np.diff(field.x, axis=1) > 0) and np.all(np.diff(field.y, axis=0) > 0)
        assert np.all(np.isnan(field.u[~field.valid]))
    field = accurate.flow_field(ref, cur)
    assert np.nanmax(np.abs(field.u - 2.5)) < 0.05
    assert np.nanmax(np.abs(field.v + 1.25)) < 0.05


@pytest.mark.parametrize("scale", [1.01, 1.02, 1.03, 1 / 1.02])
@pytest.mark.parametrize("name", ["grass", "pink", "blobs"])
def test_loom_and_scale_change_of_a_known_magnification(accurate, name, scale):
    texture = TEXTURES[name]()
    ref = as_uint8(shifted(texture, 0, 0))
    cur = as_uint8(shifted(texture, 0.7, -0.4, scale=scale))
    field = accurate.flow_field(ref, cur)
    s = scale - 1.0  # the content moves by (scale - 1) (x - centre)
    assert sh.scale_change(field) == pytest.approx(s, rel=0.05)
    assert sh.loom(field) == pytest.approx(-s, rel=0.05)
    # moving closer magnifies: h / h_snap = 1 / scale
    assert sh.height_ratio(sh.scale_change(field)) == pytest.approx(1 / scale, abs=0.05 * abs(s))


@pytest.mark.parametrize("level", [1, 2])
@pytest.mark.parametrize("scale", [1.004, 1.02, 1 / 1.03])
@pytest.mark.parametrize("name", ["grass", "pink", "blobs"])
def test_flow_field_at_a_pyramid_level_of_a_known_magnification(accurate, name, scale, level):
    # The field computed at a coarser pyramid level (the closed loop's cheap frame-to-frame
    # flow) against the NumPy warp's known motion: content moved by (0.7, -0.4) px and magnified
    # by `scale` about the centre, so the vector at patch centre x is (0.7, -0.4) +
    # (scale - 1) (x - centre) and the loom -(scale - 1). Bounds: the loom within 5 % (as at
    # full resolution) or 2e-4 (a third of the loom of a 0.3 m/s climb at 1 m in one frame);
    # the mean of the valid vectors within 0.05 px of the mean of the expected ones (the
    # patches at the rim go invalid when the image expands); every vector within 0.3 px.
    # Catches: a level's vectors or centres left in its own px (off by 2^level: ~1 px here),
    # the model's translation applied in the wrong units, a centre offset of the level.
    texture = TEXTURES[name]()
    ref = as_uint8(shifted(texture, 0, 0))
    cur = as_uint8(shifted(texture, 0.7, -0.4, scale=scale))
    full = accurate.flow_field(ref, cur)
    field = accurate.flow_field(ref, cur, level=level)
    G = accurate.params.grid
    assert field.u.shape == (G, G) and field.count_valid() >= 0.7 * G * G
    # the same grid of patch centres, in source px, as the full-resolution field's
    assert np.abs(field.x - full.x).max() <= 2.0 ** level
    assert np.abs(field.y - full.y).max() <= 2.0 ** level
    s = scale - 1.0
    assert sh.loom(field) == pytest.approx(-s, rel=0.05, abs=2e-4)
    expected_u = 0.7 + s * (field.x - field.centre_x)
    expected_v = -0.4 + s * (field.y - field.centre_y)
    valid = field.valid.astype(bool)
    mean = sh.vision.mean_flow(field)
    assert mean == pytest.approx((expected_u[valid].mean(), expected_v[valid].mean()), abs=0.05)
    assert np.nanmax(np.hypot(field.u - expected_u, field.v - expected_v)) < 0.3


def test_flow_field_level_is_checked(accurate, paper):
    image = as_uint8(shifted(TEXTURES["pink"](), 0, 0))
    with pytest.raises(ValueError, match="level"):
        paper.flow_field(image, image, level=1)
    with pytest.raises(ValueError, match="level"):
        accurate.flow_field(image, image, level=accurate.params.levels + 1)
    with pytest.raises(ValueError, match="level"):
        accurate.flow_field(image, image, level=-1)
    # level 0 is the full-resolution field, bit for bit
    cur = as_uint8(shifted(TEXTURES["pink"](), 1.3, 0.2, scale=1.01))
    a, b = accurate.flow_field(image, cur), accurate.flow_field(image, cur, level=0)
    assert np.array_equal(a.u, b.u, equal_nan=True) and np.array_equal(a.v, b.v, equal_nan=True)


def test_loom_formula_is_eq_9_over_mirror_pairs():
    texture = TEXTURES["pink"]()
    i2a = sh.I2A.accurate()
    field = i2a.flow_field(shifted(texture, 0, 0), shifted(texture, 0, 0, scale=1.015))
    G = field.valid.shape[1]
    pair = field.valid & field.valid[:, ::-1]  # a point and its mirror in the row both valid
    right = pair & (np.arange(G) >= G // 2)[None, :]
    left = pair & (np.arange(G) < G // 2)[None, :]
    assert right.sum() == left.sum() > 50
    two_d = field.x[right].mean() - field.x[left].mean()
    expected = -(field.u[right].mean() - field.u[left].mean()) / two_d
    assert sh.loom(field) == pytest.approx(expected, rel=1e-9)
    assert sh.loom(field) == pytest.approx(-0.015, rel=0.05)
    # A rotation by theta leaves u_R - u_L = 2 ((1 + s) cos(theta) - 1) x for points mirrored in
    # the same row; with some vectors invalid (the corners rotate out of view) only mirror pairs
    # count, so the lopsided valid set does not leak the -theta y part of u into the loom.
    ref = similar(texture, 0, 0, 0.0, 0.0)
    for degrees, scale in [(3.0, 0.0), (-3.0, 0.01), (2.0, -0.015)]:
        field = i2a.flow_field(ref, similar(texture, 0, 0, scale, np.radians(degrees)))
        assert not field.valid.all()
        expected = (1 + scale) * np.cos(np.radians(degrees)) - 1
        assert sh.scale_change(field) == pytest.approx(expected, abs=3e-4)


def similar(texture, dx, dy, scale, angle, n=N):
    """Window whose content is moved by (dx, dy), magnified by 1 + scale and rotated by angle
    (from +columns towards +rows) about the window centre, by NumPy bilinear sampling."""
    rows, cols = texture.shape
    top, left = (rows - n) // 2, (cols - n) // 2
    c0 = 0.5 * (n - 1)
    r, c = np.mgrid[0:n, 0:n].astype(float)
    X, Y = c - c0 - dx, r - c0 - dy
    ca, sa = np.cos(angle), np.sin(angle)
    xs = left + c0 + (ca * X + sa * Y) / (1 + scale)
    ys = top + c0 + (-sa * X + ca * Y) / (1 + scale)
    xi, yi = np.floor(xs).astype(int), np.floor(ys).astype(int)
    fx, fy = xs - xi, ys - yi
    t = texture
    return ((1 - fy) * ((1 - fx) * t[yi, xi] + fx * t[yi, xi + 1])
            + fy * ((1 - fx) * t[yi + 1, xi] + fx * t[yi + 1, xi + 1]))


@pytest.mark.parametrize("name", ["grass", "pink", "blobs"])
@pytest.mark.parametrize("motion", [(3.1, -1.4, 0.02, 0.0), (3.1, -1.4, -0.015, 2.0),
                                    (0.0, 0.0, 0.01, -3.0), (20.0, 10.0, 0.03, 1.0)])
def test_similarity_recovers_shift_scale_and_rotation(accurate, name, motion):
    dx, dy, scale, degrees = motion
    texture = TEXTURES[name]()
    ref = as_uint8(similar(texture, 0, 0, 0, 0))
    cur = as_uint8(similar(texture, dx, dy, scale, np.radians(degrees)))
    sim = accurate.similarity(ref, cur)
    assert sim.valid
    assert (sim.dx, sim.dy) == pytest.approx((dx, dy), abs=0.03)
    assert sim.scale == pytest.approx(scale, rel=0.02)
    assert np.degrees(sim.rotation) == pytest.approx(degrees, abs=0.02)
    # eq 9 on the accurate flow field sees the horizontal expansion (1 + s) cos(theta) - 1
    expected = (1 + scale) * np.cos(np.radians(degrees)) - 1
    assert sh.scale_change(accurate.flow_field(ref, cur)) == pytest.approx(expected, rel=0.05)


def test_similarity_of_textureless_images_is_invalid(accurate, paper):
    flat = np.zeros((N, N), np.uint8)
    for i2a in (accurate, paper):
        sim = i2a.similarity(flat, flat)
        assert not sim.valid and np.isnan(sim.scale)


# ------------------------------------------------------------------------------------------------
# Snapshot and conversions


def test_snapshot_tracks_a_drifting_sequence():
    texture = TEXTURES["grass"]()
    snap = sh.Snapshot(sh.I2A.accurate())
    assert not snap.captured
    snap.capture(as_uint8(shifted(texture, 0, 0)))
    for k in range(1, 15):
        truth = (0.9 * k, -0.35 * k)
        dx, dy = snap.displacement(as_uint8(shifted(texture, *truth)))
        assert (dx, dy) == pytest.approx(truth, abs=0.05)


def test_conversions_px_rad_m_and_body_axes():
    f, h = 346.4, 1.0
    assert sh.px_to_rad(34.64, f) == pytest.approx(0.1)
    assert sh.rad_to_m(0.1, 2.0) == pytest.approx(0.2)
    assert sh.px_to_m(34.64, f, h) == pytest.approx(0.1)
    assert sh.flow_px_to_rad_s(3.464, f, 50.0) == pytest.approx(0.5)
    # camera moves forward (+x body) -> ground content moves down the image (+rows)
    dxb, dyb = sh.image_to_body(0.0, 34.64, f, h)
    assert dxb == pytest.approx(0.1) and dyb == pytest.approx(0.0)
    # camera moves right (+y body) -> content moves left (-columns)
    dxb, dyb = sh.image_to_body(-34.64, 0.0, f, h)
    assert dxb == pytest.approx(0.0) and dyb == pytest.approx(0.1)
    with pytest.raises(ValueError, match="focal_px"):
        sh.px_to_rad(1.0, 0.0)
    with pytest.raises(ValueError, match="height"):
        sh.px_to_m(1.0, f, -1.0)


def test_image_to_ned_turns_the_body_displacement_by_the_heading():
    # Geometry: at heading psi the body x axis points at (cos psi, sin psi) in (north, east),
    # the body y axis at (-sin psi, cos psi). Arrays broadcast like the inputs.
    f, h = 346.4, 1.0
    cols = np.array([[0.0, -34.64], [10.0, 3.0]])
    rows = np.array([[34.64, 0.0], [-5.0, 7.0]])
    for psi in (0.0, 0.7, -2.5):
        xb, yb = sh.vision.image_to_body(cols, rows, f, h)
        north, east = sh.vision.image_to_ned(cols, rows, f, h, psi)
        assert north.shape == cols.shape
        np.testing.assert_allclose(north, np.cos(psi) * xb - np.sin(psi) * yb, atol=1e-12)
        np.testing.assert_allclose(east, np.sin(psi) * xb + np.cos(psi) * yb, atol=1e-12)
    # forward at heading east (psi = 90 deg): the camera moved east
    north, east = sh.vision.image_to_ned(0.0, 34.64, f, h, np.pi / 2)
    assert north == pytest.approx(0.0, abs=1e-12) and east == pytest.approx(0.1)
    with pytest.raises(ValueError, match="yaw"):
        sh.vision.image_to_ned(0.0, 1.0, f, h, float("nan"))


def test_mean_flow_is_the_mean_of_the_valid_vectors():
    # A second method: NumPy's mean over the field's valid mask.
    texture = sh.testing.procedural_texture("pink", 480, seed=3)
    ref = np.clip(sh.testing.fourier_shift(texture, 0.0, 0.0, (300, 300)), 0, 255).astype(np.uint8)
    cur = np.clip(sh.testing.fourier_shift(texture, 2.3, -1.1, (300, 300)), 0, 255).astype(np.uint8)
    field = sh.I2A.accurate().flow_field(ref, cur)
    valid = np.asarray(field.valid, dtype=bool)
    assert valid.any()
    expected = [np.asarray(field.u)[valid].mean(), np.asarray(field.v)[valid].mean()]
    np.testing.assert_allclose(sh.vision.mean_flow(field), expected, rtol=1e-12)
    np.testing.assert_allclose(sh.vision.mean_flow(field), [2.3, -1.1], atol=0.1)


# ------------------------------------------------------------------------------------------------
# Bad input and degenerate images


def test_translation_unpacks_and_pickles():
    import pickle

    shift = sh.Translation(1.5, -2.0, valid=False, iterations=3)
    dx, dy = shift
    assert (dx, dy) == (1.5, -2.0) and (shift.dx, shift.dy) == (1.5, -2.0)
    back = pickle.loads(pickle.dumps(shift))
    assert back == shift and back.valid is False and back.iterations == 3


def test_textureless_image_is_invalid_not_an_error(accurate, paper):
    flat = np.full((N, N), 128, np.uint8)
    textured = as_uint8(shifted(TEXTURES["pink"](), 0, 0))
    for i2a in (accurate, paper):
        for a, b in [(flat, flat), (flat, textured)]:
            shift = i2a.translation(a, b)
            assert not shift.valid and np.isnan(shift.dx) and np.isnan(shift.dy)
        field = i2a.flow_field(flat, flat)
        assert field.count_valid() == 0 and np.all(np.isnan(field.u))
        assert np.isnan(sh.loom(field))


def test_bad_input_raises_value_error_naming_the_problem(accurate):
    image = np.zeros((N, N), np.uint8)
    with pytest.raises(ValueError, match="differ in shape"):
        accurate.translation(image, np.zeros((N, N + 1), np.uint8))
    with pytest.raises(ValueError, match="too small"):
        accurate.translation(np.zeros((100, 100), np.uint8), np.zeros((100, 100), np.uint8))
    with pytest.raises(ValueError, match="too small"):
        sh.I2A.paper().prepare(np.zeros((222, 400), np.uint8))
    sh.I2A.paper().prepare(np.zeros((223, 223), np.uint8))  # exactly the minimum
    with pytest.raises(ValueError, match="2-D"):
        accurate.prepare(np.zeros((N, N, 3), np.uint8))
    with pytest.raises(ValueError, match="2-D"):
        accurate.prepare(np.zeros(N, np.uint8))
    with pytest.raises(ValueError, match="dtype"):
        accurate.prepare(np.zeros((N, N), np.int32))
    with pytest.raises(ValueError, match="dtype"):
        accurate.prepare(np.zeros((N, N), bool))
    with pytest.raises(ValueError, match="not finite"):
        bad = np.zeros((N, N), np.float32)
        bad[3, 4] = np.nan
        accurate.prepare(bad)
    for name in ["prefilter", "patch", "shift", "grid", "refine_shift", "max_iterations"]:
        for value in (0, -3):
            with pytest.raises(ValueError, match=name):
                sh.I2A(**{name: value})
    with pytest.raises(ValueError, match="tolerance"):
        sh.I2A.accurate(tolerance=0.0)
    with pytest.raises(ValueError, match="patch"):
        sh.I2A(patch=2.5)
    with pytest.raises(ValueError, match="capture"):
        sh.Snapshot(accurate).displacement(image)
    with pytest.raises(ValueError, match="guess"):
        accurate.translation(image, image, guess=(np.nan, 0.0))
    # prepared by one I2A, measured by another with other settings
    with pytest.raises(ValueError, match="prepare them with this I2A"):
        accurate.translation(sh.I2A.paper().prepare(image), accurate.prepare(image))


def test_same_input_same_bits(accurate, paper):
    texture = TEXTURES["brown"]()
    ref, cur = as_uint8(shifted(texture, 0, 0)), as_uint8(shifted(texture, 7.3, 2.2, scale=1.01))
    for i2a in (accurate, paper):
        a, b = i2a.translation(ref, cur), i2a.translation(ref, cur)
        assert a.dx == b.dx and a.dy == b.dy
        fa, fb = i2a.flow_field(ref, cur), i2a.flow_field(ref, cur)
        assert np.array_equal(fa.u, fb.u, equal_nan=True)


@pytest.mark.parametrize("shape", [(300, 420), (420, 300), (200, 200)])
def test_non_square_and_small_images(accurate, shape):
    texture = TEXTURES["blobs"]()
    rows, cols = shape
    def window(dx, dy):
        full = shifted(texture, dx, dy, n=max(shape))
        top, left = (max(shape) - rows) // 2, (max(shape) - cols) // 2
        return full[top:top + rows, left:left + cols]
    dx, dy = accurate.translation(window(0, 0), window(4.3, -2.2))
    assert (dx, dy) == pytest.approx((4.3, -2.2), abs=0.02)
    field = accurate.flow_field(window(0, 0), window(4.3, -2.2))
    assert np.mean(field.x) == pytest.approx(cols / 2, abs=1) and np.mean(field.y) == pytest.approx(rows / 2, abs=1)
    assert np.nanmax(np.abs(field.u - 4.3)) < 0.05


@pytest.mark.parametrize("name", ["grass", "blobs"])
def test_accurate_mode_with_sensor_noise(accurate, name):
    # 2 gray levels of independent noise in each frame: the estimate stays unbiased and within
    # the 0.05 px (the 32 px prefilter averages the noise)
    texture = TEXTURES[name]()
    rng = np.random.default_rng(7)
    errors = []
    for dx, dy in random_shifts(16.0, 8, seed=9):
        a = as_uint8(shifted(texture, 0, 0) + rng.normal(0.0, 2.0, (N, N)))
        b = as_uint8(shifted(texture, dx, dy) + rng.normal(0.0, 2.0, (N, N)))
        est = accurate.translation(a, b)
        errors.append(np.hypot(est.dx - dx, est.dy - dy))
    assert max(errors) <= 0.05, errors


def test_guess_extends_the_range_beyond_the_coarse_search(accurate):
    texture = TEXTURES["blobs"]()
    ref, cur = shifted(texture, 0, 0), shifted(texture, 104.2, -3.1)
    far = accurate.translation(ref, cur, guess=(100.0, 0.0))
    assert (far.dx, far.dy) == pytest.approx((104.2, -3.1), abs=0.1)
    field = accurate.flow_field(ref, cur, guess=(100.0, 0.0))
    assert field.count_valid() > 0 and np.nanmax(np.abs(field.u - 104.2)) < 0.1
    with pytest.raises(ValueError, match="guess"):
        accurate.translation(ref, cur, guess=(1.0, 2.0, 3.0))


def test_paper_mode_measures_images_prepared_with_a_pyramid(paper):
    # The closed loop prepares each frame once (accurate snapshot, with its pyramid) and runs
    # the paper-mode flow on level 0 of the same image: the same numbers as paper-prepared ones.
    texture = TEXTURES["brown"]()
    ref, cur = as_uint8(shifted(texture, 0, 0)), as_uint8(shifted(texture, 3.3, -1.7))
    accurate = sh.I2A.accurate()
    a = paper.translation(paper.prepare(ref), paper.prepare(cur))
    b = paper.translation(accurate.prepare(ref), accurate.prepare(cur))
    assert a.valid and (a.dx, a.dy) == (b.dx, b.dy)
    with pytest.raises(ValueError, match="prepare them with this I2A"):
        paper.translation(sh.I2A(prefilter=16).prepare(ref), paper.prepare(cur))


def test_python_accurate_mode_is_the_cores():
    # One home for the accurate settings (I2AParams::accurate in C++): the Python constructor
    # reads them, so a change there cannot leave the Python I2A and the closed loop apart.
    core = sh._core.I2AParams.accurate()
    mine = sh.I2A.accurate().params
    fields = sh.I2A_FIELDS
    assert fields and all(getattr(mine, k) == getattr(core, k) for k in fields)
    # the fine iterations sum every row_stride-th row: half the fine boxcar's width (a full
    # width biases sub-pixel rows estimates: tests/test_sim_features.py, the vibration test)
    assert 2 * core.row_stride == core.fine_prefilter
