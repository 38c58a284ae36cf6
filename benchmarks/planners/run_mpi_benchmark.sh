#!/usr/bin/env bash
# Goals executed per second by `decant study` on 1, 2 and 4 MPI ranks of this machine:
# the same study (the paper's settings and scene, fewer goals: mpi_study.json, seeds 0-1)
# run afresh for each rank count, its wall-clock time measured, and its study.json checked
# against the 1-rank run's. More ranks than cores need --oversubscribe; every rank gets
# cores / ranks engine threads (at least 1). Then the serial share, the fitting every rank
# repeats, from the 1-rank run's timing.json, and what Amdahl's law makes of it at 64 ranks.
#
# Usage: benchmarks/planners/run_mpi_benchmark.sh [BUILD_DIR] [RANKS ...]   (default: build 1 2 4)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
shift || true
ranks=("$@")
((${#ranks[@]})) || ranks=(1 2 4)
decant="$build/bin/decant"
config=${DECANT_BENCHMARK_CONFIG:-benchmarks/planners/mpi_study.json}  # a smaller one for a smoke test
seeds=0-1
cores=$(nproc)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# As root, Open MPI wants to be told twice (a benchmark machine, not the product).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg) on $cores cores"
printf "%-6s %-8s %-8s %-10s %-9s %s\n" ranks threads seconds "goals/s" speed-up "study.json"
base_seconds=""
for n in "${ranks[@]}"; do
  threads=$((cores / n))
  ((threads >= 1)) || threads=1
  dir="$out/ranks_$n"
  launcher=()
  ((n == 1)) || launcher=(mpirun -n "$n" --oversubscribe)
  start=$(date +%s.%N)
  "${launcher[@]}" "$decant" study --config "$config" --seeds "$seeds" --threads "$threads" --out "$dir" \
    > "$out/ranks_$n.log" 2>&1 || { cat "$out/ranks_$n.log"; exit 1; }
  end=$(date +%s.%N)
  /usr/bin/python3 - "$dir" "$start" "$end" "$n" "$threads" "$out/ranks_${ranks[0]}/study.json" "${base_seconds:-0}" <<'PY'
import glob, json, os, sys
folder, start, end, ranks, threads, base_study, base_seconds = sys.argv[1:8]
seconds = float(end) - float(start)
goals = sum(len(json.load(open(f))["records"]) for f in glob.glob(os.path.join(folder, "seed_*/progress/*.json")))
same = "identical" if open(os.path.join(folder, "study.json")).read() == open(base_study).read() else "DIFFERS"
speed_up = float(base_seconds) / seconds if float(base_seconds) > 0 else 1.0
print(f"{ranks:<6} {threads:<8} {seconds:<8.1f} {goals / seconds:<10.3f} {speed_up:<9.2f} {same}")
PY
  [[ -n "$base_seconds" ]] || base_seconds=$(/usr/bin/python3 -c "print($end - $start)")
done

# What the 1-rank study found (the same for every rank count).
sed -n '/^Figure 4 over/,$p' "$out/ranks_${ranks[0]}.log"

# The serial share: every rank fits every model itself, so fitting time does not shrink.
/usr/bin/python3 - "$out/ranks_${ranks[0]}" <<'PY'
import glob, json, os, sys
folder = sys.argv[1]
total = json.load(open(os.path.join(folder, "timing.json")))["seconds_this_run"]
fits = goals = 0.0
for f in glob.glob(os.path.join(folder, "seed_*/timing.json")):
    for step in json.load(open(f))["steps"]:
        if step["step"].startswith("fit"): fits += step["seconds"]
        else: goals += step["seconds"]
share = fits / total
print(f"\n1-rank run: {total:.1f} s in all, {goals:.1f} s planning and executing goals, "
      f"{fits:.2f} s fitting ({100 * share:.2f}% serial)")
for n in (2, 4, 16, 64, 256):
    print(f"  Amdahl with {share:.4f} serial: {n:>3} ranks -> at most {1 / (share + (1 - share) / n):6.1f}x")
PY
