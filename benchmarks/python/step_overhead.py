"""What the Python module costs: stepping scenes/pour_water.json from the same settled state
five ways, on 2 threads (the scene's setting) and on 1, alternated in one run:

  sim.step() from Python once per step, sim.step(200) (the loop in C++), the engine's own
  loop calling Simulation::step() once per step and 200 steps in one task_arena::execute
  (bin/step_calls, benchmarks/engine/step_calls.cpp), and `decant simulate` (a fresh process).

All five do the same work: the same scene, start state, substeps and iterations, no frames
written, nothing measured inside the timed loop. Then the binding's fixed cost (sim.step(0))
and reading sim.positions for 510 and ~100k particles (a view: the time must not grow with N).

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/python/step_overhead.py build [ROUNDS]

(ROUNDS defaults to 15; needs build/bin/decant and build/bin/step_calls, which a build with
the benchmarks makes.)

Each round runs every way once, in an order rotated from round to round; a way's figure is
the median over the rounds with a distribution-free 95% interval (order statistics), and the
ratios are medians of the per-round ratios, so a load that changes between rounds moves both
sides of a ratio. The load average is printed beside them: on a shared machine the mean step
includes the time other processes hold the cores, which the median single step does not.
"""
import math
import os
import re
import statistics
import subprocess
import sys
import timeit

import decant

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
ROUNDS = int(sys.argv[2]) if len(sys.argv) > 2 else 15
SCENE = "scenes/pour_water.json"
STEPS = 200
THREADS = (2, 1)
WAYS = ("python_once", "python_n", "cpp_per_call", "cpp_one_execute", "cli")
LABELS = {
    "python_once": "sim.step() from Python, once per step",
    "python_n": f"sim.step({STEPS}): the loop in C++",
    "cpp_per_call": "C++ loop of Simulation::step()",
    "cpp_one_execute": f"C++: {STEPS} steps in one task_arena::execute",
    "cli": "decant simulate (a fresh process)",
}


def median_interval(values):
    """The median and a distribution-free 95% interval for it: order statistics k and n+1-k,
    k the largest with P(Binomial(n, 1/2) < k) <= 2.5%."""
    v, n = sorted(values), len(values)
    k, tail = 0, 0.0
    while k < n // 2 and tail + math.comb(n, k) / 2 ** n <= 0.025:
        tail += math.comb(n, k) / 2 ** n
        k += 1
    if k == 0:  # too few rounds for a 95% interval
        return statistics.median(v), v[0], v[-1]
    return statistics.median(v), v[k - 1], v[n - k]


def python_once(sim, start):
    """Mean per step, and each step's own time."""
    sim.restore(start)
    single = []
    clock = timeit.default_timer
    t = clock()
    for _ in range(STEPS):
        s = clock()
        sim.step()
        single.append(clock() - s)
    return (clock() - t) / STEPS, statistics.median(single)


def python_n(sim, start):
    sim.restore(start)
    t = timeit.default_timer()
    sim.step(STEPS)
    return (timeit.default_timer() - t) / STEPS


def cpp(threads, start_file):
    """bin/step_calls, one round: the per-call loop, one execute, the per-call median single step."""
    out = subprocess.run([os.path.join(BUILD, "bin", "step_calls"), SCENE, "--threads", str(threads), "--steps",
                          str(STEPS), "--rounds", "1", "--from-state", start_file],
                         capture_output=True, text=True, check=True).stdout
    per_call, one_execute, single = (1e-3 * float(x) for x in out.strip().splitlines()[-1].split()[1:])
    return per_call, one_execute, single


def cli(threads, start_file, particles):
    out = subprocess.run([os.path.join(BUILD, "bin", "decant"), "simulate", SCENE, "--quiet", "--threads",
                          str(threads), "--steps", str(STEPS), "--from-state", start_file],
                         capture_output=True, text=True, check=True).stdout
    rate = float(re.search(r"([0-9.e+]+) particle-steps/s", out).group(1))
    return particles / rate  # the rate's 3 digits are finer than the printed seconds' 2 decimals


def big_scene(spacing):
    """A tank of water, to read positions of ~100k particles."""
    scene = decant.Scene.load(SCENE).to_dict()
    scene["solver"]["particle_spacing"] = spacing
    scene["solver"]["smoothing_radius"] = spacing * 0.033 / 0.01815  # the pour scene's ratio
    scene["containers"] = [{"name": "tank", "inner_size": [1.0, 0.5, 0.5], "wall_thickness": 0.02,
                            "position": [0.0, 0.0, 0.03]}]
    scene["fluid_blocks"] = [{"min": [-0.45, -0.2, 0.04], "max": [0.45, 0.2, 0.34]}]
    return decant.Simulation(scene, threads=2)


