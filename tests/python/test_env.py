"""decant.envs.PourWater: Gymnasium's reset/step/render contract, rewards from the task,
and episodes reproducible per seed."""
import copy
import gc
import json
import pathlib
import pickle
import weakref

import numpy as np
import pytest

import decant
from conftest import SCENE
from decant.envs import PourWater, VectorPourWater

# At 8 engine steps an action: up 0.376 m and right 0.291 m to the pour point (0.29, 0.405),
# tilt to 1.92 rad, hold.
POUR = [(0.0, 0.0094, 0.0)] * 5 + [(0.0091, 0.0, 0.0)] * 4 + [(0.0, 0.0, 0.03)] * 8 + [(0.0, 0.0, 0.0)] * 6
SOLVER = json.loads(pathlib.Path(SCENE).read_text())["solver"]
MAX_STEP = SOLVER["max_speed"] * SOLVER["time_step"]  # m per engine step
MAX_TURN = SOLVER["max_angular_speed"] * SOLVER["time_step"]  # rad per engine step


@pytest.fixture(scope="module")
def env():
    return PourWater(threads=2)


def pour_config(point):
    return {"tasks": {"options": {"water-in-box": {"pour_point": list(point)}}}}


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
    assert env.pour_point == pytest.approx((0.29, 0.405), abs=0.002), "the pour skill's region in pour_water.json"
    task = decant.Task("water-in-box", 0.3, config=pour_config(env.pour_point))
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


def test_the_goal_conditioned_observation_and_compute_reward():
    env = PourWater(goal_conditioned=True, settle_steps=20, threads=1)
    obs, info = env.reset(seed=7)
    other, _ = env.reset(seed=8)
    assert set(obs) == {"observation", "achieved_goal", "desired_goal"} and env.observation_space.contains(obs)
    assert obs["desired_goal"][0] != other["desired_goal"][0], "the goal is in the observation"
    assert np.array_equal(obs["observation"], other["observation"]) and obs["achieved_goal"][0] == 0.0
    env.reset(seed=7)
    for a in POUR[:12]:
        obs, reward, _, _, info = env.step(a)
        assert env.compute_reward(obs["achieved_goal"], obs["desired_goal"], info) == reward
        assert obs["achieved_goal"][0] == obs["observation"][4] == info["state"][4]
    # Relabelled with other goals, as hindsight experience replay asks, in one batch.
    goals = np.array([[0.1], [0.25], [0.35]])
    batch = env.compute_reward(np.repeat([obs["achieved_goal"]], 3, 0), goals, [info] * 3)
    s = decant.State(*info["state"])
    spilled = max(0.0, 1 - s.w_cc - s.w_tc)
    expected = [-(decant.Task("water-in-box", g[0], config=pour_config(env.pour_point)).heuristic(s) + spilled)
                for g in goals]
    assert batch.shape == (3,) and np.allclose(batch, expected, rtol=0, atol=1e-12)
    box = PourWater(task="box-at-location", goal_conditioned=True, settle_steps=0, threads=1)
    obs, _ = box.reset(seed=1)
    assert obs["achieved_goal"].tolist() == pytest.approx([0.0, 0.03], abs=1e-6) and obs["desired_goal"].shape == (2,)


def test_the_pour_point_and_the_reward_follow_the_scenes_geometry():
    scene = json.loads(pathlib.Path(SCENE).read_text())
    target = next(c for c in scene["containers"] if c["name"] == "target")
    target["position"][0] += 0.1
    moved = PourWater(scene=scene, settle_steps=0, threads=1, goal=0.3)
    shipped = PourWater(settle_steps=0, threads=1, goal=0.3)
    assert moved.pour_point[0] - shipped.pour_point[0] == pytest.approx(0.1, abs=1e-6)
    assert moved.pour_point[1] == pytest.approx(shipped.pour_point[1], abs=1e-9)
    obs, _ = moved.reset()
    obs, reward, _, _, _ = moved.step((0.0, 0.0, 0.0))
    distance = np.hypot(obs[0] - moved.pour_point[0], obs[1] - moved.pour_point[1])
    assert reward == pytest.approx(-(0.3 - obs[4] + distance + max(0.0, 1 - obs[3] - obs[4])), abs=1e-9)


def test_deepcopy_and_pickle_continue_the_episode_exactly(env):
    env.reset(seed=3)
    for a in POUR[:6]:
        env.step(a)
    copies = [copy.deepcopy(env), pickle.loads(pickle.dumps(env))]
    assert all(c.sim is not env.sim and c.task.goal == env.task.goal for c in copies)
    for a in POUR[6:12]:
        expected = env.step(a)
        for c in copies:
            got = c.step(a)
            assert np.array_equal(got[0], expected[0]) and got[1:4] == expected[1:4]
    assert copies[0].reset(seed=5)[1]["goal"] == env.reset(seed=5)[1]["goal"]


def test_close_releases_the_engine():
    env = PourWater(settle_steps=0, threads=1)
    env.reset(seed=0)
    engine = weakref.ref(env.sim)
    env.close()
    gc.collect()
    assert engine() is None, "no reference to the Simulation remains"
    with pytest.raises(decant.InputError, match="closed"):
        env.step((0, 0, 0))
    with pytest.raises(decant.InputError, match="closed"):
        env.reset()


def test_the_vector_env_steps_copies_in_parallel_as_each_alone():
    vector = VectorPourWater(2, settle_steps=20, max_episode_steps=3)
    alone = [PourWater(settle_steps=20, max_episode_steps=3, threads=1) for _ in range(2)]
    obs, infos = vector.reset(seed=10)
    expected = [env.reset(seed=10 + i) for i, env in enumerate(alone)]
    assert obs.shape == (2, 5) and list(infos["goal"]) == [e[1]["goal"] for e in expected] and infos["_goal"].all()
    actions = np.array([[0.0, 0.004, 0.0], [0.003, 0.0, 0.01]])
    for k in range(3):
        obs, rewards, terminated, truncated, infos = vector.step(actions)
        for i, env in enumerate(alone):
            o, r, te, tr, _ = env.step(actions[i])
            if k < 2:
                assert np.array_equal(obs[i], o) and rewards[i] == r and not truncated[i]
            else:
                assert truncated[i] and np.array_equal(infos["final_observation"][i], o) and rewards[i] == r
                assert np.array_equal(obs[i], env.reset()[0]), "reset in the same step"
    copied = copy.deepcopy(vector)
    assert np.array_equal(copied.step(actions)[0], vector.step(actions)[0])
    vector.close()
    with pytest.raises(decant.InputError, match="closed"):
        vector.step(actions)
