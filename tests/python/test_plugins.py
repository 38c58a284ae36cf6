"""Skills and effect models written in Python: registered beside the C++ plugins, run by
run_skill, planned with by the planner, and executed, with the engine on two threads."""
import math
import threading

import numpy as np
import pytest

import decant
from conftest import SCENE


@decant.register_skill
class ReachLeft:
    """Carries the upright pourer to (x_d, z_d), left of where move_pourer may go."""

    info = decant.SkillInfo("reach_left", "1.0.0", "carries the upright pourer to (x_d, z_d) on the left",
                            params=[decant.Param("x_d", -0.8, -0.4, "m"), decant.Param("z_d", 0.05, 0.6, "m")],
                            max_steps=300)

    @staticmethod
    def precondition(scene, s, params):
        return abs(s.theta) < 0.1

    def __init__(self, scene, s0, params):
        self.goal = params

    def step(self, s, k):
        dx, dz = self.goal[0] - s.x, self.goal[1] - s.z
        distance = math.hypot(dx, dz)
        gain = min(0.3, 0.005 / max(distance, 1e-9))  # gentle: at most 0.5 m/s (0.005 m a step)
        return gain * dx, gain * dz, 0.0, distance < 0.003


@decant.register_model
class ReachLeftKinematic:
    info = decant.ModelInfo("reach_left_kinematic", "1.0.0", "the pose becomes (x_d, z_d); the water stays",
                            kind="effect", skill="reach_left")
    calls = 0

    def __init__(self, skill, num_params, options):
        assert (skill, num_params, options) == ("reach_left", 2, {})

    def predict(self, s, params):
        ReachLeftKinematic.calls += 1
        out = np.array(s)
        out[:, 0], out[:, 1] = params[:, 0], params[:, 1]
        return out


@decant.register_skill
class Lift:
    info = {"name": "lift_by", "version": "0.1", "description": "raises the pourer by dz", "max_steps": 200,
            "params": [("dz", 0.0, 0.3)]}

    @staticmethod
    def sample(scene, s, rng):
        return [0.1 + 0.1 * rng.random()]

    def __init__(self, scene, s0, params):
        self.z = s0.z + params[0]
        self.scene = scene

    def step(self, s, k):
        return 0.0, self.z - s.z, 0.0, abs(self.z - s.z) < 0.002


class Boom(Exception):
    pass


@decant.register_skill
class Faulty:
    info = decant.SkillInfo("faulty", "0", "at step 3: raises, reads its simulation, or registers a skill",
                            [("mode", 0, 2)], 50)
    sim = None

    def __init__(self, scene, s0, params):
        self.mode = params[0]

    def step(self, s, k):
        if k == 3:
            if self.mode == 0:
                raise Boom("step 3 went wrong")
            if self.mode == 1:
                Faulty.sim.measure()
            decant.register_skill(type("Late", (), {"info": decant.SkillInfo("late", "0", "", [], 1)}))
        return 0.0, 0.001, 0.0, False


def settled(threads=2):
    sim = decant.Simulation(SCENE, threads=threads)
    sim.step(100)
    return sim


def in_thread(function, timeout=300):
    """Runs function in a daemon thread; fails (instead of hanging) if it does not finish."""
    result = {}

    def run():
        try:
            result["value"] = function()
        except BaseException as e:  # re-raised below
            result["error"] = e

    worker = threading.Thread(target=run, daemon=True)
    worker.start()
    worker.join(timeout)
    assert not worker.is_alive(), f"no result after {timeout} s: deadlock?"
    if "error" in result:
        raise result["error"]
    return result["value"]


def test_python_skills_and_models_are_listed_like_plugins():
    listing = decant.plugins()
    skills = {s["name"]: s for s in listing["skills"]}
    assert {"move_pourer", "pour", "reach_left", "lift_by"} <= set(skills)
    assert skills["reach_left"]["library"] == "python:test_plugins.ReachLeft"
    assert skills["reach_left"]["params"][0] == {"name": "x_d", "lower": -0.8, "upper": -0.4, "description": "m"}
    models = {m["name"]: m for m in listing["models"]}
    assert models["reach_left_kinematic"]["kind"] == "effect" and not models["reach_left_kinematic"]["needs_fit"]
    assert "python:test_plugins.ReachLeftKinematic" in listing["libraries"]


