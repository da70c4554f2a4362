"""The Gymnasium environment: Gymnasium's own checker, seeding, the time limit, the spaces."""

import math

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import omnibench
import omnibench.gym  # registers the ids


@pytest.mark.parametrize("env_id", ["omnibench/GoalReach-v0", "omnibench/GoalReachWheels-v0"])
def test_gymnasiums_checker_passes(env_id):
    env = gymnasium.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_the_render_is_an_image_and_the_checker_takes_it():
    env = gymnasium.make("omnibench/GoalReach-v0", render_mode="rgb_array")
    check_env(env.unwrapped)
    env.reset(seed=3)
    image = env.render()
    assert image.shape == (240, 240, 3) and image.dtype == np.uint8
    assert len(np.unique(image.reshape(-1, 3), axis=0)) >= 3  # floor, robot, goal
    assert omnibench._core.has_view  # this build has the viewer's drawing: its colours
    colours = {tuple(c) for c in image.reshape(-1, 3)}
    assert (255, 140, 0) in colours and (24, 26, 30) in colours  # the robot, the floor
    for _ in range(100):
        env.step(np.array([1.0, 0.0, 0.0], dtype=np.float32))
    colours = {tuple(c) for c in env.render().reshape(-1, 3)}
    assert (80, 220, 100) in colours  # the true trace, recorded as it went


def rollout(env, seed, steps=200):
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(1)
    observations, rewards = [obs], []
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 3).astype(np.float32))
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(observations), np.array(rewards), info


def test_the_same_seed_gives_the_same_episode_and_another_another():
    env = gymnasium.make("omnibench/GoalReach-v0")
    o1, r1, i1 = rollout(env, 11)
    o2, r2, i2 = rollout(env, 11)
    o3, r3, i3 = rollout(env, 12)
    assert o1.tobytes() == o2.tobytes() and r1.tobytes() == r2.tobytes()
    assert np.array_equal(i1["true_pose"], i2["true_pose"])
    assert not np.array_equal(i1["goal"], i3["goal"])


def test_an_episode_ends_at_its_time_limit():
    env = gymnasium.make("omnibench/GoalReach-v0")
    assert env.spec.max_episode_steps == omnibench.gym.MAX_EPISODE_STEPS
    env.reset(seed=0, options={"goal": (50.0, 0.0)})  # too far to reach in time
    steps = 0
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(3, dtype=np.float32))
        steps += 1
        if terminated or truncated:
            break
    assert truncated and not terminated and steps == omnibench.gym.MAX_EPISODE_STEPS
    assert info["time_s"] == pytest.approx(steps * 0.015, abs=1e-6)


def test_driving_at_the_goal_reaches_it_and_is_rewarded():
    env = gymnasium.make("omnibench/GoalReach-v0")
    obs, info = env.reset(seed=5, options={"goal": (0.6, 0.0)})
    assert info["distance_m"] == pytest.approx(0.6, abs=1e-9)
    total = 0.0
    for _ in range(omnibench.gym.MAX_EPISODE_STEPS):
        gx, gy = obs[7], obs[8]  # the goal in the body frame, from the odometry
        d = math.hypot(gx, gy)
        speed = min(0.4, 2.0 * d) / 0.5  # of max_speed_m_s
        obs, reward, terminated, truncated, info = env.step(np.array([speed * gx / d, speed * gy / d, 0.0],
                                                                     dtype=np.float32))
        total += reward
        if terminated or truncated:
            break
    assert terminated and info["is_success"] and info["distance_m"] <= 0.05
    assert total > 0.5  # 0.55 m gained and the bonus, less the time penalty


def test_the_wheel_speed_action_is_a_fraction_of_the_firmwares_limit():
    env = gymnasium.make("omnibench/GoalReachWheels-v0")
    limit = omnibench.RobotConfig.load("paper").max_wheel_speed_rad_s
    assert np.allclose(env.unwrapped.action_scale, limit)
    assert np.allclose(env.action_space.high, 1.0) and np.allclose(env.action_space.low, -1.0)
    obs, _ = env.reset(seed=1)
    for _ in range(100):
        obs, *_ = env.step(np.array([10.0 / limit, -10.0 / limit, 0.0], dtype=np.float32))
    assert obs[0] == pytest.approx(10.0, abs=1.5) and obs[1] == pytest.approx(-10.0, abs=1.5)


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="action='fly'"):
        omnibench.gym.GoalReachEnv(action="fly")
    with pytest.raises(ValueError, match="tolerance_m"):
        omnibench.gym.GoalReachEnv(tolerance_m=0)
    env = omnibench.gym.GoalReachEnv()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(3, dtype=np.float32))
    with pytest.raises(ValueError, match="goal"):
        env.reset(options={"goal": (1.0,)})
    with pytest.raises(omnibench.FileError):
        omnibench.gym.GoalReachEnv(robot="/no/such/robot.yaml")
