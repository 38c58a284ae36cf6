"""Skills and effect models written in Python, registered beside the plugins written in C++.

A skill class has the shape of the C++ SDK's (PLUGINS.md): it is its own controller, one
object per execution::

    @decant.register_skill
    class Lift:
        info = decant.SkillInfo("lift", "1.0.0", "raises the pourer by dz",
                                params=[decant.Param("dz", 0.0, 0.3, "m")], max_steps=200)

        @staticmethod
        def precondition(scene, s, params):      # optional (default: always holds)
            return abs(s.theta) < 0.1

        @staticmethod
        def sample(scene, s, rng):               # optional (default: uniform in the bounds)
            return [rng.uniform(0.0, 0.3)]       # rng: a random.Random seeded by the planner

        def __init__(self, scene, s0, params):   # scene: decant.SceneInfo, s0: decant.State
            self.z_goal = s0.z + params[0]

        def step(self, s, k):                    # every control step
            dz = self.z_goal - s.z
            return 0.0, dz, 0.0, abs(dz) < 0.002  # dx, dz, dtheta, done

An effect model predicts a batch: ``predict(s, params)`` gets s as an (n, 5) array of
[x, z, theta, w_cc, w_tc] rows and params as (n, p), and returns the (n, 5) successors; a
deviation estimator's ``predict_deviation(s, params)`` returns (mean, std), each of length n.
Its constructor takes (skill, num_params, options: dict); ``fit(data, seed)`` (data: a dict
of arrays s, params, s_next, targets), ``save(path)`` and ``load(path)`` are optional (a
model with fit needs save and load).

The engine calls a Python class only on the thread that called decant (never from its
worker threads), holding the GIL for the call; an exception raised in it propagates out
of the decant call that ran it.
"""
from collections import namedtuple

from . import _decant

Param = namedtuple("Param", "name lower upper description", defaults=("",))
Param.__doc__ = "One bounded parameter of a skill."


class SkillInfo(namedtuple("SkillInfo", "name version description params max_steps")):
    """The static description of a skill: unique name, version, description, the bounded
    parameters (decant.Param or (name, lower, upper[, description])) and a step limit."""


class ModelInfo(namedtuple("ModelInfo", "name version description kind skill cost", defaults=("effect", "*", 1.0))):
    """The static description of a model type: kind 'effect' or 'deviation', the skill it
    serves ('*' for any) and the relative cost of one prediction."""


def _info(cls, kind):
    info = getattr(cls, "info", None)
    if info is None:
        raise _decant.InputError(f"{cls.__qualname__}: a {kind} class needs an 'info' attribute (decant.{kind.title()}Info)")
    if isinstance(info, dict):
        info = (SkillInfo if kind == "skill" else ModelInfo)(**info)
    return info


def register_skill(cls):
    """Registers a skill class (see the module's documentation); returns the class, so it
    may be used as a decorator. decant.InputError says what the registry refused."""
    info = _info(cls, "skill")
    params = [tuple(Param(*p)) for p in info.params]
    _decant._register_skill(cls, info.name, info.version, info.description, params, info.max_steps)
    return cls


def register_model(cls):
    """Registers an effect model or deviation estimator class; returns the class."""
    info = _info(cls, "model")
    _decant._register_model(cls, info.name, info.version, info.description, info.kind, info.skill, float(info.cost))
    return cls