def test_run_skill_runs_a_python_controller_on_two_engine_threads():
    sim = settled(threads=2)
    report = in_thread(lambda: decant.run_skill(sim, "reach_left", {"x_d": -0.5, "z_d": 0.3}))
    assert report["terminated"] and report["steps"] < 300 and report["library"].startswith("python:")
    assert math.hypot(report["s_next"].x + 0.5, report["s_next"].z - 0.3) < 0.004
    assert report["s_next"].w_cc > 0.99, "a gentle move keeps the water"
    assert sim.positions[:, 0].mean() == pytest.approx(-0.5, abs=0.02), "the arrays followed the pourer"


def test_missing_parameters_come_from_the_skills_sampler(sim):
    report = decant.run_skill(sim, "lift_by", seed=4)
    assert report["sampled_params"] == ["dz"] and 0.1 <= report["params"]["dz"] <= 0.2
    assert report["s_next"].z == pytest.approx(0.03 + report["params"]["dz"], abs=0.003)
    assert decant.run_skill(decant.Simulation(SCENE), "lift_by", seed=4)["params"] == report["params"]


def test_the_planner_finds_and_executes_a_plan_with_the_python_skill():
    config = {"skills": {"reach_left": {"model": "reach_left_kinematic"}}}
    start = settled(threads=2)
    calls = ReachLeftKinematic.calls
    plan = in_thread(lambda: decant.plan("box-at-location", (-0.6, 0.3), preconditions=False, config=config,
                                         start=start, seed=1))
    assert plan.found, plan.reason
    assert ReachLeftKinematic.calls > calls, "the planner predicted with the Python model"
    reach = [step for step in plan.steps if step.skill == "reach_left"]
    assert reach and reach[-1].model == "reach_left_kinematic"
    assert set(reach[-1].params) == {"x_d", "z_d"}
    assert math.hypot(plan.steps[-1].predicted.x + 0.6, plan.steps[-1].predicted.z - 0.3) < 0.05
    outcome = in_thread(lambda: plan.execute())
    assert outcome["success"], outcome
    assert [t["skill"] for t in outcome["transitions"]] == [s.skill for s in plan.steps]
    assert plan.start is start and start.high_level_state() == outcome["final_state"]


def test_a_python_exception_comes_back_as_itself(sim):
    with pytest.raises(Boom, match="step 3 went wrong") as raised:
        decant.run_skill(sim, "faulty", {"mode": 0})
    frames = [frame.name for frame in raised.traceback]
    assert "step" in frames, "the traceback reaches into the skill"
    Faulty.sim = sim
    with pytest.raises(RuntimeError, match="cannot measure while run_skill is running"):
        decant.run_skill(sim, "faulty", {"mode": 1})
    with pytest.raises(RuntimeError, match="cannot register a Python class while decant.run_skill, plan or"):
        decant.run_skill(sim, "faulty", {"mode": 2})
    assert sim.measure()["step"] == 9, "each run stopped before its 4th step; the simulation is usable again"
    assert "late" not in {s["name"] for s in decant.plugins()["skills"]}


def test_the_registry_refuses_what_it_refuses_for_libraries():
    class BadBounds:
        info = decant.SkillInfo("bad_bounds", "1", "", [("a", 1.0, 0.0)], 10)

    with pytest.raises(decant.InputError, match="parameter 'a' has bounds that are not finite or not lower <= upper"):
        decant.register_skill(BadBounds)

    class Again:
        info = decant.SkillInfo("move_pourer", "1", "", [], 10)

    with pytest.raises(decant.InputError, match="skill 'move_pourer' is already registered by .*decant_move_pourer"):
        decant.register_skill(Again)

    class Unsaved:
        info = decant.ModelInfo("unsaved", "1", "", kind="effect")

        def fit(self, data, seed):
            pass

        def predict(self, s, p):
            return s

    with pytest.raises(decant.InputError, match="a model that needs fitting needs fit, save and load"):
        decant.register_model(Unsaved)
    with pytest.raises(decant.InputError, match="needs an 'info' attribute"):
        decant.register_skill(type("NoInfo", (), {}))
    assert "bad_bounds" not in {s["name"] for s in decant.plugins()["skills"]}
