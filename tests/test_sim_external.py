"""Your own parts in the loop: set_estimate, set_attitude_command, set_controls.

Each input replaces one stage from the next frame on and holds until replaced. The checks are
physical (signs of the response, a hover held or lost) and structural (the render-ahead overlap
gives the same result with external inputs as the serial order).
"""
from __future__ import annotations

import numpy as np
import pytest

from snaphover import scenarios


def hover(**overrides):
    """The 2D scenario's vehicle in hover at 1 m without camera or gusts (fast, deterministic)."""
    settings = {"duration": 3.0, "camera_enabled": False, "horizontal_source": "truth", "wind_enabled": False,
                "vibration_enabled": False, "initial_velocity_ned": [0.0, 0.0, 0.0], "snapshot_trigger": "never"}
    settings.update(overrides)
    return scenarios.get("snapshot-2d", seed=0, overrides=settings)


def test_an_external_estimator_feeds_the_built_in_outer_loop():
    # Catches: an external estimate that is ignored or used with the wrong sign. Fed with truth
    # (one frame old, as any estimator's output is), the built-in outer loop must fly like the
    # truth-feedback loop it is otherwise (a second method): back to the start from 2 m/s with the
    # same overshoot to within 10 %; never told anything (the estimate stays "at rest at the
    # origin") it does not brake and drifts away.
    settings = {"initial_velocity_ned": [2.0, 0.0, 0.0], "duration": 8.0}
    truth = hover(horizontal_source="truth", **settings).build()
    truth.run()
    fed = hover(horizontal_source="external", **settings).build()
    while not fed.finished:
        o = fed.step_frame()
        fed.set_estimate(position_ne=o.truth["position"][:2], velocity_ne=o.truth["velocity"][:2])
    blind = hover(horizontal_source="external", **settings).build()
    blind.run()
    x_truth, x_fed = truth.telemetry()["position"], fed.telemetry()["position"]
    assert fed.status == "ok"
    assert abs(x_fed[:, 0].max() - x_truth[:, 0].max()) < 0.1 * x_truth[:, 0].max()
    assert np.linalg.norm(x_fed[-1, :2]) < 0.05 and np.linalg.norm(fed.telemetry()["velocity"][-1, :2]) < 0.05
    assert np.linalg.norm(blind.telemetry()["position"][-1, :2]) > 5.0


def test_attitude_command_tilts_the_vehicle_the_way_it_says():
    # Geometry: roll right (+) tilts the thrust to the right, accelerating east at heading 0;
    # pitch nose down (-) accelerates north. The built-in attitude loop flies the command.
    # Catches: a command that is ignored (the outer loop's instead) or reaches the wrong axis or sign.
    for roll, pitch, axis, sign in ((0.05, 0.0, 1, +1), (0.0, -0.05, 0, +1)):
        loop = hover(duration=1.0).build()
        loop.step_frame()
        trim_velocity = loop.telemetry()["velocity"][-1][axis]
        loop.set_attitude_command(roll + loop.trim_euler[0], pitch + loop.trim_euler[1], 0.0, height=1.0)
        while not loop.finished:
            loop.step_frame()
        tel = loop.telemetry()
        assert sign * (tel["velocity"][-1][axis] - trim_velocity) > 0.2
        # the attitude loop follows the command (to within its steady error)
        np.testing.assert_allclose(tel["euler"][-1][0], roll + loop.trim_euler[0], atol=0.02)


def test_raw_controls_replace_the_controller():
    # Physics: the trim controls held in calm air keep the hover for a while; a rotor speed above
    # trim gives more thrust than weight: the vehicle climbs. Catches: raw commands that the
    # controller's output overwrites (the height loop would hold 1 m instead of climbing).
    loop = hover(duration=1.0).build()
    trim = loop.trim_controls
    loop.set_controls(*trim)
    while not loop.finished:
        loop.step_frame()
    z = loop.telemetry()["position"][:, 2]
    assert np.abs(z[-1] - z[0]) < 0.05
    commands = loop.telemetry()["command"]
    np.testing.assert_array_equal(commands[-1], trim)  # what the servos were given
    climb = hover(duration=1.0).build()
    climb.set_controls(trim[0], trim[1], trim[2] + 20.0, trim[3])
    while not climb.finished:
        climb.step_frame()
    assert climb.telemetry()["position"][-1, 2] < z[0] - 0.05  # NED: up is negative


def test_external_inputs_give_the_same_result_with_and_without_the_render_overlap():
    # Catches: a render-ahead prediction that uses a command given after its frame was queued.
    # The 40 ms delay decides the pose two frames on, so the rendered frames, and everything
    # measured from them, are the same as in the serial order. With the camera and vision on.
    results = []
    for overlap in (True, False):
        loop = scenarios.get("snapshot-2d", seed=3, overrides={"duration": 1.0, "overlap_render": overlap}).build()
        trim = loop.trim_controls
        rng = np.random.default_rng(0)
        k = 0
        while not loop.finished:
            loop.step_frame()
            k += 1
            if k == 10:
                loop.set_attitude_command(0.03, -0.02, 0.1, height=1.05)
            if k == 25:
                loop.clear_attitude_command()
            if k >= 35:
                loop.set_controls(trim[0] + 0.002 * rng.normal(), trim[1], trim[2] + rng.normal(), trim[3])
        results.append(loop.telemetry())
        assert loop.timing["serial_renders"] == (1 if overlap else 50)
    for key in results[0]:
        np.testing.assert_array_equal(results[0][key], results[1][key], err_msg=key)


@pytest.mark.parametrize("call, words", [
    (lambda l: l.set_estimate(position_ne=[0.0, float("nan")]), "finite"),
    (lambda l: l.set_estimate(velocity_ne=[1.0, 2.0, 3.0]), "2 floats"),
    (lambda l: l.set_estimate(height=-1.0), "height"),
    (lambda l: l.set_attitude_command(2.0, 0.0, 0.0), "roll"),
    (lambda l: l.set_attitude_command(0.0, 0.0, float("nan")), "yaw"),
    (lambda l: l.set_controls(0.0, 0.0, 1e4, 0.0), "rotor_speed"),
    (lambda l: l.set_controls(1.0, 0.0, 300.0, 0.0), "cyclic"),
    (lambda l: l.set_controls(0.0, 0.0, 300.0, float("nan")), "finite"),
])
def test_bad_external_input_raises_and_changes_nothing(call, words):
    loop = hover(horizontal_source="external", duration=0.2).build()
    before = (loop.external_estimate.position_ne.copy(), loop.external_estimate.height)
    with pytest.raises(ValueError, match=words):
        call(loop)
    np.testing.assert_array_equal(loop.external_estimate.position_ne, before[0])
    assert loop.external_estimate.height == before[1]
    reference = hover(horizontal_source="external", duration=0.2).build()
    loop.run()
    reference.run()
    np.testing.assert_array_equal(loop.telemetry()["position"], reference.telemetry()["position"])
