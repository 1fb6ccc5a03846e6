"""The Gymnasium environment snaphover/SnapshotHover-v0."""
from __future__ import annotations

import subprocess
import sys
import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import snaphover.gym as sh_gym  # noqa: E402  (registers the environment)

SHORT = {"duration": 0.2}  # 10 frames


def make(**options):
    options.setdefault("overrides", SHORT)
    return gymnasium.make(sh_gym.ENV_ID, **options)


def test_import_snaphover_alone_does_not_import_gymnasium():
    code = "import sys, snaphover; print('gymnasium' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


@pytest.mark.parametrize("action", ["attitude", "velocity", "raw"])
def test_check_env_passes(action):
    from gymnasium.utils.env_checker import check_env

    env = make(action=action, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the unbounded Box warnings: measurements are unbounded
        check_env(env.unwrapped)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (400, 400, 3) and frame.dtype == np.uint8
    env.close()


def test_reset_is_deterministic_and_the_episode_ends_at_the_time_limit():
    env = make(observation=("image", "estimate"), image_size=(32, 48))
    obs_a, _ = env.reset(seed=5)
    assert set(obs_a) == {"image", "estimate"} and obs_a["image"].shape == (32, 48)
    rewards_a = []
    for _ in range(3):
        obs, reward, terminated, truncated, _ = env.step(np.array([0.1, -0.1], np.float32))
        rewards_a.append(reward)
    obs_b, _ = env.reset(seed=5)
    for key in obs_a:
        np.testing.assert_array_equal(obs_a[key], obs_b[key])
    rewards_b = [env.step(np.array([0.1, -0.1], np.float32))[1] for _ in range(3)]
    assert rewards_a == rewards_b
    steps, truncated, terminated = 3, False, False
    while not (truncated or terminated):
        _, _, terminated, truncated, info = env.step(env.action_space.sample())
        steps += 1
    assert truncated and not terminated and info["status"] == "ok" and steps == 9  # frames 1..9 after reset
    env.close()


def test_a_crash_terminates_the_episode():
    # Raw commands with no controller behind them: the rotor at its slowest and no attitude
    # control, the run diverges (it falls and tips over) well within its 3 s.
    env = make(action="raw", overrides={"duration": 3.0})
    env.reset(seed=0)
    terminated = truncated = False
    while not (terminated or truncated):
        _, reward, terminated, truncated, info = env.step(np.array([0.0, 0.0, -1.0, 0.0], np.float32))
    assert terminated and not truncated and " at t = " in info["status"]
    assert info["t"] < 2.99
    env.close()


def test_bad_options_and_actions_raise():
    with pytest.raises(ValueError, match="action"):
        make(action="thrust")
    with pytest.raises(ValueError, match="observation"):
        make(observation=("lidar",))
    env = make()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0], np.float32))
    with pytest.raises(ValueError, match="action space"):
        env.step(np.array([1.5, 0.0], np.float32))  # never clipped silently
    env.close()


def test_async_vector_env_with_two_workers_matches_sequential_stepping():
    # Two worker processes (spawned: llvmpipe's threads do not survive a fork) give the same
    # observations and rewards as the same seeds stepped one after the other here.
    seeds = [0, 1]
    actions = [np.array([[0.2, 0.0], [0.0, -0.2]], np.float32)] * 4
    sequential = []
    for i, seed in enumerate(seeds):
        env = make(observation=("vision", "estimate"))
        env.reset(seed=seed)
        sequential.append([env.step(a[i])[:2] for a in actions])
        env.close()
    fns = [lambda: make(observation=("vision", "estimate")) for _ in seeds]
    vec = gymnasium.vector.AsyncVectorEnv(fns, context="spawn")
    try:
        vec.reset(seed=seeds)
        for k, a in enumerate(actions):
            obs, reward, *_ = vec.step(a)
            for i in range(len(seeds)):
                assert reward[i] == sequential[i][k][1]
                for key in obs:
                    np.testing.assert_array_equal(obs[key][i], sequential[i][k][0][key])
    finally:
        vec.close()


# Calm air from rest at the hover point: what the actions do is then all that moves the vehicle.
CALM = {"duration": 3.0, "wind_enabled": False, "initial_velocity_ned": [0.0, 0.0, 0.0], "vibration_enabled": False}


def velocity_after(env, action, seconds):
    env.reset(seed=0)
    loop = env.unwrapped._loop
    for _ in range(int(round(seconds * 50))):
        env.step(np.asarray(action, dtype=np.float32))
    return np.asarray(loop.telemetry()["velocity"][-1])


def test_attitude_actions_move_the_vehicle_as_documented():
    # Heading 0 (body x north): a positive pitch (nose up) accelerates it backwards, south; a
    # positive roll (bank right) to its right, east. Against the zero action over 1 s.
    # Catches an action of the wrong sign or axis.
    env = make(action="attitude", observation=("estimate",), overrides=CALM)
    still = velocity_after(env, [0.0, 0.0], 1.0)
    pitched = velocity_after(env, [0.0, 0.5], 1.0) - still
    rolled = velocity_after(env, [0.5, 0.0], 1.0) - still
    assert pitched[0] < -0.2 and abs(pitched[1]) < 0.3 * abs(pitched[0])
    assert rolled[1] > 0.2 and abs(rolled[0]) < 0.3 * abs(rolled[1])
    env.close()


def test_a_velocity_set_point_is_flown():
    # +0.5 m/s north (max_speed 1 m/s: action 0.5) from rest: near 0.5 m/s north, ~0 east after
    # 2 s. Catches a set-point of the wrong sign or axis, or one the loop does not fly.
    env = make(action="velocity", observation=("estimate",), overrides=CALM)
    v = velocity_after(env, [0.5, 0.0], 2.0)
    assert abs(v[0] - 0.5) < 0.15 and abs(v[1]) < 0.1
    env.close()


def test_the_reward_rises_as_the_vehicle_nears_the_hover_point():
    # Started 30 cm above the hover height, the height loop brings it down within ~1 s (then,
    # with no position loop under a zero attitude action, it drifts): over that second the
    # distance falls and the reward (minus the distance, minus the action penalty) rises with
    # it. Catches a reward of the wrong sign or measured from the wrong point.
    env = make(action="attitude", observation=("estimate",), overrides={**CALM, "initial_height": 1.3})
    env.reset(seed=0)
    rewards, distances = [], []
    for _ in range(50):
        _, reward, _, _, _ = env.step(np.zeros(2, np.float32))
        truth = env.unwrapped._last.truth
        rewards.append(reward)
        distances.append(np.hypot(np.hypot(*truth["position"][:2]), -truth["position"][2] - 1.0))
    rewards, distances = np.array(rewards), np.array(distances)
    assert distances[-1] < distances[0] - 0.1
    assert rewards[-1] > rewards[0] + 0.1
    np.testing.assert_allclose(rewards, -distances, atol=1e-9)  # zero action: no penalty
    env.close()
