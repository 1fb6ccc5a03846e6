"""Accurate-mode translation on hard ground: smooth low-contrast fields and
piecewise-flat scenes with sharp edges, displaced by exact sub-pixel (Fourier) shifts.

Scenes come from snaphover.testing.procedural_texture ("smooth": power spectrum 1/f^4,
rescaled here to a std of 6 gray levels around 128; "shapes": random polygons and discs of
constant gray levels), 512 x 512 and periodic. testing.fourier_shift displaces the whole tile
by a phase ramp and crops the centre 400 x 400 window (56 px margin, so for shifts up to
40 px nothing wrapped enters it); the result is quantised to uint8 like a camera frame.
Shifts: up to 40 px in random directions, several seeds. The bound is the issue's 0.05 px,
on the largest error over all pairs.
"""
from __future__ import annotations

import numpy as np
import pytest

import snaphover as sh
from snaphover.render import default_texture_path
from snaphover.testing import fourier_shift, procedural_texture

N = 400
TILE = 512
BOUND = 0.05  # px, the issue's target


def as_uint8(image: np.ndarray) -> np.ndarray:
    return np.clip(np.round(image), 0, 255).astype(np.uint8)


def smooth(seed: int, std: float = 6.0) -> np.ndarray:
    t = procedural_texture("smooth", TILE, seed=seed)
    return 128.0 + std * (t - t.mean()) / t.std()


def shapes(seed: int) -> np.ndarray:
    return procedural_texture("shapes", TILE, seed=seed)


