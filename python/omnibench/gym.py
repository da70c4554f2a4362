"""A Gymnasium environment on the simulated robot: drive to a goal.

Each step is one firmware tick (the robot file's period, 15 ms for the paper's robot): the action is
sent as a command and the robot runs to its next tick. The observation is what the robot itself
knows (its measured wheel speeds and the pose its encoder counts give) and the goal in that
frame; the true pose is in ``info``. Registered ids (``import omnibench.gym``):

- ``omnibench/GoalReach-v0``: the action a body twist (vx m/s, vy m/s, omega rad/s);
- ``omnibench/GoalReachWheels-v0``: the action three wheel speeds, rad/s.

Both end an episode after 800 steps (12 s of the paper's robot) unless the goal is reached.
docs/python.md gives the spaces, the reward and the options.
"""

from __future__ import annotations

import math
import os
from typing import Any, Optional

try:
    import gymnasium
except ImportError as _error:
    raise ImportError("omnibench.gym needs Gymnasium: pip install gymnasium (or: pip install 'omnibench[gym]')") from _error
import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from . import Mode, RobotConfig, SimRobot
from ._core import has_view

__all__ = ["GoalReachEnv"]

MAX_EPISODE_STEPS = 800


class GoalReachEnv(gymnasium.Env[npt.NDArray[np.float32], npt.NDArray[np.float32]]):
    """Drive the robot to a goal position on the floor.

    Observation (float32, 9 values): the three measured wheel speeds (rad/s); the odometry's
    x, y (m), cos and sin of its heading; the goal's offset from the odometry's position in the
    body frame (m, 2 values). Action (float32, 3 values in [-1, 1], clipped into it): a body twist
    as fractions of ``max_speed_m_s``, ``max_speed_m_s`` and ``max_turn_rad_s``, or wheel speeds as
    fractions of the firmware's limit (``action_scale`` holds the factors).

    Reward per step: the true distance to the goal gained in the step (m), less
    ``time_penalty`` ; ``success_bonus`` when the goal is reached (the true position within
    ``tolerance_m``), which ends the episode (terminated).

    ``reset(seed=..., options={"goal": (x, y)})``: the goal, in the world frame, else drawn uniformly
    in a disc of ``goal_radius_m`` around the start (at least 0.2 m away); each episode's robot
    instance is drawn from the seed too, so the same seed gives the same episode, bit for bit.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        robot: "str | os.PathLike[str] | RobotConfig" = "paper",
        action: str = "twist",
        goal_radius_m: float = 1.5,
        tolerance_m: float = 0.05,
        max_speed_m_s: float = 0.5,
        max_turn_rad_s: float = 2.0,
        time_penalty: float = 0.001,
        success_bonus: float = 1.0,
        render_mode: Optional[str] = None,
    ) -> None:
        super().__init__()
        if action not in ("twist", "wheel_speeds"):
            raise ValueError(f"GoalReachEnv(action={action!r}): give 'twist' or 'wheel_speeds'")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"GoalReachEnv(render_mode={render_mode!r}): give None or 'rgb_array'")
        for name, value in (("goal_radius_m", goal_radius_m), ("tolerance_m", tolerance_m),
                            ("max_speed_m_s", max_speed_m_s), ("max_turn_rad_s", max_turn_rad_s)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"GoalReachEnv({name}={value!r}): give a positive number")
        if goal_radius_m <= 0.2:
            raise ValueError(f"GoalReachEnv(goal_radius_m={goal_radius_m!r}): give more than 0.2 m")
        self.config = robot if isinstance(robot, RobotConfig) else RobotConfig.load(robot)
        self.action_kind = action
        self.goal_radius_m = float(goal_radius_m)
        self.tolerance_m = float(tolerance_m)
        self.time_penalty = float(time_penalty)
        self.success_bonus = float(success_bonus)
        self.render_mode = render_mode
        if action == "twist":
            self.action_scale = np.array([max_speed_m_s, max_speed_m_s, max_turn_rad_s])
            self._mode = Mode.BODY_TWIST
        else:
            self.action_scale = np.full(3, self.config.max_wheel_speed_rad_s)
            self._mode = Mode.WHEEL_SPEEDS
        self.action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        wheel = self.config.max_wheel_speed_rad_s * 2.0
        big = np.float32(1e3)
        obs_high = np.array([wheel, wheel, wheel, big, big, 1.0, 1.0, big, big], dtype=np.float32)
        self._obs_high = obs_high
        self.observation_space = spaces.Box(-obs_high, obs_high, dtype=np.float32)
        self._robot: Optional[SimRobot] = None
        self._goal = np.zeros(2)
        self._start = np.zeros(2)
        self._distance = 0.0

    # What the robot knows, and the goal in its frame.
    def _observation(self) -> npt.NDArray[np.float32]:
        assert self._robot is not None
        telemetry = self._robot.telemetry
        x, y, theta = self._robot.odometry
        c, s = math.cos(theta), math.sin(theta)
        dx, dy = self._goal[0] - x, self._goal[1] - y
        obs = np.empty(9, dtype=np.float32)
        obs[0:3] = telemetry["measured_rad_s"]
        obs[3:9] = (x, y, c, s, c * dx + s * dy, -s * dx + c * dy)
        return np.clip(obs, -self._obs_high, self._obs_high)

    def _true_distance(self) -> tuple[float, npt.NDArray[np.float64]]:
        assert self._robot is not None
        pose = np.array(self._robot.truth["pose"], dtype=np.float64)
        return float(math.hypot(self._goal[0] - pose[0], self._goal[1] - pose[1])), pose

    def _info(self, pose: npt.NDArray[np.float64]) -> dict[str, Any]:
        assert self._robot is not None
        return {
            "true_pose": pose,
            "distance_m": self._distance,
            "time_s": self._robot.time_s,
            "goal": self._goal.copy(),
            "is_success": self._distance <= self.tolerance_m,
        }

    def reset(self, *, seed: Optional[int] = None,
              options: Optional[dict[str, Any]] = None) -> tuple[npt.NDArray[np.float32], dict[str, Any]]:
        super().reset(seed=seed)
        instance_seed = int(self.np_random.integers(1, 2**63 - 1))
        self._robot = SimRobot(self.config, seed=instance_seed,
                               record_view=self.render_mode == "rgb_array" and has_view)
        start = np.array(self._robot.truth["pose"], dtype=np.float64)
        self._start = start[:2].copy()
        if options is not None and "goal" in options:
            goal = np.asarray(options["goal"], dtype=np.float64)
            if goal.shape != (2,) or not np.all(np.isfinite(goal)):
                raise ValueError(f"reset(options={{'goal': {options['goal']!r}}}): give (x, y) in metres")
            self._goal = goal
        else:
            radius = math.sqrt(self.np_random.uniform(0.2 ** 2 / self.goal_radius_m ** 2, 1.0)) * self.goal_radius_m
            angle = self.np_random.uniform(-math.pi, math.pi)
            self._goal = start[:2] + radius * np.array([math.cos(angle), math.sin(angle)])
        self._distance, pose = self._true_distance()
        return self._observation(), self._info(pose)

    def step(self, action: Any) -> tuple[npt.NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        if self._robot is None:
            raise RuntimeError("step() before reset(): call reset() first")
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(3), -1.0, 1.0) * self.action_scale
        self._robot.send(self._mode, (float(a[0]), float(a[1]), float(a[2])))
        self._robot.advance_tick()
        before = self._distance
        self._distance, pose = self._true_distance()
        terminated = self._distance <= self.tolerance_m
        reward = before - self._distance - self.time_penalty + (self.success_bonus if terminated else 0.0)
        return self._observation(), float(reward), bool(terminated), False, self._info(pose)

    def render(self) -> Optional[npt.NDArray[np.uint8]]:
        """A top view (rgb_array, 240 x 240), the goal_radius_m disc around the start across it: the
        floor as omni-view draws it (the arena, the true and odometry traces, the robot with its
        wheels' PWM, the goal as a cross), rendered on the CPU without a display; where the module
        was built without the viewer's drawing (has_view false), a plain drawing of the robot's
        disc, its heading and the goal."""
        if self.render_mode != "rgb_array":
            return None
        if self._robot is None:
            raise RuntimeError("render() before reset(): call reset() first")
        size = 240
        scale = size / (2.0 * max(self.goal_radius_m, 1.0) + 0.5)
        if has_view:
            return self._robot.render(size, size, centre=(float(self._start[0]), float(self._start[1])),
                                      pixels_per_m=scale, goal=(float(self._goal[0]), float(self._goal[1])))
        image = np.full((size, size, 3), 245, dtype=np.uint8)
        rows, cols = np.mgrid[0:size, 0:size]
        x_m = self._start[0] + (cols - size / 2) / scale
        y_m = self._start[1] + (size / 2 - rows) / scale
        gx, gy = self._goal
        image[(x_m - gx) ** 2 + (y_m - gy) ** 2 <= max(self.tolerance_m, 0.03) ** 2] = (40, 160, 40)
        x, y, theta = self._robot.truth["pose"]
        radius = self.config.collision_radius_m
        image[(x_m - x) ** 2 + (y_m - y) ** 2 <= radius ** 2] = (60, 90, 200)
        for k in np.linspace(0.0, radius, 40):
            col = int(round(size / 2 + (x + k * math.cos(theta) - self._start[0]) * scale))
            row = int(round(size / 2 - (y + k * math.sin(theta) - self._start[1]) * scale))
            if 0 <= row < size and 0 <= col < size:
                image[row, col] = (230, 230, 230)
        return image


def _register() -> None:
    for env_id, action in (("omnibench/GoalReach-v0", "twist"), ("omnibench/GoalReachWheels-v0", "wheel_speeds")):
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point="omnibench.gym:GoalReachEnv",
                               max_episode_steps=MAX_EPISODE_STEPS, kwargs={"action": action})


_register()
