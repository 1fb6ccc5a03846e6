"""ITAE tuning on the linear hover models: stability, settling, improvement over the start,
consistency of .itae with .step_response(), agreement of the tuning's simulation with the C++
controller, and bad input."""
from __future__ import annotations

import math
import pathlib
import sys

import numpy as np
import pytest

import snaphover as sh
from snaphover import tuning
from snaphover.tuning.loop import _LoopMatrices, _simulate  # internals under test
from snaphover.tuning.search import _parse_x0, _vector  # internals under test

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import test_control  # noqa: E402  (reuses its C++-controller-on-the-linear-model loop)

CHANNELS = ("lateral", "longitudinal")


@pytest.fixture(scope="module", params=tuning.ALL_CHANNELS)
def result(request) -> tuning.TuningResult:
    return tuning.tune_itae(request.param, progress=False)


def test_tuned_loop_is_stable(result):
    assert result.stable
    # Strictly inside the left half-plane, not a numerically-zero integrator pole.
    assert result.closed_loop_poles.real.max() < -1e-3
    assert result.damping >= result.min_damping - 1e-3


def test_tuned_step_response_settles_within_two_percent(result):
    t, y = result.step_response()
    assert t[0] == 0.0 and t[-1] == pytest.approx(result.spec.horizon - result.spec.dt)
    settle = result.settling_time(0.02)
    assert settle < 3.0
    assert np.all(np.abs(y[t >= settle] - 1.0) <= 0.02)
    assert abs(y[-1] - 1.0) < 0.01


def test_tuned_itae_is_lower_than_the_start(result):
    assert result.itae < result.initial_itae
    assert result.itae < 0.5 * result.initial_itae  # a real improvement, not a rounding one


def test_itae_recomputed_from_the_step_response_agrees(result):
    t, y = result.step_response()
    trapezoid = float(np.trapezoid(t * np.abs(1.0 - y), t)) if hasattr(np, "trapezoid") else float(np.trapz(t * np.abs(1.0 - y), t))
    assert trapezoid == pytest.approx(result.itae, rel=0.01)
    t0, y0 = result.step_response(initial=True)
    assert float(np.sum(t0 * np.abs(1 - y0)) * (t0[1] - t0[0])) == pytest.approx(result.initial_itae, rel=1e-9)


def test_shipped_defaults_are_the_tuned_gains(result):
    shipped = sh.ControllerConfig.default()
    for name, gains in result.gains.items():
        for field in ("kp", "ki", "kd"):
            assert getattr(getattr(shipped, name), field) == pytest.approx(getattr(gains, field), rel=1e-6), (
                f"{name}.{field}: run scripts/tune_gains.py to regenerate the shipped gains"
            )


def _unlimited(config: sh.ControllerConfig) -> sh.ControllerConfig:
    config = config.copy()
    for name in sh.control.PID_NAMES:
        g = getattr(config, name)
        g.output_limit = math.inf
        g.integral_limit = math.inf
    return config


@pytest.mark.parametrize("latency", [0, 2])
@pytest.mark.parametrize("channel", CHANNELS)
def test_tuning_simulation_equals_the_cpp_controller(channel, latency, monkeypatch):
    """The tuning mirrors the C++ PID law: stepping the C++ CascadedController on the same
    linear model gives the same response to rounding (limits off, paper matrices)."""
    gains = _parse_x0(channel, {"inner_kp": 0.1, "outer_kd": 0.5})
    spec = tuning.loop_spec(channel, source="paper", horizon=4.0, outer_latency=latency)
    t, y, _ = _simulate(spec, _LoopMatrices(spec), gains)
    config = _unlimited(sh.ControllerConfig())
    inner, outer, _ = tuning.CHANNELS[channel]
    for name, (kp, ki, kd) in ((inner, gains[:3]), (outer, gains[3:])):
        g = getattr(config, name)
        g.kp, g.ki, g.kd = kp, ki, kd
    monkeypatch.setattr(test_control.sh, "CascadedController", lambda: sh._core.CascadedController(config))
    y_cpp = test_control._closed_loop_step(channel, seconds=4.0, yaw=0.7, latency=latency)
    # The C++ loop records the position after each step: y_cpp[k] = y[k + 1].
    np.testing.assert_allclose(y[1:], y_cpp[:-1], rtol=0, atol=1e-10)


