#!/usr/bin/env bash
# The engine's two scaling goals, measured and printed as one table:
#   - the 2-thread speed-up on one scene (goal >= 1.9x): the 59,582-particle dam break on 1
#     and on 2 threads in alternating batches from the same warm state (same machine load);
#   - the cost per particle-step from 10k to 1M particles on 2 threads (goal: flat within
#     +-30% of the mean): dam breaks of the same spacing, so the same neighbourhoods.
#   benchmarks/engine/run_scaling.sh BUILD_DIR
# Needs BUILD_DIR/bin/fluid_benchmarks (cmake --build BUILD_DIR --target fluid_benchmarks)
# and about 1 GB of memory; takes 2-3 minutes on a quiet 2-core machine. The load average
# before and after is printed with the table: on a shared machine the rates fall with it.
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR}
bench="$build/bin/fluid_benchmarks"
[[ -x "$bench" ]] || { echo "$0: $bench not found; build the fluid_benchmarks target" >&2; exit 2; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
"$bench" --benchmark_filter='BM_DamBreakThreadScaling|BM_DamBreak/particles:(10000|60000|250000)/threads:2/|DamBreak1M' \
  --benchmark_out="$out" --benchmark_out_format=json
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
echo
/usr/bin/python3 - "$out" "$load_before" "$load_after" <<'PY'
import json, sys
runs = [b for b in json.load(open(sys.argv[1]))["benchmarks"] if b.get("run_type", "iteration") == "iteration"]
print(f"load average (1, 5, 15 min): {sys.argv[2]} before, {sys.argv[3]} after")
for b in runs:
    if b["name"].startswith("BM_DamBreakThreadScaling"):
        n = int(b["particles"])
        print(f"\n2-thread speed-up, dam break of {n:,} particles (alternating batches of 10 steps, goal >= 1.9x)")
        print(f"  1 thread  {b['one_thread_particle_steps_per_s'] / 1e6:6.2f} M particle-steps/s")
        print(f"  2 threads {b['particle_steps_per_s'] / 1e6:6.2f} M particle-steps/s")
        print(f"  speed-up  {b['two_thread_speedup']:6.2f}x")
sizes = sorted((int(b["particles"]), 1e9 / b["particle_steps_per_s"], b)
               for b in runs if "threads:2" in b["name"] and not b["name"].startswith("BM_DamBreakThreadScaling"))
if sizes:
    mean = sum(c for _, c, _ in sizes) / len(sizes)
    print("\nCost per particle-step on 2 threads (goal: within +-30% of the mean)")
    print("  particles   ns per particle-step   vs mean   neighbour overflows per step")
    for n, cost, b in sizes:
        print(f"  {n:9,}   {cost:20.1f}   {100 * (cost / mean - 1):+6.1f}%   {b.get('neighbour_overflows_per_step', 0):.0f}")
    spread = max(c for _, c, _ in sizes) / min(c for _, c, _ in sizes)
    print(f"  largest / smallest cost: {spread:.2f}")
PY
