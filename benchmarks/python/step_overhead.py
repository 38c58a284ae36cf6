"""What the Python module costs: sim.step() called from Python once per step against the
engine stepping in C++ (one sim.step(n) call, and `decant simulate`), on
scenes/pour_water.json; and reading sim.positions for 2k and 110k particles (a view, so
the time must not grow with N).

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/python/step_overhead.py build

Runs are interleaved and repeated, and medians reported, because the machine may be shared.
"""
import os
import re
import statistics
import subprocess
import sys
import timeit

import decant

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
SCENE = "scenes/pour_water.json"
STEPS, REPEATS = 200, 5


def settled():
    sim = decant.Simulation(SCENE, threads=2)
    sim.step(100)
    return sim, sim.state_bytes()


def per_step_python(sim, start):
    sim.restore(start)
    t = timeit.default_timer()
    for _ in range(STEPS):
        sim.step()
    return (timeit.default_timer() - t) / STEPS


def per_step_one_call(sim, start):
    sim.restore(start)
    t = timeit.default_timer()
    sim.step(STEPS)
    return (timeit.default_timer() - t) / STEPS


def per_step_cli(start_file):
    out = subprocess.run([os.path.join(BUILD, "bin", "decant"), "simulate", SCENE, "--quiet", "--threads", "2",
                          "--steps", str(STEPS), "--from-state", start_file], capture_output=True, text=True,
                         check=True).stdout
    steps, seconds = re.search(r"(\d+) steps in ([0-9.]+) s", out).groups()
    return float(seconds) / int(steps)


def big_scene(spacing):
    """A tank of water, to read positions of ~100k particles."""
    scene = decant.Scene.load(SCENE).to_dict()
    scene["solver"]["particle_spacing"] = spacing
    scene["solver"]["smoothing_radius"] = spacing * 0.033 / 0.01815  # the pour scene's ratio
    scene["containers"] = [{"name": "tank", "inner_size": [1.0, 0.5, 0.5], "wall_thickness": 0.02,
                            "position": [0.0, 0.0, 0.03]}]
    scene["fluid_blocks"] = [{"min": [-0.45, -0.2, 0.04], "max": [0.45, 0.2, 0.34]}]
    return decant.Simulation(scene, threads=2)


def main():
    sim, start = settled()
    start_file = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"decant-bench-{os.getpid()}.state")
    sim.save_state(start_file)
    python, one_call, cli = [], [], []
    try:
        for _ in range(REPEATS):  # interleaved: A B C A B C ...
            python.append(per_step_python(sim, start))
            one_call.append(per_step_one_call(sim, start))
            cli.append(per_step_cli(start_file))
    finally:
        os.remove(start_file)
    p, o, c = (statistics.median(v) for v in (python, one_call, cli))
    print(f"scenes/pour_water.json, {sim.n_particles} particles, 2 threads, {STEPS} steps x {REPEATS} (medians)")
    print(f"  sim.step() from Python, once per step : {1e3 * p:.3f} ms per step")
    print(f"  sim.step({STEPS}), the loop in C++       : {1e3 * o:.3f} ms per step   Python/C++ {p / o:.3f}")
    print(f"  decant simulate (C++ only)            : {1e3 * c:.3f} ms per step   Python/CLI {p / c:.3f}")
    call = min(timeit.repeat(lambda: sim.step(0), number=2000, repeat=5)) / 2000
    print(f"  sim.step(0): the call, refreshing the arrays: {1e6 * call:.1f} us ({100 * call / o:.2f}% of a step)")

    for name, s in (("pour_water", sim), ("tank", big_scene(0.01))):
        access = min(timeit.repeat(lambda: s.positions, number=10000, repeat=5)) / 10000
        print(f"  sim.positions, {s.n_particles:>7} particles      : {1e6 * access:.2f} us per access")


if __name__ == "__main__":
    main()
