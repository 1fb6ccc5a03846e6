"""I2A on frames from the OSMesa renderer: the measured content shift of a camera translation
is what the pinhole model Camera.project predicts, and a height change gives the scale change
of the geometry (a level camera: magnification h0 / h1)."""
from __future__ import annotations

import numpy as np
import pytest

import snaphover as sh

LEVEL = np.zeros(3)
START = np.array([0.3, 0.2, -1.0])  # 1 m above the ground, away from the texture's mirror seams


@pytest.fixture(scope="module")
def scene():
    camera = sh.Camera()
    renderer = sh.Renderer(camera, sh.Ground.default())
    return camera, renderer


def predicted_shift(camera, p0, p1):
    """Image motion of the ground point below the camera between two level poses (px)."""
    ground = np.array([[p0[0], p0[1], 0.0]])
    return camera.project(ground, p1, LEVEL)[0] - camera.project(ground, p0, LEVEL)[0]


@pytest.mark.parametrize(
    "move",
    [(0.001, 0.0), (0.0, 0.003), (0.02, -0.01), (0.05, 0.03), (-0.1, 0.15), (0.17, 0.1)],
    ids=lambda m: f"{m[0]:+.3f}N{m[1]:+.3f}E",
)
def test_rendered_translation_matches_camera_projection(scene, move):
    camera, renderer = scene
    i2a = sh.I2A.accurate()
    reference = i2a.prepare(renderer.render(START, LEVEL))
    p1 = START + np.array([move[0], move[1], 0.0])
    expected = predicted_shift(camera, START, p1)
    dx, dy = i2a.translation(reference, renderer.render(p1, LEVEL))
    limit = 0.05 if np.hypot(*expected) <= 16 else 0.1
    assert np.hypot(dx - expected[0], dy - expected[1]) <= limit
    # and back to body axes: forward = +rows, right = -columns (SPEC section 6)
    north, east = sh.image_to_body(dx, dy, camera.focal_px, 1.0)
    assert (north, east) == pytest.approx(move, abs=0.001)


@pytest.mark.parametrize("height", [0.97, 0.98, 0.99, 1.02])
def test_rendered_height_change_gives_scale_change(scene, height):
    _, renderer = scene
    i2a = sh.I2A.accurate()
    snap = sh.Snapshot(i2a)
    snap.capture(renderer.render(START, LEVEL))
    frame = renderer.render(np.array([START[0], START[1], -height]), LEVEL)
    s_true = 1.0 / height - 1.0  # magnification h0 / h1 of a level pinhole camera
    assert snap.scale_change(frame) == pytest.approx(s_true, rel=0.05)
    assert snap.height_ratio(frame) == pytest.approx(height, abs=0.05 * abs(1 - height))
