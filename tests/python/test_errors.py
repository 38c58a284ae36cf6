"""Bad input raises decant.InputError (a ValueError) with the message the command line
prints for the same input."""
import errno
import glob
import json
import re
import subprocess
import sys

import numpy as np

import pytest

import decant
from conftest import SCENE, decant_command

BAD_SCENES = sorted(glob.glob("tests/engine/bad_scenes/*.json"))


def cli_message(command, *args):
    """The command line's message for bad input: its first stderr line, without the prefix."""
    code, _, stderr = decant_command(command, *args)
    assert code == 2, stderr
    prefix = f"decant {command}: "
    line = stderr.splitlines()[0]
    assert line.startswith(prefix)
    return line[len(prefix):]


def test_input_error_is_a_value_error():
    assert issubclass(decant.InputError, ValueError)


@pytest.mark.parametrize("path", BAD_SCENES, ids=lambda p: p.split("/")[-1])
def test_a_bad_scene_raises_the_command_lines_message(path):
    with pytest.raises(decant.InputError) as raised:
        decant.Scene.load(path)
    assert str(raised.value) == cli_message("simulate", path, "--steps", 0, "--quiet")
    with pytest.raises(decant.InputError):
        decant.Simulation(path)


def test_a_bad_scene_dict_names_the_field():
    scene = json.load(open(SCENE))
    scene["containers"][0]["inner_size"][1] = "wide"
    with pytest.raises(decant.InputError) as raised:
        decant.Scene.from_dict(scene, source="mine")
    assert str(raised.value) == "mine: containers[0].inner_size[1]: expected a number, got string"
    assert len(BAD_SCENES) >= 10


def test_a_missing_file_and_an_unknown_skill(sim):
    with pytest.raises(decant.InputError) as raised:
        decant.Scene.load("no/such/scene.json")
    assert str(raised.value) == cli_message("simulate", "no/such/scene.json", "--quiet")
    assert isinstance(raised.value, FileNotFoundError) and isinstance(raised.value, decant.MissingFileError)
    assert raised.value.filename == "no/such/scene.json" and raised.value.errno == errno.ENOENT
    with pytest.raises(decant.InputError) as raised:
        decant.run_skill(sim, "no_such_skill")
    # The same words; the list of loaded skills also names skills registered from Python.
    ours, cli = str(raised.value).split(" (loaded: "), cli_message("run-skill", SCENE, "--skill", "no_such_skill",
                                                                     "--quiet").split(" (loaded: ")
    assert ours[0] == cli[0] == "no skill named 'no_such_skill'"
    assert ours[1].startswith(cli[1].split(";")[0])


def test_parameters_out_of_bounds_and_a_failed_precondition(sim):
    with pytest.raises(decant.InputError) as raised:
        decant.run_skill(sim, "move_pourer", {"x_d": 5.0, "z_d": 0.3})
    assert str(raised.value) == cli_message("run-skill", SCENE, "--skill", "move_pourer", "--param", "x_d=5",
                                            "--param", "z_d=0.3", "--quiet")
    with pytest.raises(decant.InputError, match="has no parameter 'speed'"):
        decant.run_skill(sim, "move_pourer", {"speed": 1.0})
    with pytest.raises(decant.InputError, match="precondition of skill 'pour' does not hold"):
        decant.run_skill(sim, "pour", {"theta_d": 1.5})


def test_a_damaged_snapshot_file(tmp_path, settled_bytes):
    path = tmp_path / "cut.state"
    path.write_bytes(settled_bytes[:-3])
    with pytest.raises(decant.InputError) as raised:
        decant.Simulation(SCENE).load_state(path)
    assert str(raised.value) == cli_message("simulate", SCENE, "--quiet", "--from-state", path)


BOUND_CLASSES = [getattr(decant._decant, n) for n in dir(decant._decant)
                 if isinstance(getattr(decant._decant, n), type) and type(getattr(decant._decant, n)).__name__ == "pybind11_type"]


def test_every_bound_class_is_guarded():
    assert {"Simulation", "Scene", "Task", "Plan", "_ColumnModel"} <= {c.__name__ for c in BOUND_CLASSES}


@pytest.mark.parametrize("cls", BOUND_CLASSES, ids=lambda c: c.__name__)
def test_no_instance_without_its_init(cls):
    # pybind11 would hand out an object with no C++ behind it, whose methods read garbage.
    with pytest.raises(TypeError, match="make one by calling the class"):
        cls.__new__(cls)
    subclass = type("Mine", (cls,), {})
    with pytest.raises(TypeError, match="make one by calling the class"):
        subclass.__new__(subclass)
    with pytest.raises(TypeError):
        cls.__new__(cls, 1, x=2)