def _single_loop_cpp(channel: str, gains, seconds: float) -> np.ndarray:
    """Unit step of the height or heading loop: the C++ controller on the model's linear
    [w, Omega] resp. [r, Y_tr] block with servo lag and delay, 1 kHz."""
    import collections

    import scipy.linalg

    spec = tuning.loop_spec(channel, horizon=seconds)
    a, b = spec.a, spec.b
    nc = a.shape[0]  # the core block: [w, Omega]; [r, Y_tr] (+ Omega for the dc_motor drivetrain)
    n = nc + 2  # core, servo, output
    ac = np.zeros((n, n))
    ac[:nc, :nc] = a
    ac[:nc, nc] = b
    ac[nc, nc] = -1.0 / spec.servo_tau
    ac[nc + 1, 0] = -1.0 if channel == "height" else 1.0  # dh/dt = -w ; dpsi/dt = r
    bc = np.zeros(n)
    bc[nc] = 1.0 / spec.servo_tau
    phi = scipy.linalg.expm(np.block([[ac, bc[:, None]], [np.zeros((1, n + 1))]]) * spec.dt)
    ad, bd = phi[:n, :n], phi[:n, n]
    config = _unlimited(sh.ControllerConfig())
    g = getattr(config, channel)
    g.kp, g.ki, g.kd = gains
    ctl = sh._core.CascadedController(config)
    trim = config.trim
    delay = collections.deque([0.0] * spec.delay_steps)
    x = np.zeros(n)
    out = []
    o = nc + 1
    for _ in range(int(round(seconds / spec.dt))):
        if channel == "height":
            c = ctl.update_inner([0, 0, 0], [0, 0, 0], 1.0 - x[o], -x[0], 0.0, spec.dt)
            delay.append(c.rotor_speed - trim.rotor_speed)
        else:
            c = ctl.update_inner([0, 0, x[o]], [0, 0, x[0]], 0.0, 0.0, 1.0 - x[o], spec.dt)
            delay.append(c.tail_thrust - trim.tail_thrust)
        x = ad @ x + bd * delay.popleft()
        out.append(x[o])
    return np.array(out)


@pytest.mark.parametrize("channel", ["height", "yaw"])
def test_single_loop_tuning_simulation_equals_the_cpp_controller(channel):
    gains = _parse_x0(channel, None)
    spec = tuning.loop_spec(channel, horizon=4.0)
    t, y, _ = _simulate(spec, _LoopMatrices(spec), gains)
    y_cpp = _single_loop_cpp(channel, gains, 4.0)
    np.testing.assert_allclose(y[1:], y_cpp[:-1], rtol=0, atol=1e-10)
    assert 0.8 < y[-1] < 1.3  # and the signs close the loop the right way (start gains: slow)


def test_unstable_candidate_has_a_large_sloped_cost_and_its_poles_predict_the_growth():
    spec = tuning.loop_spec("lateral", source="paper", horizon=3.0)
    mats = _LoopMatrices(spec)
    base = _parse_x0("lateral", None)
    costs = []
    for kd in (0.02, 0.03):  # too much rate feedback for the 40 ms delay
        g = base.copy()
        g[2] = kd
        cost, itae, worst = tuning.itae_cost(spec, g, 0.0, mats)
        assert worst > 0 and math.isinf(itae)
        assert cost == pytest.approx(1e3 + 1e3 * worst)
        costs.append((cost, g, worst))
    assert costs[1][0] > costs[0][0]  # sloped: more unstable costs more
    # The simulated response grows at the rate of the most unstable pole.
    _, g, worst = costs[0]
    t, y, _ = _simulate(spec, mats, g)
    env = np.log(np.abs(y - 1.0) + 1e-300)
    late = t > 1.5
    # Upper envelope slope over the last 1.5 s.
    peaks = [env[late][i : i + 100].max() for i in range(0, late.sum() - 100, 100)]
    slope = np.polyfit(np.arange(len(peaks)) * 0.1, peaks, 1)[0]
    assert slope == pytest.approx(worst, rel=0.15)


