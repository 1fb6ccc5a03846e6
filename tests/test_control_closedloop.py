"""The shipped (tuned) gains in the closed loop's truth-feedback mode (sim::ClosedLoop without a
camera, cpp/sim/): issue 6's nonlinear acceptance in the loop the scenarios run, and agreement
with the controller's own truth loop (snaphover.control.fly_truth), an independent
implementation of the same multi-rate plumbing."""
from __future__ import annotations

import numpy as np
import pytest

import snaphover as sh
from snaphover import scenarios


def _truth(**kw):
    base = dict(camera_enabled=False, horizontal_source="truth", initial_velocity_ned=[0.0, 0.0, 0.0],
                wind_enabled=False, vibration_enabled=False)
    base.update(kw)
    scenario = scenarios.snapshot_2d(**base)
    scenario.config.controller = sh.ControllerConfig.default()  # the shipped gains, not the scenario's
    return scenario


@pytest.mark.parametrize("offset", [(0.1, 0.0), (0.0, 0.1), (-0.07, 0.07)])
def test_shipped_gains_return_from_10_cm_within_1_cm_in_5_s(offset):
    r = _truth(initial_position_ne=list(offset), duration=6.0).run()
    assert r.ok, r.status
    distance = np.hypot(r.position[:, 0], r.position[:, 1])
    assert distance[0] == pytest.approx(np.hypot(*offset))
    assert distance[r.t >= 5.0].max() < 0.01
    assert np.abs(r.height - 1.0).max() < 0.05


def test_closed_loop_truth_mode_agrees_with_fly_truth():
    r = _truth(initial_position_ne=[0.1, 0.0], duration=5.0).run()
    hist = sh.control.fly_truth(duration=5.0, offset_ned=(0.1, 0.0, 0.0))
    for column, name in ((0, "x"), (1, "y"), (2, "z")):
        model = np.interp(r.dyn_t, hist.t, hist[name])
        assert np.abs(model - r.dyn_position[:, column]).max() < 1e-4  # measured 4e-6 m


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_shipped_gains_hold_1_m_hover_in_dryden_w20_5(seed):
    r = _truth(seed=seed, duration=20.0, wind_enabled=True, w20=5.0).run()
    assert r.ok, r.status
    horizontal = np.hypot(r.position[:, 0], r.position[:, 1])
    # Measured (seeds 0-2): horizontal max 2.7-4.2 cm; height within 0.23-0.37 m; heading
    # range 30-55 deg (the delay-bound yaw loop; the paper reports < 4 deg of heading variation).
    assert horizontal.max() < 0.1
    assert np.abs(r.height - 1.0).max() < 0.5
    assert r.summary()["heading_range_deg"] < 90.0
