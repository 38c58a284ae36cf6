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

Reward: -(h(s) + spilled(s)), where h is the planner's heuristic of the task and spilled
the share of water in no container:
  water-in-box (goal V):       h = |w_tc - V| + the pourer's distance to the pour point
                                   while it still has to pour (0 once it need not);
  box-at-location (goal x, z): h = the pourer's distance to (x_d, z_d), m.
terminated when the task's goal test holds (the experiment's: within 5% of V or 5 cm of
(x_d, z_d), at most 1% spilled); truncated after max_episode_steps.

Episodes start from the scene's state after `settle_steps` engine steps (water at rest in
the pourer, as every goal of the experiment starts), restored exactly from a snapshot.
A goal is drawn at reset from the experiment's goal regions (V ~ U(20%, 40%); x_d, z_d in
a 0.5 m x 0.6 m box) unless given; reset(seed=k) makes the goal and the episode
reproducible (the engine is deterministic for any thread count).
"""
import numpy as np

from . import _decant
from ._decant import Simulation, Task

__all__ = ["PourWater", "Box"]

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


def _box(low, high):
    if _gymnasium is not None:
        return _gymnasium.spaces.Box(np.asarray(low, np.float64), np.asarray(high, np.float64), dtype=np.float64)
    return Box(low, high)


_Env = _gymnasium.Env if _gymnasium is not None else object


class PourWater(_Env):
    """PourWater (see the module's documentation for observation, action and reward).

    scene: a decant.Scene, path or dict (default: the packaged pour_water scene); task:
    'water-in-box' or 'box-at-location'; goal: fixed goal (V, or (x_d, z_d)) instead of a
    sampled one; config: an experiment configuration (dict or path) for goal regions and
    tolerances; threads: engine threads; render_size: (width, height) of render().
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 12.5}

    def __init__(self, scene=None, task="water-in-box", goal=None, frame_skip=8, max_episode_steps=100,
                 settle_steps=100, threads=2, config=None, render_mode="rgb_array", render_size=(360, 360),
                 camera=None):
        if task not in ("water-in-box", "box-at-location"):
            raise _decant.InputError(f"unknown task '{task}' (known: box-at-location, water-in-box)")
        if frame_skip < 1 or max_episode_steps < 1 or settle_steps < 0:
            raise _decant.InputError("frame_skip and max_episode_steps must be at least 1, settle_steps not negative")
        if render_mode not in (None, "rgb_array"):
            raise _decant.InputError(f"render_mode must be 'rgb_array' or None, not {render_mode!r}")
        from . import scene_path

        self.task_name = task
        self.frame_skip = int(frame_skip)
        self.max_episode_steps = int(max_episode_steps)
        self.render_mode = render_mode
        self.render_size = tuple(render_size)
        self.camera = camera
        self._config = config
        self._fixed_goal = goal
        if goal is not None:
            Task(task, goal, config)  # a bad goal fails here, not at reset
        self.sim = Simulation(scene if scene is not None else scene_path(), threads=threads)
        self.sim.step(settle_steps)
        self._start = self.sim.state_bytes()
        self._framing = _decant.framing(self.sim)
        t, r = self.sim.max_step_translation, self.sim.max_step_rotation
        self.action_space = _box([-t, -t, -r], [t, t, r])
        bounds = self.sim.scene.to_dict()["bounds"]
        (x0, _, z0), (x1, _, z1) = bounds["min"], bounds["max"]
        self.observation_space = _box([x0, z0, -np.inf, 0.0, 0.0], [x1, z1, np.inf, 1.0, 1.0])
        self.np_random = np.random.default_rng()
        self.task = None
        self._steps = 0

    def reset(self, seed=None, options=None):
        if seed is not None:
            self.np_random = np.random.default_rng(seed)
            self.action_space.seed(int(seed))
        options = dict(options or {})
        goal = options.pop("goal", self._fixed_goal)
        if options:
            raise _decant.InputError(f"reset: unknown options {sorted(options)} (known: goal)")
        if goal is None:
            self.task = Task.sample(self.task_name, int(self.np_random.integers(2**63)), self._config)
        else:
            self.task = Task(self.task_name, goal, self._config)
        self.sim.restore(self._start)
        self._steps = 0
        s = self.sim.high_level_state()
        return self._observation(s), self._info(s, True)

    def step(self, action):
        if self.task is None:
            raise _decant.InputError("call reset() before step()")
        increment = self._clip(action)
        accepted = self.sim.step(self.frame_skip, increment)
        self._steps += 1
        s = self.sim.high_level_state()
        reward = -(self.task.heuristic(s) + self._spilled(s))
        terminated = self.task.is_goal(s)
        truncated = self._steps >= self.max_episode_steps and not terminated
        return self._observation(s), float(reward), bool(terminated), bool(truncated), self._info(s, accepted)

    def render(self):
        if self.render_mode is None:
            return None
        return _decant.render(self.sim, camera=self.camera, size=self.render_size, framing=self._framing)

    def close(self):
        pass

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

    @staticmethod
    def _observation(s):
        return np.array(s, dtype=np.float64)

    def _info(self, s, accepted):
        m = self.sim.measure()
        return {"goal": self.task.goal, "fraction_in": m["fraction_in"], "spilled": m["spilled"],
                "is_success": self.task.is_goal(s), "move_accepted": accepted, "engine_steps": self.sim.steps}


if _gymnasium is not None:
    try:
        _gymnasium.register(id="decant/PourWater-v0", entry_point="decant.envs:PourWater")
    except Exception:  # pragma: no cover - already registered (module reloaded)
        pass