def test_tuning_is_deterministic():
    a = tuning.tune_itae("longitudinal", maxiter=40, progress=False)
    b = tuning.tune_itae("longitudinal", maxiter=40, progress=False)
    np.testing.assert_array_equal(a.gain_vector, b.gain_vector)
    assert a.itae == b.itae


def test_apply_writes_the_channel_pids():
    res = tuning.tune_itae("lateral", maxiter=5, progress=False)
    cfg = res.apply(sh.ControllerConfig())
    assert cfg.roll.kp == res.gains["roll"].kp and cfg.y.kd == res.gains["y"].kd
    assert cfg.pitch == sh.ControllerConfig().pitch and cfg.x == sh.ControllerConfig().x


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"channel": "vertical"}, "channel"),
        ({"x0": [0.1, 0.1, 0.01, 1.0, 0.1, -0.5]}, "outer_kd"),
        ({"x0": [0.1, math.nan, 0.01, 1.0, 0.1, 0.5]}, "inner_ki"),
        ({"x0": [0.1, 0.1]}, "6 gains"),
        ({"x0": {"inner_kq": 1.0}}, "inner_kq"),
        ({"x0": {"inner_ki": 1e-4}}, "bounds"),
        ({"bounds": {"outer_kp": (2.0, 1.0)}}, "outer_kp"),
        ({"min_damping": 1.5}, "min_damping"),
        ({"horizon": -1.0}, "horizon"),
        ({"delay": math.nan}, "delay"),
        ({"outer_period": 0.0205}, "outer_period"),
        ({"maxiter": 0}, "maxiter"),
        ({"source": "wind tunnel"}, "source"),
        ({"channel": "height", "source": "paper"}, "no linear model"),
        ({"outer_latency": -1}, "outer_latency"),
        ({"channel": "yaw", "outer_latency": 1}, "cascaded"),
        ({"channel": "yaw", "x0": [0.01, 0.01, 0.01, 1.0, 1.0, 1.0]}, "3 gains"),
    ],
)
def test_bad_input_raises_value_error(kwargs, match):
    kwargs = dict(kwargs)
    channel = kwargs.pop("channel", "lateral")
    with pytest.raises(ValueError, match=match):
        tuning.tune_itae(channel, progress=False, **kwargs)


@pytest.mark.parametrize("channel", tuning.ALL_CHANNELS)
def test_linear_loop_predicts_the_nonlinear_small_step(channel):
    """The tuning's linear loop and the nonlinear helicopter under the C++ controller agree on
    a small step with the shipped gains (the model is linearised about this hover)."""
    config = sh.ControllerConfig.default()
    gains = _vector(channel, {n: getattr(config, n) for n in tuning.pid_names(channel)})
    spec = tuning.loop_spec(channel, horizon=4.0)
    t, y_lin, _ = _simulate(spec, _LoopMatrices(spec), gains)
    t_nl, y_nl, finite = tuning.nonlinear_step_response(channel, config, 0.02, 4.0)
    assert finite
    assert np.abs(y_nl - y_lin).max() < 0.03  # measured 0.002-0.018


def test_nonlinear_evaluation_tunes_and_is_consistent():
    res = tuning.tune_itae("longitudinal", evaluate="nonlinear", maxiter=40, progress=False)
    assert res.evaluate == "nonlinear" and res.step == tuning.NONLINEAR_STEP["longitudinal"]
    assert res.itae < res.initial_itae
    t, y = res.step_response()
    assert y[0] == pytest.approx(0.0, abs=1e-9)
    assert tuning.itae(t, y) == pytest.approx(res.itae, rel=1e-12)
    with pytest.raises(ValueError, match="evaluate"):
        tuning.tune_itae("lateral", evaluate="quantum", progress=False)
    with pytest.raises(ValueError, match="step_size"):
        tuning.tune_itae("lateral", step_size=0.1, progress=False)
    with pytest.raises(ValueError, match="step_size"):
        tuning.tune_itae("lateral", evaluate="nonlinear", step_size=-1.0, progress=False)


