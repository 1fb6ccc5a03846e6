"""Test imagery with a known displacement (pure NumPy): procedural textures, exact band-limited
shifts and bilinear warps, for tests, benchmarks and notebooks that need images whose answer
is known. Nothing in the simulator uses it.

Examples
--------
>>> from snaphover import testing
>>> texture = testing.procedural_texture("pink", size=512, seed=1)
>>> moved = testing.fourier_shift(texture, 3.25, -1.5)   # content 3.25 px right, 1.5 px up
>>> texture.shape, moved.shape
((512, 512), (400, 400))
"""
from __future__ import annotations

from typing import Tuple

import numpy as np

__all__ = ["procedural_texture", "fourier_shift", "warp_bilinear"]


def procedural_texture(kind: str = "pink", size: int = 640, seed: int = 0) -> np.ndarray:
    """A seeded procedural texture.

    The Fourier kinds and ``"shapes"`` are periodic (the shapes wrap around the border), so
    :func:`~snaphover.testing.fourier_shift` displaces them without a seam.

    Parameters
    ----------
    kind : str, default "pink"
        ``"pink"`` (power spectrum 1/f, fine detail), ``"brown"`` (1/f^2, smooth), ``"band"``
        (band-pass noise around 1/40 cycles/px), ``"blobs"`` (sum of random Gaussian blobs of
        radii 3-30 px), and two hard scenes for sub-pixel registration: ``"smooth"`` (power
        spectrum 1/f^4: almost all of its variance in wavelengths of a hundred px and more;
        rescale it to a low contrast to mimic featureless ground) and ``"shapes"`` (piecewise
        flat: random convex polygons and discs of constant gray levels with sharp, aliased
        edges on a flat background, large flat areas; gray levels within [50, 205]).
    size : int, default 640
        Side, px (>= 8).
    seed : int, default 0
        Seed of NumPy's generator.

    Returns
    -------
    numpy.ndarray
        float64 (size, size), values in [0, 255].

    Raises
    ------
    ValueError
        For an unknown kind or a size below 8.
    """
    size = int(size)
    if size < 8:
        raise ValueError(f"size must be >= 8, got {size}")
    rng = np.random.default_rng(seed)
    if kind == "blobs":
        image = np.zeros((size, size))
        n = max(1, size * size // 400)
        rows = rng.uniform(0, size, n)
        cols = rng.uniform(0, size, n)
        radii = np.exp(rng.uniform(np.log(3.0), np.log(30.0), n))
        amps = rng.normal(0.0, 1.0, n)
        r = np.arange(size)
        for rc, cc, rad, a in zip(rows, cols, radii, amps):
            lo_r, hi_r = int(max(0, rc - 3 * rad)), int(min(size, rc + 3 * rad + 1))
            lo_c, hi_c = int(max(0, cc - 3 * rad)), int(min(size, cc + 3 * rad + 1))
            gr = np.exp(-0.5 * ((r[lo_r:hi_r] - rc) / rad) ** 2)
            gc = np.exp(-0.5 * ((r[lo_c:hi_c] - cc) / rad) ** 2)
            image[lo_r:hi_r, lo_c:hi_c] += a * np.outer(gr, gc)
    elif kind == "shapes":
        # Not stretched: its gray levels stay within [50, 205], so that the ringing of a
        # band-limited (Fourier) shift of its aliased edges (up to ~25 % of a step) is not clipped
        # when the result is quantised to uint8.
        return _shapes(size, rng)
    else:
        fy = np.fft.fftfreq(size)[:, None]
        fx = np.fft.fftfreq(size)[None, :]
        f = np.hypot(fx, fy)
        f[0, 0] = 1.0
        if kind == "pink":
            amplitude = 1.0 / f ** 0.5
        elif kind == "brown":
            amplitude = 1.0 / f
        elif kind == "smooth":
            amplitude = 1.0 / f ** 2
        elif kind == "band":
            amplitude = np.exp(-0.5 * (np.log(f / 0.025) / 0.5) ** 2)
        else:
            raise ValueError("kind must be 'pink', 'brown', 'smooth', 'band', 'blobs' or "
                             f"'shapes', got {kind!r}")
        amplitude[0, 0] = 0.0
        spectrum = amplitude * (rng.normal(size=(size, size)) + 1j * rng.normal(size=(size, size)))
        image = np.fft.ifft2(spectrum).real
    image = image - image.min()
    scaled: np.ndarray = 255.0 * image / max(image.max(), 1e-300)
    return scaled


def _shapes(size: int, rng: np.random.Generator) -> np.ndarray:
    """Piecewise-flat periodic scene: discs and convex polygons (vertices on a random ellipse
    in angle order) of random constant gray levels painted over each other, one sample per
    pixel (sharp edges), coordinates wrapped so that the scene tiles."""
    image = np.full((size, size), rng.uniform(70.0, 185.0))
    r = np.arange(size, dtype=float)
    n = max(4, int(round(40 * (size / 512.0) ** 2)))
    for _ in range(n):
        cy, cx = rng.uniform(0, size, 2)
        radius = size * np.exp(rng.uniform(np.log(0.03), np.log(0.16)))
        # offsets from the centre, wrapped into [-size/2, size/2)
        oy = (r - cy + 0.5 * size) % size - 0.5 * size
        ox = (r - cx + 0.5 * size) % size - 0.5 * size
        Y, X = oy[:, None], ox[None, :]
        if rng.uniform() < 0.4:
            inside = X * X + Y * Y < radius * radius
        else:
            k = int(rng.integers(3, 8))
            angles = np.sort(rng.uniform(0, 2 * np.pi, k))
            tilt, squash = rng.uniform(0, np.pi), rng.uniform(0.4, 1.0)
            ex, ey = radius * np.cos(angles), squash * radius * np.sin(angles)
            vx = ex * np.cos(tilt) - ey * np.sin(tilt)
            vy = ex * np.sin(tilt) + ey * np.cos(tilt)
            inside = np.ones((size, size), bool)
            for i in range(k):  # counter-clockwise convex polygon: left of every edge
                ax, ay, bx, by = vx[i], vy[i], vx[(i + 1) % k], vy[(i + 1) % k]
                inside &= (bx - ax) * (Y - ay) - (by - ay) * (X - ax) >= 0.0
        image[inside] = rng.uniform(50.0, 205.0)
    return image


def fourier_shift(texture: np.ndarray, dx: float, dy: float,
                  shape: Tuple[int, int] = (400, 400)) -> np.ndarray:
    """Centre window of ``texture`` with its content displaced by exactly (dx, dy) px.

    A band-limited shift: a Fourier phase ramp on the whole (periodic) texture, then the
    centre ``shape`` window is cropped. Keep the shift below the margin around the window so
    that no wrapped content enters it.

    Parameters
    ----------
    texture : numpy.ndarray
        2-D, periodic.
    dx, dy : float
        Content displacement, +columns (right) and +rows (down), px.
    shape : (int, int), default (400, 400)
        The window, at most the texture's shape.

    Returns
    -------
    numpy.ndarray
        float64 of ``shape``; quantise as needed.

    Raises
    ------
    ValueError
        For a window larger than the texture.
    """
    texture = np.asarray(texture, dtype=float)
    rows, cols = texture.shape
    wr, wc = shape
    if wr > rows or wc > cols:
        raise ValueError(f"window {shape} is larger than the texture {texture.shape}")
    fy = np.fft.fftfreq(rows)[:, None]
    fx = np.fft.fftfreq(cols)[None, :]
    ramp = np.exp(-2j * np.pi * (fx * dx + fy * dy))
    moved = np.fft.ifft2(np.fft.fft2(texture) * ramp).real
    top, left = (rows - wr) // 2, (cols - wc) // 2
    return moved[top:top + wr, left:left + wc]


def warp_bilinear(texture: np.ndarray, dx: float, dy: float, shape: Tuple[int, int] = (400, 400),
                  origin: Tuple[int, int] = (0, 0), scale: float = 1.0) -> np.ndarray:
    """Window of ``texture`` whose content is displaced by (dx, dy) px and magnified by
    ``scale`` about the window centre, by bilinear interpolation.

    Output pixel (r, c) samples the texture at row ``origin[0] + cr + (r - cr - dy) / scale``,
    column ``origin[1] + cc + (c - cc - dx) / scale`` with (cr, cc) the window centre.

    Parameters
    ----------
    texture : numpy.ndarray
        2-D.
    dx, dy : float
        Content displacement, +columns and +rows, px.
    shape : (int, int), default (400, 400)
        The window.
    origin : (int, int), default (0, 0)
        (row, col) of the window's corner in the texture.
    scale : float, default 1
        Magnification (> 0).

    Returns
    -------
    numpy.ndarray
        float64 of ``shape``.

    Raises
    ------
    ValueError
        When the displaced window leaves the texture.
    """
    texture = np.asarray(texture, dtype=float)
    rows, cols = shape
    cr, cc = 0.5 * (rows - 1), 0.5 * (cols - 1)
    rr = origin[0] + cr + (np.arange(rows)[:, None] - cr - dy) / scale
    cs = origin[1] + cc + (np.arange(cols)[None, :] - cc - dx) / scale
    ri = np.floor(rr).astype(int)
    ci = np.floor(cs).astype(int)
    if ri.min() < 0 or ci.min() < 0 or ri.max() + 1 >= texture.shape[0] or ci.max() + 1 >= texture.shape[1]:
        raise ValueError("the displaced window leaves the texture: use a larger texture or origin")
    ar = rr - ri
    ac = cs - ci
    t = texture
    warped: np.ndarray = ((1 - ar) * ((1 - ac) * t[ri, ci] + ac * t[ri, ci + 1])
                          + ar * ((1 - ac) * t[ri + 1, ci] + ac * t[ri + 1, ci + 1]))
    return warped
