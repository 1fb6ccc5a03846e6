"""The snapshot's lock check: a registration that lands in a wrong minimum is
detected from the registration itself (the correlation of the registered overlap), re-acquired
from zero, or reported lost as NaN, never returned as a confident wrong answer."""
from __future__ import annotations

import math

import numpy as np
import pytest

import snaphover as sh
from snaphover import vision
from snaphover.testing import procedural_texture

START = np.array([0.3, 0.2, -1.0])
LEVEL = np.zeros(3)


def _generated_ground(kind: str, seed: int):
    t = procedural_texture(kind, 512, seed)
    t = (t - t.min()) / np.ptp(t) * 255.0
    return sh.Ground.from_image(t.astype(np.uint8), 0.002)


GROUNDS = {
    "grass": lambda: sh.Ground.default(),
    "generated-band": lambda: _generated_ground("band", 3),
    "generated-brown": lambda: _generated_ground("brown", 4),
}


@pytest.fixture(scope="module", params=sorted(GROUNDS))
def scene(request):
    camera = sh.Camera()
    return request.param, camera, sh.Renderer(camera, GROUNDS[request.param]())


def _render_at(camera, renderer, shift_px):
    """The frame whose content is shifted by shift_px (+columns, +rows) from START's."""
    north, east = sh.image_to_body(shift_px[0], shift_px[1], camera.focal_px, 1.0)
    return renderer.render(START + np.array([north, east, 0.0]), LEVEL)


def test_jumps_are_reacquired_or_flagged_never_wrong(scene):
    # Tracking at d1, then a jump of 60-125 px (dropped frames, a hard gust) to d2. The answer
    # must be right (within 0.5 px of the projection geometry) or NaN with the snapshot lost;
    # a valid answer more than 0.5 px off is a wrong lock and must never happen. A jump whose
    # target is within the from-zero coarse search (5 coarsest-level px = 80 px) must be
    # re-acquired, not just flagged. Catches: no check (the warm start's wrong minimum is
    # returned), a check that passes wrong overlaps, and no re-acquisition from zero. Checked
    # by hand: with LockParams.enabled = False the grass and the band texture return wrong
    # locks here (e.g. a true (110, -37) px as (11, -37)); the smooth brown field has none.
    name, camera, renderer = scene
    rng = np.random.default_rng(12)
    wrong, lost_in_range = [], []
    for _ in range(24):
        snap = vision.Snapshot(sh.I2A.accurate())
        snap.capture(renderer.render(START, LEVEL))
        d1 = rng.uniform(-20, 20, 2)
        assert np.hypot(*(np.array(snap.displacement(_render_at(camera, renderer, d1))) - d1)) < 0.5
        angle, size = rng.uniform(0, 2 * np.pi), rng.uniform(60, 125)
        d2 = d1 + size * np.array([np.cos(angle), np.sin(angle)])
        shift = snap.displacement(_render_at(camera, renderer, d2))
        if shift.valid:
            if np.hypot(shift.dx - d2[0], shift.dy - d2[1]) > 0.5:
                wrong.append((d1, d2, tuple(shift)))
        else:
            assert math.isnan(shift.dx) and snap.lost
            if np.abs(d2).max() < 70:
                lost_in_range.append(d2)
    assert not wrong, f"{name}: wrong locks {wrong}"
    assert not lost_in_range, f"{name}: jumps inside the search range not re-acquired: {lost_in_range}"


def test_unrelated_ground_is_lost_then_reacquired():
    # A frame of a different ground (a wrong texture under the camera) has no correct match:
    # lost, NaN. The next frame of the right ground is re-acquired from zero. Catches: a check
    # that trusts any converged registration, and a tracker that stays lost.
    camera = sh.Camera()
    grass = sh.Renderer(camera, sh.Ground.default())
    other = sh.Renderer(camera, _generated_ground("pink", 9))
    snap = vision.Snapshot(sh.I2A.accurate())
    snap.capture(grass.render(START, LEVEL))
    assert not snap.lost   # a fresh snapshot is not lost
    assert snap.displacement(_render_at(camera, grass, (3.0, -2.0))).valid
    shift = snap.displacement(other.render(START, LEVEL))
    assert not shift.valid and snap.lost and math.isnan(shift.dx)
    assert snap.last_match.state == vision.LockState.lost
    back = snap.displacement(_render_at(camera, grass, (5.0, 1.0)))
    assert back.valid and not snap.lost
    assert snap.last_match.state == vision.LockState.reacquired
    assert np.hypot(back.dx - 5.0, back.dy - 1.0) < 0.5


def test_registration_correlation_of_a_correct_and_a_wrong_registration():
    # Geometry: a frame against itself correlates exactly 1 over the whole image; the same
    # frame registered 40 px off correlates like unrelated texture, below the default check.
    camera = sh.Camera()
    renderer = sh.Renderer(camera, sh.Ground.default())
    i2a = sh.I2A.accurate()
    a = i2a.prepare(renderer.render(START, LEVEL))
    ncc, overlap = vision.registration_correlation(a, a, vision.Similarity(0.0, 0.0))
    assert ncc == pytest.approx(1.0, abs=1e-9) and overlap > 0.9
    ncc, overlap = vision.registration_correlation(a, a, vision.Similarity(40.0, 0.0))
    assert ncc < vision.LockParams().min_correlation and 0.5 < overlap < 1.0
    assert math.isnan(vision.registration_correlation(a, a, vision.Similarity(math.nan, 0.0))[0])


def test_lock_params_refuse_bad_values():
    for field, value in (("min_correlation", 1.5), ("min_overlap", 0.0), ("level", -1),
                         ("wide_search_radius", 0)):
        p = vision.LockParams()
        setattr(p, field, value)
        with pytest.raises(ValueError, match=field):
            p.validate()
        with pytest.raises(ValueError, match=field):
            vision.Snapshot(sh.I2A.accurate(), lock=p)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_2d_gust_runs_never_flag_a_correct_snapshot(seed):
    # The check must not fire on a loop that tracks correctly: in the 2D gust runs (similarity
    # registration, lock check on) every snapshot frame is trusted ("tracking") and its
    # correlation is recorded. Catches: a threshold too strict for real flight (height swings
    # of 25 %, tilts of 10 deg, vibration), which would drop position feedback for nothing.
    from snaphover import scenarios

    r = scenarios.snapshot_2d(seed=seed).run()
    k = r.snapshot_index()
    lock = r["snapshot_lock"]
    assert np.isnan(lock[:k]).all()
    assert (lock[k:] == int(vision.LockState.tracking.value)).all()
    assert (r["snapshot_correlation"][k:] >= r.config["snapshot_lock"]["min_correlation"]).all()


def test_a_refused_frame_leaves_the_tracker_as_it_was():
    # Bad input gives a clear exception and leaves the object usable: a frame of the wrong
    # shape is refused (ValueError) and the next good frame is tracked as the first one
    # (state "tracking", not "reacquired"). Catches: state advanced before the refusal.
    camera = sh.Camera()
    renderer = sh.Renderer(camera, sh.Ground.default())
    snap = vision.Snapshot(sh.I2A.accurate())
    snap.capture(renderer.render(START, LEVEL))
    with pytest.raises(ValueError, match="differ in shape"):
        snap.displacement(np.zeros((300, 300), np.uint8))
    shift = snap.displacement(_render_at(camera, renderer, (2.0, 1.0)))
    assert shift.valid and snap.last_match.state == vision.LockState.tracking
    assert np.hypot(shift.dx - 2.0, shift.dy - 1.0) < 0.5
