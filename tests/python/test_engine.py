"""decant.Scene and decant.Simulation: array shapes, zero copy and lifetime, stepping,
measurement, PLY frames and exact snapshots."""
import copy
import gc
import pickle
import threading
import weakref

import numpy as np
import pytest

import decant
from conftest import SCENE


def test_positions_and_velocities_are_read_only_n_by_3_float32(sim):
    for array in (sim.positions, sim.velocities):
        assert array.shape == (sim.n_particles, 3) == (len(sim), 3)
        assert array.dtype == np.float32
        assert not array.flags.writeable
        assert not array.flags.owndata
        with pytest.raises(ValueError):
            array[0, 0] = 1.0
        with pytest.raises(ValueError):
            array.flags.writeable = True
    assert sim.n_particles == 510, "the reference scene's particle count"


def test_arrays_are_snapshots_read_without_copying(sim):
    first, second = sim.positions, sim.positions
    assert first.__array_interface__["data"][0] == second.__array_interface__["data"][0]
    assert np.shares_memory(first, second), "between steps, every read views the same buffer"
    before = first.copy()
    sim.step(5)
    assert np.array_equal(first, before), "an array read before the steps keeps its step's values"
    assert not np.array_equal(sim.positions, before), "the water fell for 5 steps"
    assert not np.shares_memory(first, sim.positions), "the steps were written elsewhere"
    assert sim.velocities[:, 2].mean() < 0, "the water falls at first"


def test_a_buffer_no_array_holds_is_reused():
    sim = decant.Simulation(SCENE, threads=1)
    address = sim.positions.__array_interface__["data"][0]
    sim.step(1)
    assert sim.positions.__array_interface__["data"][0] == address, "no array held it: rewritten in place"
    held = sim.positions
    before = held.copy()
    sim.step(1)
    spare = sim.positions.__array_interface__["data"][0]
    assert spare != address
    sim.step(1)
    assert sim.positions.__array_interface__["data"][0] == spare, "the new one is held by no array: reused"
    assert np.array_equal(held, before) and not np.array_equal(held, sim.positions)
    del held
    for _ in range(3):
        sim.step(1)
        assert sim.positions.__array_interface__["data"][0] == spare, "two buffers, no more, while none is held"


def test_an_array_outlives_its_simulation():
    sim = decant.Simulation(SCENE, threads=1)
    sim.step(3)
    view, expected = sim.positions, sim.positions.copy()
    alive = weakref.ref(sim)
    del sim
    gc.collect()
    assert alive() is None, "an array holds its buffer, not the Simulation"
    assert np.array_equal(view, expected)
    row = view[10]  # a view of the view holds the buffer too
    del view
    gc.collect()
    assert np.array_equal(row, expected[10])


def test_a_reader_in_another_thread_never_sees_a_mix_of_two_steps():
    # Every state the stepping thread publishes, from a second Simulation (the engine is
    # deterministic for any thread count).
    steps = 40
    reference = decant.Simulation(SCENE, threads=1)
    published = {reference.positions.tobytes(): 0}
    for k in range(1, steps + 1):
        reference.step(1)
        published[reference.positions.tobytes()] = k
    sim = decant.Simulation(SCENE, threads=2)
    stepping = threading.Thread(target=lambda: [sim.step(1) for _ in range(steps)])
    seen, held, reads = set(), {}, 0
    stepping.start()
    while stepping.is_alive():
        view = sim.positions
        # A held array keeps its values while the steps go on: one kept per buffer read.
        held.setdefault(view.__array_interface__["data"][0], (view, view.tobytes()))
        seen.add(np.array(sim.positions).tobytes())  # numpy copies without the GIL
        reads += 1
    stepping.join()
    assert sim.steps == steps and reads > 2
    torn = [copy for copy in seen if copy not in published]
    assert not torn, f"{len(torn)} copies mixed two steps ({reads} reads)"
    assert all(view.tobytes() == copy for view, copy in held.values())
    assert len({published[copy] for copy in seen}) > 1, "the reader saw the steps go by"

def test_rows_are_particle_ids_and_match_the_engines_ply_frame(sim, tmp_path):
    sim.step(20, (0.005, 0.005, 0.01))
    sim.save_ply(tmp_path / "frame.ply")
    data = (tmp_path / "frame.ply").read_bytes()
    body = data[data.index(b"end_header\n") + len(b"end_header\n"):]
    n = sim.n_particles
    assert len(body) == 28 * n
    rows = np.frombuffer(body, dtype=np.dtype([("p", "<f4", 3), ("v", "<f4", 3), ("id", "<u4")]))
    assert sorted(rows["id"]) == list(range(n))
    assert np.array_equal(sim.positions[rows["id"]], rows["p"])
    assert np.array_equal(sim.velocities[rows["id"]], rows["v"])


def test_step_moves_the_pourer_and_refuses_moves_beyond_the_limits(sim):
    assert sim.step(10, (0.0, 0.005, 0.0))
    s = sim.high_level_state()
    assert s.z == pytest.approx(0.03 + 0.05, abs=1e-5) and s.x == 0.0
    assert isinstance(s, decant.State) and s == tuple(s)
    with pytest.raises(decant.InputError, match="exceeds the limits of 0.11 m"):
        sim.step(1, (0.12, 0.0, 0.0))  # pour_water.json: max_speed 11 m/s, time_step 0.01 s
    with pytest.raises(decant.InputError, match="expected \\(dx, dz, dtheta\\)"):
        sim.step(1, (0.0, 0.0))
    assert not sim.step(20, (0.0, -0.01, 0.0)), "into the floor: rejected, the pose held"
    assert sim.high_level_state().z >= 0.0


