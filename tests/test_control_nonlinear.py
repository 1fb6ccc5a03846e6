"""Acceptance of the shipped (tuned) gains on the nonlinear helicopter with truth feedback:
the full model with the 40 ms delay, servo lags and limits, flown by the C++ controller in one
C++ call (snaphover.control.fly_truth): return from a 0.1 m offset to within 1 cm in
5 s, and hold a 1 m hover against Dryden turbulence W20 = 5 m/s."""
from __future__ import annotations

import numpy as np
import pytest

import snaphover as sh


def _distance_from_target(hist) -> np.ndarray:
    return np.sqrt(hist["x"] ** 2 + hist["y"] ** 2 + (hist["z"] + 1.0) ** 2)


@pytest.mark.parametrize(
    "offset",
    [(0.1, 0.0, 0.0), (0.0, 0.1, 0.0), (-0.1, 0.0, 0.0), (0.0, 0.0, 0.1), (0.0, 0.0, -0.1), (0.06, -0.06, 0.05)],
)
def test_returns_from_a_10_cm_offset_to_within_1_cm_in_5_s(offset):
    hist = sh.control.fly_truth(duration=7.0, offset_ned=offset)
    assert hist.finite
    err = _distance_from_target(hist)
    assert err[0] == pytest.approx(np.linalg.norm(offset))
    assert np.all(err[hist.t >= 5.0] < 0.01), f"error at 5 s: {err[hist.t >= 5.0].max():.4f} m"


def test_heading_held_after_an_offset():
    hist = sh.control.fly_truth(duration=5.0, offset_ned=(0.1, 0.1, 0.1), yaw=1.0)
    assert hist.finite
    assert np.abs(hist["psi"][hist.t >= 4.0] - 1.0).max() < np.radians(1.0)
    assert np.all(_distance_from_target(hist)[hist.t >= 5.0] < 0.01)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_holds_a_1_m_hover_in_dryden_turbulence(seed):
    hist = sh.control.fly_truth(duration=20.0, w20=5.0, seed=seed)
    assert hist.finite and len(hist) == 20001
    horizontal = np.hypot(hist["x"], hist["y"])
    height = -hist["z"]
    # Measured (seeds 0-2): horizontal max 2.5-2.8 cm, rms ~1 cm; height within 0.24-0.37 m;
    # heading within 8-18 deg (the yaw loop is delay-bound; see snaphover.tuning.DEFAULT_BOUNDS).
    assert horizontal.max() < 0.1
    assert np.sqrt(np.mean(horizontal**2)) < 0.03
    assert np.abs(height - 1.0).max() < 0.5  # never near the ground
    assert np.abs(hist["psi"]).max() < np.radians(25)
    tilt = np.hypot(hist["phi"] - sh.ControllerConfig.default().trim.roll, hist["theta"])
    assert tilt.max() < np.radians(20)


def test_velocity_only_mode_damps_but_does_not_return():
    hist = sh.control.fly_truth(duration=5.0, offset_ned=(0.1, 0.0, 0.0), position_feedback=False)
    assert hist.finite
    # No position feedback: it stays near where it started (no restoring force), and still.
    assert abs(hist["x"][-1] - 0.1) < 0.03
    assert abs(hist["u"][-1]) < 0.01


def test_fly_truth_rejects_bad_input():
    with pytest.raises(ValueError, match="duration"):
        sh.control.fly_truth(duration=-1.0)
    with pytest.raises(ValueError, match="offset_ned"):
        sh.control.fly_truth(offset_ned=(0.0, np.nan, 0.0))
    with pytest.raises(ValueError, match="wind_ned"):
        sh.control.fly_truth(duration=0.01, wind=np.zeros((5, 3)))
    with pytest.raises(ValueError, match="outer_period"):
        sh.control.fly_truth(duration=0.01, outer_period=0.0215)