@pytest.mark.parametrize("channel", ["height", "yaw"])
def test_disturbance_objective_rejects_an_acceleration_step(channel):
    """objective="disturbance": ITAE of the deviation after a unit step of the output's
    acceleration entering at the plant; checked against an independent Euler simulation of the
    continuous loop (PID + delay + servo lag + the channel's own lag on the model's block)."""
    res = tuning.tune_itae(channel, objective="disturbance", progress=False, maxiter=300)
    assert res.objective == "disturbance" and res.stable and res.damping >= 0.3 - 1e-3
    assert res.itae < res.initial_itae
    t, y = res.disturbance_response()
    sign, scale = tuning.DISTURBANCE[channel]
    assert tuning.itae(t, y, 0.0) * scale == pytest.approx(res.itae, rel=1e-9)
    assert abs(y[-1]) < 1e-3 * np.abs(y).max()  # integral action: back to zero
    # The deviation goes the way the disturbance pushes (heading up / height up) first.
    assert y[np.argmax(np.abs(y))] > 0
    # .step_response() stays the reference step.
    ts, ys = res.step_response()
    assert ys[-1] == pytest.approx(1.0, abs=0.02)
    # Independent check: forward-Euler simulation of the continuous loop at 0.1 ms.
    a, b, _ = tuning.channel_model(channel, "model")
    g = res.gains[channel]
    dt, n_delay = 1e-4, 400
    x = np.zeros(a.shape[0])
    servo, out, integ = 0.0, 0.0, 0.0
    line = np.zeros(n_delay)
    out_sign = -1.0 if channel == "height" else 1.0  # height = integral of -w; heading of r
    rate_of = lambda x: out_sign * x[0]
    u_sign = -1.0 if channel == "yaw" else 1.0
    ys_ref = []
    for k in range(int(5.0 / dt)):
        e = -out
        integ += e * dt
        u = u_sign * (g.kp * e + g.ki * integ + g.kd * (-rate_of(x)))
        line = np.roll(line, -1)
        line[-1] = u
        servo += dt / 0.029 * (line[0] - servo)
        xdot = a @ x + b * servo
        xdot[0] += sign
        out += dt * rate_of(x)
        x = x + dt * xdot
        if k % 10 == 0:
            ys_ref.append(out)
    ys_ref = np.array(ys_ref)
    y5 = y[: len(ys_ref)]
    assert np.abs(y5 - ys_ref).max() < 0.05 * np.abs(ys_ref).max()


def test_disturbance_objective_bad_input():
    with pytest.raises(ValueError, match="objective"):
        tuning.tune_itae("yaw", objective="gust", progress=False)
    with pytest.raises(ValueError, match="disturbance"):
        tuning.tune_itae("lateral", objective="disturbance", progress=False)
    with pytest.raises(ValueError, match="linear"):
        tuning.tune_itae("yaw", objective="disturbance", evaluate="nonlinear", progress=False)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_lifted_loop_pid_law_is_the_cpp_pid(seed):
    # The PID law exists once: the tuner's linear rows (tuning.pid_rows, used for the inner and
    # the outer loop of the lifted model) against the C++ Pid that flies, on random errors,
    # error rates, gains, filter constants and steps (no limits: the linear model has none).
    rng = np.random.default_rng(seed)
    for _ in range(5):
        kp, ki, kd = rng.uniform(0.01, 5.0, 3)
        tau_d = float(rng.choice([0.0, rng.uniform(1e-3, 0.1)]))
        dt = float(rng.choice([1e-3, 0.02]))
        pid = sh.Pid(sh.PidGains(kp=kp, ki=ki, kd=kd, tau_d=tau_d))
        i_row, d_row, u_row = tuning.pid_rows(kp, ki, kd, tau_d, dt, np.array([1.0, 0, 0, 0]),
                                              np.array([0, 1.0, 0, 0]), 2, 3)
        integral = filtered = 0.0
        for _ in range(200):
            e, de = rng.normal(size=2)
            x = np.array([e, de, integral, filtered])
            u = float(u_row @ x)
            integral, filtered = float(i_row @ x), float(d_row @ x)
            assert pid.update(e, de, dt) == pytest.approx(u, rel=1e-12, abs=1e-12)
            assert pid.integral == pytest.approx(integral, rel=1e-12, abs=1e-12)
