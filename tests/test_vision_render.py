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
    # and back to body axes: forward = +rows, right = -columns (docs/model.md § Frames and signs)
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


@pytest.mark.parametrize("level", [0, 2])
@pytest.mark.parametrize("climb", [-0.02, -0.006, 0.004, 0.015])
def test_rendered_frame_pair_loom_and_flow_at_a_pyramid_level(scene, level, climb):
    # A level camera moving between two frames by (0.004, -0.003) m and climbing by `climb` m
    # from 1 m: the true loom of the pair is 1 - h0 / h1 (paper eq 9 per frame interval, > 0
    # climbing), the image scales by s = h0 / h1 - 1 about the centre, whose content moves by
    # Camera.project's prediction t: the vector at patch centre x is t + s (x - centre). The
    # closed loop's 3D and take-off scenarios measure loom and flow from the field at level 2;
    # level 0 (the full field) is the reference. Bounds: loom within 2e-4 + 3 % (2e-4 is a
    # third of the loom of a 0.3 m/s climb at 1 m in one frame), the mean of the valid vectors
    # within 0.03 px (level 0) / 0.08 px (level 2: its pixels are 4 px; ~0.04 px rms on the
    # loop's frames, 0.05 px at most here) of the mean of the expected ones. A level's px
    # taken for source px would be ~5 px off.
    camera, renderer = scene
    i2a = sh.I2A.accurate()
    p1 = START + np.array([0.004, -0.003, -climb])
    reference = i2a.prepare(renderer.render(START, LEVEL))
    field = i2a.flow_field(reference, i2a.prepare(renderer.render(p1, LEVEL)), level=level)
    loom_true = 1.0 - START[2] / p1[2]
    assert sh.loom(field) == pytest.approx(loom_true, abs=2e-4 + 0.03 * abs(loom_true))
    s = START[2] / p1[2] - 1.0
    t = predicted_shift(camera, START, p1)
    valid = field.valid.astype(bool)
    assert valid.sum() > 150
    expected = (t[0] + s * (field.x[valid] - field.centre_x)).mean(), (t[1] + s * (field.y[valid] - field.centre_y)).mean()
    assert np.hypot(*(sh.vision.mean_flow(field) - np.array(expected))) < (0.03 if level == 0 else 0.08)


@pytest.mark.parametrize("euler", [(0.012, -0.009, 0.0), (-0.02, 0.0, 0.0), (0.0, 0.015, 0.0)])
def test_mean_flow_of_an_attitude_change_and_what_derotation_leaves(scene, euler):
    # A pure attitude change (the camera turns in place): every ground point's image motion is
    # exact from Camera.project (reference pixel -> ground -> the turned camera). Derotation
    # subtracts the centre's shift f dtheta (attitude_shift_px); the field's mean is over its
    # patch centres, where a turn moves content by f dtheta (1 + x^2 / f^2), so ~4 % of
    # f dtheta is left over in the exact field's mean, 4-6 % measured, at level 0 and level 2
    # alike (the same grid of patches). A similarity's translation weighs the whole overlap:
    # 8-10 % left. In the closed loop that residual enters the velocity with every attitude
    # change; the similarity's doubled the velocity error, the pitch swings grew by a third, and
    # the 3D height estimate lost its 2 cm bound on seed 3 (ClosedLoopConfig::flow_similarity).
    # Bounds: the field mean within 0.12 px of the exact field's mean (0.09 px at most here,
    # of 5-7 px), the level-2 field's residual at most 7 % of f dtheta, the similarity's at
    # least 1.4 times the level-2 field's. Catches: a level-2 field whose mean weighs its
    # patches otherwise (e.g. by their gradients), its vectors in the level's px.
    camera, renderer = scene
    i2a = sh.I2A.accurate()
    f, cx, cy = camera.focal_px, camera.width / 2, camera.height / 2
    e1 = np.array(euler)
    reference = i2a.prepare(renderer.render(START, LEVEL))
    current = i2a.prepare(renderer.render(START, e1))
    shift = sh.vision.attitude_shift_px(e1, LEVEL, f)
    excess = {}
    for level in (0, 2):
        field = i2a.flow_field(reference, current, level=level)
        valid = field.valid.astype(bool)
        col, row = field.x[valid], field.y[valid]
        depth = -START[2]  # level camera: a pixel's ray reaches the ground at this depth
        ground = np.c_[START[0] - depth * (row - cy) / f, START[1] + depth * (col - cx) / f, np.zeros_like(col)]
        exact = camera.project(ground, START, e1) - np.c_[col, row]
        mean = sh.vision.mean_flow(field)
        assert np.hypot(*(mean - exact.mean(axis=0))) < 0.12
        excess[level] = np.hypot(*(mean - shift)) / np.hypot(*shift)
    assert excess[0] < 0.07 and excess[2] < 0.07
    sim = i2a.similarity(reference, current)
    assert np.hypot(sim.dx - shift[0], sim.dy - shift[1]) / np.hypot(*shift) > 1.4 * excess[2]