def shifts(n: int, limit: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    angle = rng.uniform(0, 2 * np.pi, n)
    radius = limit * np.sqrt(rng.uniform(0.0025, 1.0, n))
    return np.c_[radius * np.cos(angle), radius * np.sin(angle)]


def errors(i2a: sh.I2A, scene: np.ndarray, pairs: int, seed: int) -> np.ndarray:
    ref = i2a.prepare(as_uint8(fourier_shift(scene, 0.0, 0.0, (N, N))))
    out = []
    for dx, dy in shifts(pairs, 40.0, seed):
        est = i2a.translation(ref, as_uint8(fourier_shift(scene, dx, dy, (N, N))))
        assert est.valid
        out.append(np.hypot(est.dx - dx, est.dy - dy))
    return np.asarray(out)


@pytest.fixture(scope="module")
def accurate() -> sh.I2A:
    return sh.I2A.accurate()


# ------------------------------------------------------------------------------------------------
# The scenes are what they claim to be


def test_scenes_are_low_contrast_or_piecewise_flat_and_do_not_clip():
    # Catches a generator that drifts from the issue's scenes: "smooth" must stay low contrast
    # and dominated by long wavelengths, "shapes" mostly flat, and neither may clip at 0/255
    # after a sub-pixel shift (clipping the edges' ringing is not a translation).
    s = smooth(0)
    window = fourier_shift(s, 0.5, 0.5, (N, N))
    assert 5.0 < window.std() < 7.5 and abs(window.mean() - 128) < 3
    assert np.abs(np.diff(window, axis=1)).mean() < 0.2  # gray levels per px: smooth
    p = shapes(0)
    assert np.mean(np.diff(p, axis=1) == 0) > 0.95  # large flat areas
    assert np.abs(np.diff(p, axis=1)).max() > 40  # and sharp edges
    for seed in range(4):
        moved = fourier_shift(shapes(seed), 0.5, 0.5, (N, N))
        assert moved.min() > 0 and moved.max() < 255


def test_fourier_shift_is_exact_at_integer_shifts():
    # Catches a sign or axis error in the test's own shifter (+dx = content moves right, +dy
    # down): content at (r, c) of the larger unshifted window appears at (r + dy, c + dx).
    p = shapes(1)
    dx, dy = 3, -2
    big = fourier_shift(p, 0, 0, (N + 10, N + 10))
    assert np.allclose(fourier_shift(p, dx, dy, (N, N)), big[5 - dy:5 - dy + N, 5 - dx:5 - dx + N])


# ------------------------------------------------------------------------------------------------
# Accuracy


@pytest.mark.parametrize("seed", range(4))
def test_sharp_edged_piecewise_flat_scene_within_issue_bound(accurate, seed):
    # Catches the bias of finishing the iterations on the 32 px boxcar: there every sharp edge
    # is spread over 32 px and the uint8 rounding of its sub-pixel ringing pulls the fixed
    # point by up to ~0.09 px. Checked by hand on the code before the fine image (the old
    # build, same pairs): seeds 0 and 2 fail (max 0.090 and 0.052 px), seeds 1 and 3 pass
    # (0.032, 0.020); with the 8 px fine image every seed is at or below 0.014 px.
    e = errors(accurate, shapes(seed), pairs=6, seed=100 + seed)
    assert e.max() <= BOUND, e


@pytest.mark.parametrize("seed", range(4))
def test_smooth_low_contrast_scene_within_issue_bound(accurate, seed):
    # Catches a final prefilter too light for low contrast (quantisation noise is then
    # averaged over too few pixels) or a warp that is not exact on smooth fields. This one
    # does NOT fail on the old code: on these generated fields it already reached ~0.015 px
    # max (the issue's 0.30 px smooth photograph was not reproduced by any generated field).
    e = errors(accurate, smooth(seed), pairs=6, seed=200 + seed)
    assert e.max() <= BOUND, e


def test_grass_stays_at_a_hundredth_of_a_pixel(accurate):
    # Catches a regression on the ground the paper flew over: the shipped grass photograph
    # Fourier-shifted up to 40 px stays at the issue's 0.01-0.02 px.
    from PIL import Image

    grass = np.asarray(Image.open(default_texture_path()).convert("L"), dtype=float)
    e = errors(accurate, grass, pairs=10, seed=7)
    assert e.max() <= 0.02, e


# ------------------------------------------------------------------------------------------------
# The fine image and its setting


@pytest.mark.parametrize("dtype", [np.uint8, np.float32])
def test_fine_image_is_the_boxcar_mean_and_level_0_is_unchanged(dtype):
    # Catches an off-by-one or a scaling error in the fine boxcar (uint8 input derives the
    # 32 px boxcar from the 8 px one's integer sums: level 0 must stay the plain boxcar).
    rng = np.random.default_rng(5)
    image = rng.integers(0, 256, (230, 247)).astype(dtype)
    i2a = sh.I2A.accurate()
    prepared = i2a.prepare(image)
    c = np.pad(np.cumsum(np.cumsum(image.astype(float), 0), 1), ((1, 0), (1, 0)))

    def box(n):
        return (c[n:, n:] - c[:-n, n:] - c[n:, :-n] + c[:-n, :-n]) / (n * n)

    assert prepared.fine_prefilter == 8
    assert np.allclose(prepared.fine(), box(8), atol=1e-4)
    assert np.allclose(prepared.level(0), box(32), atol=1e-4)
    assert sh.I2A.accurate(fine_prefilter=0).prepare(image).fine() is None
    assert sh.I2A.paper().prepare(image).fine() is None


def test_uint8_frames_register_as_their_float_copies_bit_for_bit():
    # A uint8 frame keeps its fine image as 16-bit box sums (64 x the means, exactly), a float
    # frame as float means; the Gauss-Newton steps on the two are the same float operations
    # scaled by powers of 2, so the estimates are identical, not just close. Catches the sums
    # read with a wrong scale or arithmetic done in 16 bits (a gradient that wraps), and a
    # mixed pair (one of each) not converted. Checked by hand: the x gradient taken as a
    # uint16 difference (wrapping) leaves no valid estimate.
    i2a = sh.I2A.accurate()
    for scene in (shapes(3), smooth(3)):
        ref = as_uint8(fourier_shift(scene, 0.0, 0.0, (N, N)))
        for dx, dy in shifts(4, 40.0, seed=13):
            cur = as_uint8(fourier_shift(scene, dx, dy, (N, N)))
            sums = i2a.translation(ref, cur)
            means = i2a.translation(ref.astype(np.float32), cur.astype(np.float32))
            mixed = i2a.translation(i2a.prepare(ref), i2a.prepare(cur.astype(np.float32)))
            assert sums.valid and abs(sums.dx - dx) < BOUND and abs(sums.dy - dy) < BOUND
            assert (sums.dx, sums.dy) == (means.dx, means.dy) == (mixed.dx, mixed.dy)


def test_fine_prefilter_is_validated_and_must_match():
    # Catches a setting that is accepted but not honoured, and a silent mix of images
    # prepared with and without the fine image.
    with pytest.raises(ValueError, match="fine_prefilter"):
        sh.I2A.accurate(fine_prefilter=33)
    with pytest.raises(ValueError, match="fine_prefilter"):
        sh.I2A.accurate(fine_prefilter=-1)
    image = as_uint8(fourier_shift(shapes(2), 0, 0, (N, N)))
    with pytest.raises(ValueError, match="prepare them with this I2A"):
        sh.I2A.accurate().translation(sh.I2A.accurate(fine_prefilter=0).prepare(image), image)
    # a fine prefilter that does not divide the prefilter takes the two-pass path
    odd = sh.I2A.accurate(fine_prefilter=6)
    e = errors(odd, shapes(2), pairs=3, seed=9)
    assert e.max() <= BOUND, e
