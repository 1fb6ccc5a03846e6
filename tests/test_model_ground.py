"""Ground contact: static sink, landing, take-off (our addition; the paper flies no ground)."""
from __future__ import annotations

import numpy as np
import pytest

import snaphover as sh

GROUND = sh.HelicopterParams(ground_contact=True)


def test_resting_on_the_skids_sinks_by_weight_over_stiffness():
    p = GROUND
    h = sh.Helicopter(p)
    assert h.on_ground()
    hist = h.run(2000)  # 2 s, rotor stopped
    assert hist.finite
    assert hist.z[-1] == pytest.approx(-(p.skid_height - p.mass * p.gravity / p.ground_stiffness), abs=1e-9)
    assert np.max(np.abs(hist.data[:, 3:12])) < 1e-9  # nothing moves
    # The accelerometer reads the ground reaction: -g along body z.
    np.testing.assert_allclose(h.specific_force_body(), [0.0, 0.0, -p.gravity], atol=1e-9)


def test_drop_lands_and_settles_without_going_through_the_ground():
    p = GROUND
    h = sh.Helicopter(p)
    s = h.resting_on_ground()
    s.position_ned = np.array([0.0, 0.0, -0.3])
    s.euler = np.array([0.05, -0.03, 0.4])
    h.reset(s)
    hist = h.run(3000)
    assert hist.finite
    # Falling 0.25 m hits at ~2.2 m/s: the skid springs compress by at most a few cm.
    assert np.max(hist.z) < 0.0
    assert hist.z[-1] == pytest.approx(-(p.skid_height - p.mass * p.gravity / p.ground_stiffness), abs=1e-4)
    assert abs(hist.phi[-1]) < 1e-3 and abs(hist.theta[-1]) < 1e-3


def test_rotor_spin_up_lifts_off():
    # The ideal drivetrain: with the DC motor an open-loop spin-up from rest, tail held, spins
    # the fuselage on its skids by the reaction I_r Omega' (tests/test_model_drivetrain.py).
    params = sh.HelicopterParams(ground_contact=True, drivetrain="ideal")
    h = sh.Helicopter(params)
    trim = sh.Helicopter(sh.HelicopterParams(drivetrain="ideal")).trim_hover()
    command = trim.controls.to_array()
    command[2] += 15.0  # a little above hover speed
    hist = h.run(3000, command)
    assert hist.finite
    assert hist.z[-1] < -0.3  # climbed
    assert not h.on_ground()


def test_trim_height_must_clear_the_skids():
    with pytest.raises(ValueError, match="height"):
        sh.Helicopter(GROUND).trim_hover(height=0.02)
    assert sh.Helicopter().trim_hover(height=0.0).residual < 1e-9  # no ground by default
    assert not sh.HelicopterParams().ground_contact
