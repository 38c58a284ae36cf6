#!/usr/bin/env bash
# Runs the ThreadSanitizer step (tests/README.md): the tests whose TBB loops run on two
# threads, and the self-check that a deliberate race is reported.
#   tests/tsan/run_tsan_tests.sh BUILD_DIR
# BUILD_DIR is a DECANT_TSAN=ON configuration with the `tsan_tests` target built:
#   cmake -S . -B build-tsan -DDECANT_TSAN=ON -DDECANT_BUILD_BENCHMARKS=OFF \
#         -DDECANT_BUILD_PYTHON=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build-tsan -j2 --target tsan_tests
# Any report not in tests/tsan.supp stops its test with exit code 66, which fails it.
# Extra arguments go to ctest (e.g. -V).
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR [CTEST_ARG...]}
shift
root=$(cd "$(dirname "$0")/../.." && pwd)
[[ -x "$build/bin/tsan_race_check" ]] || { echo "$0: $build/bin/tsan_race_check not found; build the 'tsan_tests' target" >&2; exit 2; }
# The thread-count tests of the engine and the models, the cell grid, the renderer's culling,
# the plugin host (whose skills run short simulations) and the self-check; not the long
# settling and shaking tests (over 20 minutes under TSan) nor the scikit-learn comparisons.
tests='^(CellGrid\.|Determinism\.(SameScene|EachSimdPath)|Moves\.|RandomForest\.|GaussianProcess\.'
tests+='|VisibleParticles\.|Handshake\.|MisbehavingPlugin\.|Deviation\.|ModelLookup\.|ModelInstanceChecks\.'
tests+='|AbiGrowth\.|ContainerRoles\.|TaskPlugins\.|TsanSelfCheck\.)'
TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$root/tests/tsan.supp \
  ctest --test-dir "$build" --output-on-failure -j2 --timeout 900 -R "$tests" "$@"
