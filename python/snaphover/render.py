"""The downward camera's view of an endless textured ground (SPEC section 5).

``Camera`` (pinhole model and ``project``), ``Ground`` (a texture laid like a map, mirrored
into an endless field) and ``Renderer`` (the camera's view: mipmapped trilinear sampling of the
ground) are implemented in C++; this module adds the shipped default texture and small helpers.

Backends: ``"cpu"`` (the ground sampled on the CPU, no OpenGL: always built), ``"egl"`` (EGL
without a window: llvmpipe through the device platform's software device or the surfaceless
platform), ``"egl-gpu"`` (the first hardware EGL device), ``"osmesa"`` (Mesa's off-screen
renderer; Mesa 25.1 removed it) and ``"auto"`` (egl-gpu where there is a hardware EGL device,
else cpu). ``Renderer(camera, ground, backend=...)`` chooses one; without it the
``SNAPHOVER_GL`` environment variable does, else auto. The cpu backend draws llvmpipe's
picture within one gray level (the same mip pyramid byte for byte, the same level of detail);
results are deterministic per backend. :func:`gl_info` says what a backend gets.

Conventions: world NED with the ground at z = 0; body x forward, y right, z down; Euler
(roll, pitch, yaw) 3-2-1 in radians. Image row 0 is body forward (top), columns grow to the
body's right; pixel (r, c) has its centre at (c + 0.5, r + 0.5).
"""
from __future__ import annotations

import importlib.resources
import pathlib
from typing import Dict, List, Optional

import numpy as np
import numpy.typing as npt

from . import _core
from ._core import Camera, Ground, Renderer

__all__ = ["Camera", "Ground", "Renderer", "default_texture_path", "ground_to_image_homography", "gl_info",
           "gl_backends", "GL_BACKEND_CHOICES"]

#: Every backend name ``Renderer(backend=...)``, ``SNAPHOVER_GL`` and ``render.backend`` accept.
GL_BACKEND_CHOICES: List[str] = list(_core.gl_backend_choices())


def gl_info(backend: Optional[str] = None) -> Dict[str, str]:
    """What a renderer of ``backend`` gets: ``{"backend", "vendor", "renderer", "version"}``.

    ``backend`` as for :class:`Renderer` (None: ``SNAPHOVER_GL``, else ``"auto"``). Makes and
    destroys one small context. ValueError for an unknown name; RuntimeError naming the library
    to install when the backend cannot start. A renderer's own: ``Renderer.gl_info``.
    """
    if backend is not None and not isinstance(backend, str):
        raise ValueError(f"backend must be one of {GL_BACKEND_CHOICES} or None, got {backend!r}")
    return dict(_core.gl_info(backend or ""))


def gl_backends() -> List[str]:
    """The backends that can start here: "cpu" always, then those of "egl-gpu", "egl" and
    "osmesa" that do (each GL one is tried with a small context)."""
    working = ["cpu"]
    for name in ("egl-gpu", "egl", "osmesa"):
        if name.split("-")[0] not in _core.gl_backends_built():
            continue
        try:
            _core.gl_info(name)
        except RuntimeError:
            continue
        working.append(name)
    return working


def default_texture_path() -> pathlib.Path:
    """Path of the shipped grass photograph (512 x 512 gray, CC0; see data/ATTRIBUTION.md)."""
    return pathlib.Path(str(importlib.resources.files("snaphover") / "data" / "grass.png"))


def ground_to_image_homography(camera: Camera, position: npt.ArrayLike, euler: npt.ArrayLike) -> np.ndarray:
    """3 x 3 homography mapping ground (north x, east y, 1) in metres to image (col, row, 1).

    The pinhole model of ``Camera.project`` (mounting included) restricted to the plane z = 0,
    fitted exactly through four projected ground points, so it never drifts from the model.
    Used by the benchmark's OpenCV ``warpPerspective`` baseline.
    """
    grid = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    position = np.asarray(position, dtype=float)
    ground = np.column_stack([grid + position[:2], np.zeros(4)])
    image = camera.project(ground, position, euler)
    rows = []
    for (x, y, _), (u, v) in zip(ground, image):
        rows.append([x, y, 1, 0, 0, 0, -u * x, -u * y, -u])
        rows.append([0, 0, 0, x, y, 1, -v * x, -v * y, -v])
    _, _, vt = np.linalg.svd(np.asarray(rows))
    h = vt[-1].reshape(3, 3)
    homography: np.ndarray = h / h[2, 2]
    return homography
