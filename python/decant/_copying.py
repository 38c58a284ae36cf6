"""What pickle and copy call to rebuild an object of decant._decant from its __reduce__
(module-level Python functions, which pickle stores by name; pybind11's functions cannot be
pickled)."""
from . import _decant


def simulation(scene_json, source, threads, snapshot):
    """A Simulation of the scene (its JSON), continuing exactly from the snapshot."""
    return _decant._restored_simulation(scene_json, source, threads, snapshot)


def scene(scene_json, source):
    return _decant.Scene.from_json(scene_json, source)