def test_measure_accounts_for_all_the_water(sim):
    m = sim.measure()
    assert set(m) == {"step", "time", "fraction_in", "spilled"}
    assert set(m["fraction_in"]) == {"pourer", "target"}
    assert m["fraction_in"]["pourer"] == 1.0 and m["spilled"] == 0.0
    sim.step(10)
    m = sim.measure()
    assert m["step"] == 10 and m["time"] == pytest.approx(0.1)
    assert sum(m["fraction_in"].values()) + m["spilled"] == pytest.approx(1.0)


def test_a_restored_snapshot_continues_bitwise_in_any_simulation_of_the_scene(settled_bytes):
    def continued(sim):
        sim.step(30, (0.006, 0.004, 0.02))
        return sim.positions.copy(), sim.velocities.copy(), sim.state_bytes()

    one = decant.Simulation(SCENE, threads=2)
    one.restore(settled_bytes)
    assert one.steps == 100
    expected = continued(one)
    one.restore(settled_bytes)  # the same Simulation again
    for result in (continued(one), continued(restored(settled_bytes, threads=1))):
        assert np.array_equal(result[0], expected[0]) and np.array_equal(result[1], expected[1])
        assert result[2] == expected[2]
    one.reset()
    assert one.steps == 0 and one.measure()["step"] == 0


def restored(data, threads):
    sim = decant.Simulation(SCENE, threads=threads)
    sim.restore(data)
    return sim


def test_snapshot_files_are_the_command_lines(sim, tmp_path):
    from conftest import decant_command

    sim.step(7, (0.0, 0.004, 0.0))
    sim.save_state(tmp_path / "a.state")
    decant_command("simulate", SCENE, "--quiet", "--steps", 5, "--from-state", tmp_path / "a.state",
                   "--save-state", tmp_path / "b.state", check=True)
    sim.step(5)
    assert sim.state_bytes() == (tmp_path / "b.state").read_bytes()
    other = decant.Simulation(SCENE, threads=1)
    other.load_state(tmp_path / "b.state")
    assert np.array_equal(other.positions, sim.positions)


def test_damaged_or_foreign_snapshots_raise_input_error(sim, settled_bytes):
    with pytest.raises(decant.InputError, match="checksum"):
        sim.restore(settled_bytes[:100] + bytes([settled_bytes[100] ^ 1]) + settled_bytes[101:])
    with pytest.raises(decant.InputError, match="length"):
        sim.restore(settled_bytes[:-1])
    scene = decant.Scene.load(SCENE).to_dict()
    scene["containers"][1]["inner_size"][0] += 0.01
    with pytest.raises(decant.InputError, match="saved for another scene"):
        decant.Simulation(scene).restore(settled_bytes)
    assert sim.steps == 0, "a refused snapshot leaves the state alone"


def test_scene_round_trips_through_a_dict():
    scene = decant.Scene.load(SCENE)
    again = decant.Scene.from_dict(scene.to_dict())
    assert again.to_json() == scene.to_json()
    assert scene.containers == ["pourer", "target"]
    assert again.source == "<dict>"


def test_the_time_is_steps_times_the_time_step_in_double(sim):
    sim.step(100)
    assert sim.time_step == 0.01 and sim.time == 100 * 0.01 == sim.measure()["time"]
    assert abs(sim.time - 1.0) < 1e-12, "not a sum of 100 float32 steps (0.9999999776)"


def test_copy_deepcopy_and_pickle_continue_bitwise(settled_bytes):
    sim = decant.Simulation(SCENE, threads=2)
    sim.restore(settled_bytes)
    sim.step(3, (0.0, 0.005, 0.0))
    copies = [copy.copy(sim), copy.deepcopy(sim), pickle.loads(pickle.dumps(sim))]
    for c in copies:
        assert c is not sim and c.steps == sim.steps and c.threads == sim.threads and c.time == sim.time
        assert c.state_bytes() == sim.state_bytes() and c.scene.source == sim.scene.source
    sim.step(20, (0.003, 0.0, 0.01))
    for c in copies:
        c.step(20, (0.003, 0.0, 0.01))
        assert c.state_bytes() == sim.state_bytes(), "the copy continues as the original"
    scene = pickle.loads(pickle.dumps(sim.scene))
    assert scene.to_dict() == sim.scene.to_dict() and scene.source == sim.scene.source


def test_one_call_at_a_time_per_simulation():
    sim = decant.Simulation(SCENE, threads=2)
    worker = threading.Thread(target=sim.step, args=(200,))
    worker.start()
    # The step runs without the GIL, so this thread runs meanwhile and finds it busy.
    refusal = None
    while worker.is_alive() and refusal is None:
        try:
            sim.measure()
        except RuntimeError as e:
            refusal = str(e)
    worker.join()
    assert refusal is not None and "cannot measure while step is running" in refusal
    assert sim.steps == 200 and sim.measure()["step"] == 200