def load():
    return " ".join(f"{x:.1f}" for x in os.getloadavg())


def main():
    sims = {t: decant.Simulation(SCENE, threads=t) for t in THREADS}
    sims[2].step(100)  # the water settled in the pourer: the start of every sample
    start = sims[2].state_bytes()
    n = sims[2].n_particles
    start_file = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"decant-bench-{os.getpid()}.state")
    sims[2].save_state(start_file)
    for t in THREADS:  # warm: the workspaces sized, the worker threads started
        sims[t].restore(start)
        sims[t].step(10)

    mean = {(t, w): [] for t in THREADS for w in WAYS}
    single = {(t, w): [] for t in THREADS for w in ("python_once", "cpp_per_call")}
    load_before = load()
    try:
        for r in range(ROUNDS):
            for t in THREADS:
                order = ["python", "python_n", "cpp", "cli"]
                for way in order[r % len(order):] + order[:r % len(order)]:
                    if way == "python":
                        m, s = python_once(sims[t], start)
                        mean[t, "python_once"].append(m)
                        single[t, "python_once"].append(s)
                    elif way == "python_n":
                        mean[t, "python_n"].append(python_n(sims[t], start))
                    elif way == "cpp":
                        per_call, one_execute, s = cpp(t, start_file)
                        mean[t, "cpp_per_call"].append(per_call)
                        mean[t, "cpp_one_execute"].append(one_execute)
                        single[t, "cpp_per_call"].append(s)
                    else:
                        mean[t, "cli"].append(cli(t, start_file, n))
            print(f"  round {r + 1}/{ROUNDS} done (load {load()})", file=sys.stderr, flush=True)
    finally:
        os.remove(start_file)

    def interval(values, scale=1e3, digits=3):
        m, lo, hi = median_interval(values)
        return f"{scale * m:.{digits}f} [{scale * lo:.{digits}f}, {scale * hi:.{digits}f}]"

    print(f"{SCENE}, {n} particles, {STEPS} steps a sample, {ROUNDS} rounds, load average "
          f"(1, 5, 15 min) {load_before} before and {load()} after")
    print("medians over the rounds [95% interval]")
    print(f"{'ms per step (the mean of a sample)':48}" + "".join(f"{f'{t} thread' + 's' * (t > 1):>26}" for t in THREADS))
    for w in WAYS:
        print(f"  {LABELS[w]:46}" + "".join(f"{interval(mean[t, w]):>26}" for t in THREADS))
    print(f"{'ms a single step takes (median of a sample)':48}")
    for w in ("python_once", "cpp_per_call"):
        print(f"  {LABELS[w]:46}" + "".join(f"{interval(single[t, w]):>26}" for t in THREADS))
    print(f"{'sim.step() once per step / this, per round':48}")
    for w in WAYS[1:]:
        print(f"  {LABELS[w]:46}" + "".join(
            f"{interval([a / b for a, b in zip(mean[t, 'python_once'], mean[t, w])], 1, 3):>26}" for t in THREADS))
    print(f"  {'the same, for the median single step':46}" + "".join(
        f"{interval([a / b for a, b in zip(single[t, 'python_once'], single[t, 'cpp_per_call'])], 1, 3):>26}"
        for t in THREADS))
    print(f"{'the arena entered per step / once, per round':48}" + "".join(
        f"{interval([a / b for a, b in zip(mean[t, 'cpp_per_call'], mean[t, 'cpp_one_execute'])], 1, 3):>26}"
        for t in THREADS))
    print(f"{'2 threads / 1 thread, per round':48}")
    for w in WAYS:
        print(f"  {LABELS[w]:46}{interval([a / b for a, b in zip(mean[2, w], mean[1, w])], 1, 3):>26}")

    sim = sims[2]
    call = min(timeit.repeat(lambda: sim.step(0), number=2000, repeat=5)) / 2000
    print(f"sim.step(0), the call and refreshing the arrays: {1e6 * call:.2f} us")
    for s in (sim, big_scene(0.01)):
        access = min(timeit.repeat(lambda: s.positions, number=10000, repeat=5)) / 10000
        print(f"sim.positions, {s.n_particles:>7} particles: {1e6 * access:.2f} us per access")


if __name__ == "__main__":
    main()
