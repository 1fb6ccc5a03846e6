"""The downward camera's view of an endless textured ground (:ref:`model-camera`).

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
results are deterministic per backend. :func:`~snaphover.render.gl_info` says what a backend gets.

Conventions (:ref:`model-frames`): world NED with the ground at z = 0; body x forward, y right,
z down; Euler (roll, pitch, yaw) 3-2-1 in radians. Image row 0 is body forward (top), columns
grow to the body's right; pixel (r, c) has its centre at (c + 0.5, r + 0.5).

Examples
--------
The view from 1 m above the shipped grass, level, then pitched up by 10 deg; ``"auto"`` takes
a GPU where there is one, else the CPU renderer, which every build has:

>>> import math
>>> import snaphover as sh
>>> camera = sh.Camera(width=200, height=200, fov=math.radians(60))
>>> renderer = sh.Renderer(camera, sh.Ground.default(), backend="auto")
>>> image = renderer.render(position=(0.0, 0.0, -1.0), euler=(0.0, 0.0, 0.0))
>>> image.shape, image.dtype.name
((200, 200), 'uint8')
>>> tilted = renderer.render(position=(0.0, 0.0, -1.0), euler=(0.0, math.radians(10), 0.0))
>>> bool((tilted != image).any())
True
>>> renderer.backend in ("egl-gpu", "cpu")
True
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

#: Every backend name ``Renderer(backend=...)``, ``SNAPHOVER_GL`` and ``render.backend`` accept:
#: auto, cpu, osmesa, egl, egl-gpu.
GL_BACKEND_CHOICES: List[str] = list(_core.gl_backend_choices())


def gl_info(backend: Optional[str] = None) -> Dict[str, str]:
    """What a renderer of ``backend`` gets. Makes and destroys one small context.

    A renderer's own: ``Renderer.gl_info``.

    Parameters
    ----------
    backend : str, optional
        As for :class:`~snaphover.render.Renderer` (None: ``SNAPHOVER_GL``, else ``"auto"``).

    Returns
    -------
    dict
        ``{"backend", "vendor", "renderer", "version"}``, str each.

    Raises
    ------
    ValueError
        For an unknown name.
    RuntimeError
        Naming the library to install when the backend cannot start.

    Examples
    --------
    >>> import snaphover as sh
    >>> sh.gl_info("cpu")["backend"]
    'cpu'
    """
    if backend is not None and not isinstance(backend, str):
        raise ValueError(f"backend must be one of {GL_BACKEND_CHOICES} or None, got {backend!r}")
    return dict(_core.gl_info(backend or ""))


def gl_backends() -> List[str]:
    """The backends that can start here.

    Returns
    -------
    list of str
        ``"cpu"`` always, then those of ``"egl-gpu"``, ``"egl"`` and ``"osmesa"`` that do
        (each GL one is tried with a small context).
    """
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
    """Path of the shipped grass photograph (512 x 512 gray, CC0; see data/ATTRIBUTION.md), the
    texture of ``Ground.default()``."""
    return pathlib.Path(str(importlib.resources.files("snaphover") / "data" / "grass.png"))


def ground_to_image_homography(camera: Camera, position: npt.ArrayLike, euler: npt.ArrayLike) -> np.ndarray:
    """3 x 3 homography mapping ground (north x, east y, 1) in metres to image (col, row, 1).

    The pinhole model of ``Camera.project`` (mounting included) restricted to the plane z = 0,
    fitted exactly through four projected ground points, so it never drifts from the model.
    Used by the benchmark's OpenCV ``warpPerspective`` baseline.

    Parameters
    ----------
    camera : snaphover.Camera
    position : array_like
        (3,) body position, NED, m (above the ground: z < 0).
    euler : array_like
        (3,) body (roll, pitch, yaw), rad.

    Returns
    -------
    numpy.ndarray
        (3, 3), normalised so that element [2, 2] is 1.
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