def test_tracked_similarity_follows_a_climb_far_beyond_the_cold_start_range(scene):
    # A level camera climbing from 1 m to 1.45 m in 1 cm steps: the image shrinks by
    # h0 / h, so the scale change is s = h0 / h - 1 (geometry, exact for a pinhole over flat
    # ground). Tracking (each fit started from the last similarity) must follow it to 1 % of
    # s all the way (1 % of s at 45 % is 0.6 cm of height at 1.45 m), where a cold start from
    # the translation alone holds only to ~20 %. Catches: a warm start that drops the scale or
    # rotation (then the fit restarts from s = 0 and locks onto a wrong scale past ~20 %).
    _, renderer = scene
    i2a = sh.I2A.accurate()
    snap = sh.Snapshot(i2a)
    snap.capture(renderer.render(START, LEVEL))
    for height in np.arange(1.0, 1.4501, 0.01):
        sim = snap.similarity(renderer.render(np.array([START[0], START[1], -height]), LEVEL))
        assert sim.valid
        s_true = 1.0 / height - 1.0
        assert sim.scale == pytest.approx(s_true, rel=0.01, abs=1e-3)
        # No translation and no turn: both below half a pixel (the turn at the image edge).
        assert np.hypot(sim.dx, sim.dy) < 0.5
        assert abs(sim.rotation) * 200.0 < 0.5


@pytest.mark.parametrize("tilt_deg", [(-4.0, 0.0), (-4.0, 2.0), (3.0, -2.0)])
@pytest.mark.parametrize("turn_deg", [-10.0, 10.0])
def test_derotation_turns_the_reference_tilt_with_the_heading(scene, tilt_deg, turn_deg):
    # Same position, a heading change at a constant tilt (the trim roll is -4.2 deg): the
    # camera did not move, so after derotation the displacement must be zero. The tilt's
    # offset in the reference image is fixed on the ground and turns with the heading; the
    # plain difference f * (roll, pitch) - f * (roll0, pitch0) is zero here and leaves the
    # whole turned offset, f |tilt| |turn| (~4 px at 4 deg and 10 deg). Bound: 1 px (0.3 cm at
    # 1 m, a third of the 1 cm bound). Catches: the turn left out or turned the wrong way.
    camera, renderer = scene
    i2a = sh.I2A.accurate()
    e0 = np.radians([tilt_deg[0], tilt_deg[1], 0.0])
    e1 = np.radians([tilt_deg[0], tilt_deg[1], turn_deg])
    reference = i2a.prepare(renderer.render(START, e0))
    sim = i2a.similarity(reference, renderer.render(START, e1))
    shift = sh.vision.attitude_shift_px(e1, e0, camera.focal_px)
    assert np.hypot(sim.dx - shift[0], sim.dy - shift[1]) < 1.0
    turned_offset = camera.focal_px * np.hypot(*e0[:2]) * 2 * abs(np.sin(np.radians(turn_deg) / 2))
    assert turned_offset > 3.0   # the test discriminates: the unturned formula would be this far off


def test_attitude_shift_refuses_bad_input():
    with pytest.raises(ValueError, match="euler"):
        sh.vision.attitude_shift_px([0.0, 0.0], [0.0, 0.0, 0.0], 346.0)
    with pytest.raises(ValueError, match="euler_ref"):
        sh.vision.attitude_shift_px([0.0, 0.0, 0.0], [np.nan, 0.0, 0.0], 346.0)
    with pytest.raises(ValueError, match="focal_px"):
        sh.vision.attitude_shift_px([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.0)
