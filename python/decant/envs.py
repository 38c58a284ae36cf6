"""decant.envs.PourWater: the paper's PourWater setup as a Gymnasium-style environment.

No dependency on gymnasium: the spaces are plain bounds (decant.envs.Box). When gymnasium
is importable, PourWater is a gymnasium.Env, its spaces are gymnasium.spaces.Box, and it is
registered as "decant/PourWater-v0" (gymnasium.make("decant/PourWater-v0")).

Observation: s = [x, z, theta, w_cc, w_tc] (float64): the pourer's pose (m, m, rad) and
the shares of all water in the pourer and in the target, as the planner sees it.

Action: (dx, dz, dtheta), the pourer's pose increment per engine step (m, m, rad), applied
in each of `frame_skip` engine steps (SoftGym's action repeat, 8). It is clipped to the
engine's speed limits: |(dx, dz)| <= solver.max_speed * dt (the direction kept),
|dtheta| <= solver.max_angular_speed * dt (11 m/s and 10 rad/s in pour_water.json).

Goal-conditioned (goal_conditioned=True): the observation is Gymnasium-Robotics' dict
{"observation": s, "achieved_goal", "desired_goal"}: [w_tc] and [V] for water-in-box,
[x, z] and [x_d, z_d] for box-at-location; compute_reward(achieved_goal, desired_goal,
info) gives the reward of the same transition under another goal (hindsight relabelling).

Reward: -(h(s) + spilled(s)), where h is the planner's heuristic of the task and spilled
the share of water in no container:
  water-in-box (goal V):       h = |w_tc - V| + the pourer's distance to the pour point
                                   while it still has to pour (0 once it need not);
  box-at-location (goal x, z): h = the pourer's distance to (x_d, z_d), m.
The pour point is the centre of the pour skill's region computed from the scene's
geometry (pour_point(); (0.29, 0.405) in pour_water.json), unless the configuration's
tasks.options set one; the task sees the environment's own scene.
terminated when the task's goal test holds (the experiment's: within 5% of V or 5 cm of
(x_d, z_d), at most 1% spilled); truncated after max_episode_steps.

Episodes start from the scene's state after `settle_steps` engine steps (water at rest in
the pourer, as every goal of the experiment starts), restored exactly from a snapshot.
copy.deepcopy(env) and pickle copy the episode exactly (the Simulation through a
snapshot); close() drops the engine. VectorPourWater(n) steps n copies in parallel
threads (the engine runs without the GIL).

A goal is drawn at reset from the experiment's goal regions (V ~ U(20%, 40%); x_d, z_d in
a 0.5 m x 0.6 m box) unless given; reset(seed=k) makes the goal and the episode
reproducible (the engine is deterministic for any thread count).
"""
import concurrent.futures
import json
import math

import numpy as np

from . import _decant
from ._decant import Simulation, Task

__all__ = ["PourWater", "VectorPourWater", "Box", "Dict", "pour_point"]

try:  # optional: use gymnasium's types when it is installed
    import gymnasium as _gymnasium
except ImportError:  # pragma: no cover - depends on the machine
    _gymnasium = None