def test_a_subclass_still_constructs_and_a_skipped_init_is_refused():
    class Mine(decant.Simulation):
        def __init__(self, scene):
            super().__init__(scene, threads=1)
            self.note = "mine"

    sim = Mine(SCENE)
    sim.step(2)
    assert sim.steps == 2 and sim.note == "mine" and sim.positions.shape == (len(sim), 3)

    class Skips(decant.Simulation):
        def __init__(self):
            pass

    with pytest.raises(TypeError, match="__init__"):
        Skips()
    assert decant.Task("water-in-box", 0.3).goal == (0.3,), "the guard lets the normal path through"


def _sim():
    return decant.Simulation(SCENE, threads=1)


# Every integer argument, beyond the command line's range for it and of the wrong type: an
# InputError naming the argument (never pybind's "incompatible function arguments").
INTEGER_ARGUMENTS = [
    ("step: n", 0, 10**7, lambda n: _sim().step(n)),
    ("Simulation: threads", 1, 256, lambda n: decant.Simulation(SCENE, threads=n)),
    ("run_skill: seed", 0, 2**63 - 1, lambda n: decant.run_skill(_sim(), "pour", seed=n)),
    ("Task.sample: seed", 0, 2**63 - 1, lambda n: decant.Task.sample("water-in-box", n)),
    ("plan: seed", 0, 2**63 - 1, lambda n: decant.plan("water-in-box", 0.3, seed=n)),
    ("plan: threads", 1, 256, lambda n: decant.plan("water-in-box", 0.3, threads=n)),
    ("experiment: rounds", 1, 100, lambda n: decant.experiment("unused", rounds=n)),
    ("experiment: threads", 1, 256, lambda n: decant.experiment("unused", threads=n)),
    ("experiment: seed", 0, 2**63 - 1, lambda n: decant.experiment("unused", seed=n)),
    ("render: size[0] (width)", 16, 16384, lambda n: decant.render(_sim(), size=(n, 16))),
    ("render: size[1] (height)", 16, 16384, lambda n: decant.render(_sim(), size=(16, n))),
    ("register_skill: max_steps", 1, 10**7,
     lambda n: decant.register_skill(type("Limits", (), {"info": decant.SkillInfo("limits", "1", "", [], n)}))),
]


@pytest.mark.parametrize("name, low, high, call", INTEGER_ARGUMENTS, ids=[a[0] for a in INTEGER_ARGUMENTS])
def test_integer_arguments_have_the_command_lines_limits(name, low, high, call):
    for value in (low - 1, high + 1, 2**64):
        with pytest.raises(decant.InputError) as raised:
            call(value)
        assert str(raised.value) == f"{name}: must be in {low}..{high} (got {value})"
    for value in (1.5, "3", True):
        with pytest.raises(decant.InputError, match=f"^{re.escape(name)}: expected an integer, got "):
            call(value)


def test_numpy_integers_are_integers():
    sim = _sim()
    sim.step(np.int64(3))
    assert sim.steps == 3 and decant.Simulation(SCENE, threads=np.int32(2)).threads == 2


def test_wrong_types_name_the_argument(sim):
    with pytest.raises(decant.InputError, match="^params: 'x_d' must be a number, got str$"):
        decant.run_skill(sim, "move_pourer", {"x_d": "far", "z_d": 0.3})
    with pytest.raises(TypeError, match="^plan: start: expected a decant.Simulation, got str$"):
        decant.plan("water-in-box", 0.3, start="sim")


def test_missing_files_and_folders_are_file_not_found(sim, tmp_path):
    image = decant.render(sim, size=(16, 16))
    for call, path in [(lambda: decant.write_png(tmp_path / "no" / "a.png", image), tmp_path / "no" / "a.png"),
                       (lambda: sim.save_state(tmp_path / "no" / "a.state"), tmp_path / "no" / "a.state"),
                       (lambda: sim.save_ply(tmp_path / "no" / "a.ply"), tmp_path / "no" / "a.ply"),
                       (lambda: sim.load_state(tmp_path / "a.state"), tmp_path / "a.state"),
                       (lambda: decant.read_png(tmp_path / "a.png"), tmp_path / "a.png"),
                       (lambda: decant.Simulation(tmp_path / "a.json"), tmp_path / "a.json"),
                       (lambda: decant.load_plugins(tmp_path / "a.so"), tmp_path / "a.so")]:
        with pytest.raises(FileNotFoundError) as raised:
            call()
        assert isinstance(raised.value, decant.InputError) and raised.value.filename == str(path)
        assert str(path) in str(raised.value)
    with pytest.raises(decant.InputError, match="the folder .* does not exist"):
        decant.write_png(tmp_path / "no" / "a.png", image)
    decant.write_png(tmp_path / "a.png", image)
    assert np.array_equal(decant.read_png(tmp_path / "a.png"), image)


def test_import_decant_exposes_models_and_envs():
    script = "import decant, sys; print(decant.models.RandomForest.__name__, 'decant.envs' in sys.modules, " \
             "decant.envs.PourWater.__name__)"
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["RandomForest", "False", "PourWater"], "envs is imported on first use"
