#!/usr/bin/env bash
# Runs the learned-model benchmarks of decant and of scikit-learn on the very same data
# (written once to CSV) and prints a table of times and ratios.
#   benchmarks/models/run_ml_benchmarks.sh BUILD_DIR
# Needs BUILD_DIR/bin/decant_models_benchmark (cmake --build BUILD_DIR --target
# decant_models_benchmark) and /usr/bin/python3 with scikit-learn. Takes a few minutes:
# scikit-learn's GP fit at n = 2000 alone takes about two.
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR}
here=$(cd "$(dirname "$0")" && pwd)
bench="$build/bin/decant_models_benchmark"
[[ -x "$bench" ]] || { echo "$0: $bench not found; build the decant_models_benchmark target" >&2; exit 2; }
/usr/bin/python3 -c 'import sklearn' 2>/dev/null || { echo "$0: needs scikit-learn (apt-get install python3-sklearn)" >&2; exit 2; }
data=$(mktemp -d)
trap 'rm -rf "$data"' EXIT

"$bench" --write-data="$data"
"$bench" --data="$data" --benchmark_out="$data/decant.json" --benchmark_out_format=json
echo
/usr/bin/python3 "$here/sklearn_benchmark.py" "$data" "$data/decant.json"