class Box:
    """A box of bounds (low, high) as gymnasium.spaces.Box describes one."""

    def __init__(self, low, high, dtype=np.float64):
        self.low = np.asarray(low, dtype=dtype)
        self.high = np.asarray(high, dtype=dtype)
        self.shape = self.low.shape
        self.dtype = np.dtype(dtype)
        self._rng = np.random.default_rng()

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        low = np.where(np.isfinite(self.low), self.low, -1.0)
        high = np.where(np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(low, high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


class Dict:
    """Named spaces as gymnasium.spaces.Dict describes them."""

    def __init__(self, spaces):
        self.spaces = dict(spaces)

    def __getitem__(self, key):
        return self.spaces[key]

    def seed(self, seed=None):
        return [space.seed(seed) for space in self.spaces.values()]

    def sample(self):
        return {key: space.sample() for key, space in self.spaces.items()}

    def contains(self, x):
        return isinstance(x, dict) and x.keys() == self.spaces.keys() and all(
            space.contains(x[key]) for key, space in self.spaces.items())

    def __repr__(self):
        return f"Dict({self.spaces})"


def _box(low, high):
    if _gymnasium is not None:
        return _gymnasium.spaces.Box(np.asarray(low, np.float64), np.asarray(high, np.float64), dtype=np.float64)
    return Box(low, high)


def _dict(spaces):
    return _gymnasium.spaces.Dict(spaces) if _gymnasium is not None else Dict(spaces)


# The pour skill's region (plugins/pour): the pourer's far outer wall 0 to 0.06 m past the
# target's near outer wall; its floor centre 0 to 0.15 m above the lowest height from which,
# tilted to the skill's largest theta_d, it clears the target's rim by 0.015 m.
_OVERHANG = (0.0, 0.06)
_RIM_CLEARANCE, _HEIGHT_RANGE = 0.015, 0.15


def pour_point(scene_info, max_tilt=None):
    """(x, z): the centre of the pour skill's region in a scene (a decant.SceneInfo, e.g.
    sim.scene_info), where water-in-box's heuristic wants the pourer while it must pour.
    max_tilt: the pour skill's largest theta_d (default: the registered skill's)."""
    if max_tilt is None:
        pour = [s for s in _decant.plugins()["skills"] if s["name"] == "pour"]
        max_tilt = pour[0]["params"][0]["upper"] if pour else 2.0
    half = scene_info.pourer_inner_size[0] / 2 + scene_info.pourer_wall_thickness
    near_wall = scene_info.target_position[0] - scene_info.target_inner_size[0] / 2 - scene_info.target_wall_thickness
    rim = scene_info.target_position[2] + scene_info.target_inner_size[2]
    depth = 0.0
    for k in range(41):
        theta = max_tilt * k / 40
        depth = max(depth, half * math.sin(theta) - scene_info.pourer_inner_size[2] * math.cos(theta),
                    half * math.sin(theta) + scene_info.pourer_wall_thickness * math.cos(theta))
    z_min = rim + depth + _RIM_CLEARANCE
    return near_wall - half + sum(_OVERHANG) / 2, z_min + _HEIGHT_RANGE / 2


_Env = _gymnasium.Env if _gymnasium is not None else object


class PourWater(_Env):
    """PourWater (see the module's documentation for observation, action and reward).

    scene: a decant.Scene, path or dict (default: the packaged pour_water scene); task:
    'water-in-box' or 'box-at-location'; goal: fixed goal (V, or (x_d, z_d)) instead of a
    sampled one; config: an experiment configuration (dict or path) for goal regions and
    tolerances (its tasks.options may set water-in-box's pour_point; otherwise pour_point()
    of this scene); threads: engine threads; render_size: (width, height) of render();
    goal_conditioned: the dict observation of the module's documentation.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 12.5}

    def __init__(self, scene=None, task="water-in-box", goal=None, frame_skip=8, max_episode_steps=100,
                 settle_steps=100, threads=2, config=None, render_mode="rgb_array", render_size=(360, 360),
                 camera=None, goal_conditioned=False):
        if task not in ("water-in-box", "box-at-location"):
            raise _decant.InputError(f"unknown task '{task}' (known: box-at-location, water-in-box)")
        frame_skip = _integer("PourWater: frame_skip", frame_skip, 1, 10**7)
        max_episode_steps = _integer("PourWater: max_episode_steps", max_episode_steps, 1, 10**7)
        settle_steps = _integer("PourWater: settle_steps", settle_steps, 0, 10**7)
        if render_mode not in (None, "rgb_array"):
            raise _decant.InputError(f"render_mode must be 'rgb_array' or None, not {render_mode!r}")
        from . import scene_path

        self.task_name = task
        self.frame_skip = int(frame_skip)
        self.max_episode_steps = int(max_episode_steps)
        self.render_mode = render_mode
        self.render_size = tuple(render_size)
        self.camera = camera
        self.goal_conditioned = bool(goal_conditioned)
        self.sim = Simulation(scene if scene is not None else scene_path(), threads=threads)
        self.pour_point = pour_point(self.sim.scene_info)
        self._config = _with_pour_point(config, self.pour_point)
        self._fixed_goal = goal
        self._tasks = {}
        if goal is not None:
            self._task(goal)  # a bad goal fails here, not at reset
        self.sim.step(settle_steps)
        self._start = self.sim.state_bytes()
        self._framing = _decant.framing(self.sim)
        t, r = self.sim.max_step_translation, self.sim.max_step_rotation
        self.action_space = _box([-t, -t, -r], [t, t, r])
        bounds = self.sim.scene.to_dict()["bounds"]
        (x0, _, z0), (x1, _, z1) = bounds["min"], bounds["max"]
        states = _box([x0, z0, -np.inf, 0.0, 0.0], [x1, z1, np.inf, 1.0, 1.0])
        if self.goal_conditioned:
            goals = _box([0.0], [1.0]) if task == "water-in-box" else _box([x0, z0], [x1, z1])
            self.observation_space = _dict({"observation": states, "achieved_goal": goals, "desired_goal": goals})
        else:
            self.observation_space = states
        self.np_random = np.random.default_rng()
        self.task = None
        self._steps = 0

    def _task(self, goal):
        """The task with this goal in this scene (kept: compute_reward asks for many)."""
        key = tuple(np.atleast_1d(np.asarray(goal, dtype=np.float64)).tolist())
        task = self._tasks.get(key)
        if task is None:
            if len(self._tasks) >= 4096:
                self._tasks.clear()
            task = self._tasks[key] = Task(self.task_name, key if len(key) > 1 else key[0], self._config,
                                           scene=self.sim)
        return task

    def _live(self):
        if self.sim is None:
            raise _decant.InputError("the environment is closed")
        return self.sim
    def reset(self, seed=None, options=None):
        if seed is not None:
            self.np_random = np.random.default_rng(seed)
            self.action_space.seed(int(seed))
        self._live()
        options = dict(options or {})
        goal = options.pop("goal", self._fixed_goal)
        if options:
            raise _decant.InputError(f"reset: unknown options {sorted(options)} (known: goal)")
        if goal is None:
            goal = Task.sample(self.task_name, int(self.np_random.integers(2**63)), self._config, scene=self.sim).goal
        self.task = self._task(goal)
        self.sim.restore(self._start)
        self._steps = 0
        s = self.sim.high_level_state()
        return self._observation(s), self._info(s, True)

    def step(self, action):
        if self._live() is not None and self.task is None:
            raise _decant.InputError("call reset() before step()")
        increment = self._clip(action)
        accepted = self.sim.step(self.frame_skip, increment)
        self._steps += 1
        s = self.sim.high_level_state()
        reward = self._reward(self.task, s)
        terminated = self.task.is_goal(s)
        truncated = self._steps >= self.max_episode_steps and not terminated
        return self._observation(s), float(reward), bool(terminated), bool(truncated), self._info(s, accepted)

    def render(self):
        if self.render_mode is None:
            return None
        return _decant.render(self._live(), camera=self.camera, size=self.render_size, framing=self._framing)

    def close(self):
        """Drops the Simulation: the engine, its threads and buffers are freed once no other
        reference holds it. reset() and step() then raise decant.InputError."""
        self.sim = None
        self.task = None
        self._tasks = {}

    def compute_reward(self, achieved_goal, desired_goal, info):
        """The reward of transitions under the goals desired_goal (Gymnasium-Robotics'
        GoalEnv): achieved_goal and desired_goal are (k,) or (n, k); info is the info dict
        of the transition (or a sequence of n of them), whose "state" is s. Equals step()'s
        reward when desired_goal is the episode's goal."""
        desired = np.asarray(desired_goal, dtype=np.float64)
        infos = [info] if isinstance(info, dict) else list(info)
        rows = desired.reshape(len(infos), -1) if desired.ndim > 1 or len(infos) > 1 else desired.reshape(1, -1)
        if len(rows) != len(infos):
            raise _decant.InputError(f"compute_reward: {len(rows)} goals but {len(infos)} infos")
        rewards = np.array([self._reward(self._task(g), _decant.State(*i["state"])) for g, i in zip(rows, infos)])
        return rewards if desired.ndim > 1 else float(rewards[0])

    def _reward(self, task, s):
        return -(task.heuristic(s) + self._spilled(s))

    def _achieved(self, s):
        return np.array([s.w_tc] if self.task_name == "water-in-box" else [s.x, s.z], dtype=np.float64)

    def __getstate__(self):
        state = dict(self.__dict__)
        state["task"] = None if self.task is None else self.task.goal
        state["_tasks"] = {}
        return state

    def __setstate__(self, state):
        goal = state["task"]
        self.__dict__.update(state)
        self.task = None if goal is None or self.sim is None else self._task(goal)

    def _clip(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (3,) or not np.all(np.isfinite(a)):
            raise _decant.InputError(f"action: expected 3 finite numbers (dx, dz, dtheta), got {action!r}")
        t, r = self.sim.max_step_translation, self.sim.max_step_rotation
        length = np.hypot(a[0], a[1])
        scale = min(1.0, t / length) if length > 0 else 1.0
        return a[0] * scale, a[1] * scale, float(np.clip(a[2], -r, r))

    @staticmethod
    def _spilled(s):
        return max(0.0, 1.0 - s.w_cc - s.w_tc)

    def _observation(self, s):
        observation = np.array(s, dtype=np.float64)
        if not self.goal_conditioned:
            return observation
        return {"observation": observation, "achieved_goal": self._achieved(s),
                "desired_goal": np.array(self.task.goal, dtype=np.float64)}

    def _info(self, s, accepted):
        m = self.sim.measure()
        return {"goal": self.task.goal, "fraction_in": m["fraction_in"], "spilled": m["spilled"],
                "is_success": self.task.is_goal(s), "move_accepted": accepted, "engine_steps": self.sim.steps,
                "state": tuple(s)}


def _integer(name, value, low, high):
    if isinstance(value, bool) or not hasattr(value, "__index__"):
        raise _decant.InputError(f"{name}: expected an integer, got {type(value).__name__}")
    value = value.__index__()
    if not low <= value <= high:
        raise _decant.InputError(f"{name}: must be in {low}..{high} (got {value})")
    return value


def _with_pour_point(config, point):
    """The configuration with water-in-box's pour point of this scene, unless it sets one."""
    if config is not None and not isinstance(config, dict):
        return config  # a file: its own options (its scene's pour point is its business)
    config = json.loads(json.dumps(config or {}))
    options = config.setdefault("tasks", {}).setdefault("options", {}).setdefault("water-in-box", {})
    options.setdefault("pour_point", [float(point[0]), float(point[1])])
    return config


class VectorPourWater:
    """n copies of PourWater stepped in parallel threads (each sim.step runs without the GIL),
    as gymnasium's vector environments: reset(seed=k) seeds copy i with k + i; step(actions)
    takes an (n, 3) array and returns batched (obs, rewards, terminated, truncated, infos).
    A copy whose episode ends is reset in the same step ("same-step" autoreset, as
    gymnasium 0.29 and Stable-Baselines3): its obs is the new episode's first, and
    infos["final_observation"][i] / infos["final_info"][i] hold the last of the old one.
    infos maps each key to an array of n values with a mask infos["_" + key].
    Other arguments go to each PourWater (threads=1 by default: the copies are the parallelism)."""

    def __init__(self, n, threads=1, **kwargs):
        n = _integer("VectorPourWater: n", n, 1, 1024)
        self.envs = [PourWater(threads=threads, **kwargs) for _ in range(n)]
        self.num_envs = n
        self.single_action_space = self.envs[0].action_space
        self.single_observation_space = self.envs[0].observation_space
        self._pool = concurrent.futures.ThreadPoolExecutor(max_workers=n, thread_name_prefix="decant-env")

    def _map(self, function, *arguments):
        if self._pool is None:
            raise _decant.InputError("the environment is closed")
        return list(self._pool.map(function, *arguments))

    def _batch(self, observations):
        if isinstance(observations[0], dict):
            return {key: np.stack([o[key] for o in observations]) for key in observations[0]}
        return np.stack(observations)

    @staticmethod
    def _infos(infos):
        out = {}
        for i, info in enumerate(infos):
            for key, value in info.items():
                if key not in out:
                    out[key] = np.empty(len(infos), dtype=object)
                    out["_" + key] = np.zeros(len(infos), dtype=bool)
                out[key][i] = value
                out["_" + key][i] = True
        return out

    def reset(self, seed=None, options=None):
        seeds = [None] * self.num_envs if seed is None else (
            [seed + i for i in range(self.num_envs)] if np.isscalar(seed) else list(seed))
        results = self._map(lambda env, s: env.reset(seed=s, options=options), self.envs, seeds)
        return self._batch([r[0] for r in results]), self._infos([r[1] for r in results])

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.float64)
        if actions.shape != (self.num_envs, 3):
            raise _decant.InputError(f"actions: expected shape ({self.num_envs}, 3), got {actions.shape}")

        def step_one(env, action):
            obs, reward, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                info = dict(info, final_observation=obs, final_info=dict(info))
                obs, _ = env.reset()
            return obs, reward, terminated, truncated, info

        results = self._map(step_one, self.envs, actions)
        return (self._batch([r[0] for r in results]), np.array([r[1] for r in results]),
                np.array([r[2] for r in results]), np.array([r[3] for r in results]),
                self._infos([r[4] for r in results]))

    def close(self):
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None
        for env in self.envs:
            env.close()

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_pool"] = None if self._pool is None else True
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        if self._pool is not None:
            self._pool = concurrent.futures.ThreadPoolExecutor(max_workers=self.num_envs,
                                                               thread_name_prefix="decant-env")


if _gymnasium is not None:
    try:
        _gymnasium.register(id="decant/PourWater-v0", entry_point="decant.envs:PourWater")
    except Exception:  # pragma: no cover - already registered (module reloaded)
        pass
