"""The shipped (tuned) gains in the closed loop's truth-feedback mode (sim::ClosedLoop without a
camera, cpp/sim/): the nonlinear acceptance of the gains in the loop the scenarios run, and agreement
of that loop (also behind snaphover.control.fly_truth) with an independent step-by-step Python
implementation of the same multi-rate plumbing (model and controller bindings only)."""
from __future__ import annotations

import numpy as np
import pytest

import snaphover as sh
from snaphover import acceptance, scenarios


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


def _reference_truth_loop(offset_ned, duration, outer_period=0.02):
    """The truth-feedback loop written out in Python, one binding call per step: outer loop at
    the first step and every outer_period with the NED position error and velocity, inner loop
    every step with truth attitude, rates, height error (up) and climb rate, still air."""
    heli = sh.Helicopter()
    trim = heli.trim_hover(1.0, 0.0)
    config = sh.ControllerConfig.default().with_trim(trim, heli.linearize(trim), heli.params)
    controller = sh.CascadedController(config)
    state = trim.state
    target = np.array(state.position_ned, dtype=float)
    state.position_ned = target + np.asarray(offset_ned, dtype=float)
    heli.reset(state, trim.controls)
    n, every = int(round(duration / heli.dt)), int(round(outer_period / heli.dt))
    positions = [np.array(heli.state.position_ned)]
    for k in range(n):
        s = heli.state
        phi, theta, psi = s.euler
        cf, sf, ct, st, cp, sp = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
        body_to_ned = np.array([[ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
                                [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
                                [-st, sf * ct, cf * ct]])
        v = body_to_ned @ np.asarray(s.velocity_body)
        error = target - np.asarray(s.position_ned)
        if k % every == 0:
            controller.update_outer(error[:2], v[:2], psi, outer_period)
        command = controller.update_inner(s.euler, s.rates_body, -error[2], -v[2], -psi, heli.dt)
        assert heli.step(command)
        positions.append(np.array(heli.state.position_ned))
    return heli.dt * np.arange(n + 1), np.array(positions)


def test_fly_truth_agrees_with_an_independent_step_by_step_loop():
    t, reference = _reference_truth_loop((0.1, 0.0, 0.05), duration=1.5)
    hist = sh.control.fly_truth(duration=1.5, offset_ned=(0.1, 0.0, 0.05))
    assert hist.finite and len(hist) == len(t)
    moved = np.abs(reference - reference[0]).max(axis=0)
    assert moved[0] > 0.02 and moved[2] > 0.01  # the comparison covers a real transient
    for column, name in ((0, "x"), (1, "y"), (2, "z")):
        # Measured 1.5e-5 m (y): the closed loop's outer loop reads the IMU heading sampled one
        # step before the frame, the reference the current one.
        assert np.abs(hist[name] - reference[:, column]).max() < 1e-4


def test_scenario_truth_mode_agrees_with_fly_truth():
    r = _truth(initial_position_ne=[0.1, 0.0], duration=5.0).run()
    hist = sh.control.fly_truth(duration=5.0, offset_ned=(0.1, 0.0, 0.0))
    for column, name in ((0, "x"), (1, "y"), (2, "z")):
        model = np.interp(r.dyn_t, hist.t, hist[name])
        assert np.abs(model - r.dyn_position[:, column]).max() < 1e-9  # the same loop from two front ends (measured 3e-17 m)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_shipped_gains_hold_1_m_hover_in_dryden_w20_5(seed):
    # Catches: a horizontal loop that does not hold (sign or gain), a height loop that lets the
    # gusts carry the vehicle to the ground, and a yaw loop that does not act: with yaw kp = ki =
    # kd = 0 (the second run, same gusts) the heading drifts with every torque gust, and a working
    # loop must keep it to a small fraction of that drift.
    r = _truth(seed=seed, duration=20.0, wind_enabled=True, w20=5.0).run()
    assert r.ok, r.status
    horizontal = np.hypot(r.position[:, 0], r.position[:, 1])
    assert horizontal.max() < acceptance.HOLD  # the vision loop's acceptance bound; truth feedback does no worse
    assert np.abs(r.height - 1.0).max() < 0.5  # never half-way to the ground
    free = _truth(seed=seed, duration=20.0, wind_enabled=True, w20=5.0)
    free.config.controller.yaw = sh.PidGains(kp=0.0, ki=0.0, kd=0.0)
    drift = free.run()
    held, unheld = r.summary()["heading_range_deg"], drift.summary()["heading_range_deg"]
    assert (not drift.ok) or held < 0.25 * unheld, (held, unheld)  # a run that tumbles has drifted
