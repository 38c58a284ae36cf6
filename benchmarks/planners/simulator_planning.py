#!/usr/bin/python3
"""Planning time, plans found and success of `decant plan` with and without the simulator
model, on the test goals of an experiment's output folder.

  benchmarks/planners/simulator_planning.py BUILD_DIR EXPERIMENT_DIR [--goals N] [--tasks ...]

For each task, the first N test goals of the experiment's last round (its progress files;
the same goals "ours" and "control" were tested on) are planned twice with the folder's
models and MDEs: "ours" (model preconditions) and "ours + simulator" (`--simulator`), each
with seed 0, and every plan found is executed in the engine. The simulator's MDE must be in
the folder (`decant plan ... --models DIR --simulator --fit-simulator-mde` fits it once).
Prints, per task and planner, plans found and successes with Wilson 95% intervals, and
the median and 95th percentile of the planning time; --json FILE writes every run."""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import time


def wilson(k, n, z=1.96):
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def percentile(values, q):
    """Linear interpolation between order statistics (numpy's default)."""
    v = sorted(values)
    if not v:
        return float("nan")
    pos = q * (len(v) - 1)
    lo = math.floor(pos)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def plan(decant, models, task, goal, simulator, threads):
    cmd = [decant, "plan", "--task", task, "--goal", ",".join(repr(g) for g in goal), "--models", models,
           "--threads", str(threads)]
    if simulator:
        cmd.append("--simulator")
    t0 = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if r.returncode not in (0, 1):
        sys.exit("%s failed (%d):\n%s" % (" ".join(cmd), r.returncode, r.stderr))
    out = r.stdout
    found = re.search(r"^plan of (\d+) steps found in ([0-9.]+) s", out, re.M)
    missing = re.search(r"^no plan \((.*)\) after .*, ([0-9.]+) s$", out, re.M)
    if not found and not missing:
        sys.exit("%s: unexpected output:\n%s%s" % (" ".join(cmd), out, r.stderr))
    sim = re.search(r"^simulator: (\d+) edges queued, (\d+) simulated \((\d+) steps, ([0-9.]+) s, (\d+) reconstr",
                    out, re.M)
    return {
        "task": task, "goal": goal, "planner": "ours + simulator" if simulator else "ours",
        "found": bool(found), "steps": int(found.group(1)) if found else 0,
        "plan_seconds": float((found or missing).group(2)), "reason": missing.group(1) if missing else "",
        "success": "outcome: SUCCESS" in out, "wall_seconds": wall,
        "simulated_edges": int(sim.group(2)) if sim else 0, "simulated_steps": int(sim.group(3)) if sim else 0,
        "simulation_seconds": float(sim.group(4)) if sim else 0.0,
        "simulator_models": len(re.findall(r"with simulator", out)),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build_dir")
    ap.add_argument("experiment_dir")
    ap.add_argument("--goals", type=int, default=6, help="test goals per task (default 6)")
    ap.add_argument("--tasks", nargs="+", default=["water-in-box", "box-at-location"])
    ap.add_argument("--threads", type=int, default=1, help="engine threads (results do not depend on it)")
    ap.add_argument("--json", help="write every run to this file")
    a = ap.parse_args()
    decant = os.path.join(a.build_dir, "bin", "decant")
    with open(os.path.join(a.experiment_dir, "models", "manifest.json")) as f:
        manifest = json.load(f)
    if not any("simulator_deviation_file" in s for s in manifest["skills"].values()):
        sys.exit("%s has no simulator MDE: run decant plan ... --models %s --simulator --fit-simulator-mde first"
                 % (a.experiment_dir, a.experiment_dir))
    rnd = manifest["round"]
    runs = []
    for task in a.tasks:
        path = os.path.join(a.experiment_dir, "progress", "round_%d_test_%s_ours.json" % (rnd, task))
        with open(path) as f:
            records = json.load(f)
        records = records["records"] if isinstance(records, dict) else records
        goals = [r["goal"] for r in records][: a.goals]
        for k, goal in enumerate(goals):
            for simulator in (False, True):
                r = plan(decant, a.experiment_dir, task, goal, simulator, a.threads)
                runs.append(r)
                print("%s goal %d %s: %s, %.3f s%s" % (task, k, r["planner"],
                      ("plan of %d, %s" % (r["steps"], "success" if r["success"] else "failure")) if r["found"]
                      else "no plan (%s)" % r["reason"], r["plan_seconds"],
                      ", %d edges simulated (%d steps)" % (r["simulated_edges"], r["simulated_steps"]) if simulator
                      else ""), file=sys.stderr, flush=True)
    print("%-16s %-17s %5s %-22s %-22s %9s %9s %9s" % ("task", "planner", "goals", "plans found [95% CI]",
          "success|plan [95% CI]", "median s", "p95 s", "sim steps"))
    for task in a.tasks:
        for planner in ("ours", "ours + simulator"):
            rs = [r for r in runs if r["task"] == task and r["planner"] == planner]
            n, found = len(rs), sum(r["found"] for r in rs)
            ok = sum(r["success"] for r in rs)
            fl, fh = wilson(found, n)
            sl, sh = wilson(ok, found)
            times = [r["plan_seconds"] for r in rs]
            steps = [r["simulated_steps"] for r in rs]
            print("%-16s %-17s %5d %2d (%.2f-%.2f)%9s %2d/%-2d (%.2f-%.2f)%6s %9.3f %9.3f %9.0f" % (
                task, planner, n, found, fl, fh, "", ok, found, sl, sh, "", percentile(times, 0.5),
                percentile(times, 0.95), percentile(steps, 0.5)))
    if a.json:
        with open(a.json + ".tmp", "w") as f:
            json.dump(runs, f, indent=1)
        os.replace(a.json + ".tmp", a.json)


if __name__ == "__main__":
    main()
