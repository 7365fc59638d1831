#!/usr/bin/env bash
# The unit and integration layers (core, config, runtime and sweep tests: the numerical core, the services on
# the in-memory bus, the runner's supervision; no Fast DDS) built and run under a sanitizer, in their own build
# folder: `address` = AddressSanitizer + UndefinedBehaviorSanitizer (build-asan). Any report fails the test that
# caused it. Not in .ci/run yet: its cold build is ~30 CPU-minutes (gcc with ASan on the Eigen-heavy core), about
# 16 min on 2 idle cores, which the CI budget does not have room for beside the native and container stages.
# ThreadSanitizer (DOBCSIM_SANITIZE=thread) is configurable but has not been run; this script does not offer it yet.
# Usage: scripts/sanitize.sh address [extra ctest args]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
kind=${1:-}
case $kind in
  address) flags=address,undefined dir=build-asan ;;
  *) echo "usage: scripts/sanitize.sh address [ctest args]" >&2; exit 2 ;;
esac
shift
"$root/scripts/install-deps.sh"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$root"
fi
cmake -S "$root" -B "$root/$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDOBCSIM_SANITIZE=$flags \
  -DDOBCSIM_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
targets=(core_tests config_tests runtime_tests sweep_tests)
cmake --build "$root/$dir" -j "$(nproc)" --target "${targets[@]}"
# LSan: CSDP and yaml-cpp keep process-lifetime allocations; leaks are not what this stage checks.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$root/$dir" -j 2 --output-on-failure --timeout 900 -L 'unit|integration' "$@"
