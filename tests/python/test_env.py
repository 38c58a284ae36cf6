"""decant.envs.PourWater: Gymnasium's reset/step/render contract, rewards from the task,
and episodes reproducible per seed."""
import json
import pathlib

import numpy as np
import pytest

import decant
from conftest import SCENE
from decant.envs import PourWater

# At 8 engine steps an action: up 0.376 m and right 0.291 m to the pour point (0.29, 0.405),
# tilt to 1.92 rad, hold.
POUR = [(0.0, 0.0094, 0.0)] * 5 + [(0.0091, 0.0, 0.0)] * 4 + [(0.0, 0.0, 0.03)] * 8 + [(0.0, 0.0, 0.0)] * 6
SOLVER = json.loads(pathlib.Path(SCENE).read_text())["solver"]
MAX_STEP = SOLVER["max_speed"] * SOLVER["time_step"]  # m per engine step
MAX_TURN = SOLVER["max_angular_speed"] * SOLVER["time_step"]  # rad per engine step


@pytest.fixture(scope="module")
def env():
    return PourWater(threads=2)


def run(env, seed, actions):
    obs, info = env.reset(seed=seed)
    trace = [(obs.copy(), None, info["goal"])]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        trace.append((obs.copy(), reward, terminated, truncated))
    return trace


def test_reset_and_step_follow_gymnasiums_contract(env):
    obs, info = env.reset(seed=0)
    assert obs.shape == (5,) and obs.dtype == np.float64 and env.observation_space.contains(obs)
    assert obs[3] == 1.0 and obs[4] == 0.0, "episodes start with all water in the pourer"
    assert 0.2 <= info["goal"][0] <= 0.4 and not info["is_success"]
    assert env.action_space.shape == (3,) and np.allclose(env.action_space.high, [MAX_STEP, MAX_STEP, MAX_TURN])
    obs2, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert obs2.shape == (5,) and isinstance(reward, float) and not terminated and not truncated
    assert info["engine_steps"] == 100 + env.frame_skip


def test_an_episode_is_reproducible_per_seed_on_any_instance(env):
    first = run(env, 7, POUR)
    again = run(PourWater(threads=1), 7, POUR)
    for a, b in zip(first, again):
        assert np.array_equal(a[0], b[0]) and a[1:] == b[1:]
    other = run(env, 8, POUR[:1])
    assert other[0][2] != first[0][2], "another seed, another goal"
    assert np.array_equal(run(env, 7, POUR)[-1][0], first[-1][0]), "reset restores the start exactly"


def test_the_reward_is_minus_the_planners_heuristic_and_the_spill(env):
    env.reset(seed=1, options={"goal": 0.3})
    task = decant.Task("water-in-box", 0.3)
    for a in POUR:
        obs, reward, terminated, _, info = env.step(a)
        spilled = max(0.0, 1 - obs[3] - obs[4])
        assert reward == pytest.approx(-(task.heuristic(obs) + spilled))
        assert terminated == task.is_goal(obs) == info["is_success"]
    assert obs[4] > 0.5, "lifted, carried to the pour point and tilted to 1.9 rad, the pourer poured"


def test_actions_are_clipped_to_the_speed_limits_and_episodes_truncate():
    env = PourWater(task="box-at-location", goal=(0.0, 0.5), max_episode_steps=3, settle_steps=10)
    obs, info = env.reset()
    assert info["goal"] == (0.0, 0.5)
    obs, reward, terminated, truncated, _ = env.step((0.0, 5.0, 0.0))
    assert obs[1] - 0.03 == pytest.approx(env.frame_skip * MAX_STEP, abs=1e-5), "the scene's max_speed at most"
    spilled = max(0.0, 1 - obs[3] - obs[4])  # so fast a lift spills
    assert reward == pytest.approx(-(abs(0.5 - obs[1]) + spilled), abs=1e-9)
    env.step((0, 0, 0))
    assert env.step((0, 0, 0))[3], "truncated after max_episode_steps"
    with pytest.raises(decant.InputError, match="expected 3 finite numbers"):
        env.step((0.0, float("nan"), 0.0))
    with pytest.raises(decant.InputError, match="unknown task"):
        PourWater(task="juggle")


def test_render_draws_the_episode_with_one_framing(env):
    env.reset(seed=2)
    first = env.render()
    assert first.shape == (360, 360, 3) and first.dtype == np.uint8
    env.step((0.0, 0.01, 0.0))
    assert not np.array_equal(env.render(), first)
