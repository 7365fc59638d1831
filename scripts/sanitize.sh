#!/usr/bin/env bash
# The test suite built and run under a sanitizer, each in its own build folder:
#   address         AddressSanitizer + UndefinedBehaviorSanitizer, the whole suite (every label; the Load.* tests
#                   excepted, as in the container stage: they repeat the native stage's load runs; the heap count
#                   under valgrind is not built): clang, build-asan. Every service the system tests start is
#                   instrumented, and the SDK examples are built against the instrumented package. In .ci/run: about
#                   9 min to build and 6 to test on 2 cores, cold. The scenario loader's fuzz target is built in the
#                   same tree (-DDOBCSIM_FUZZ=ON adds libFuzzer's coverage instrumentation), so
#                   `scripts/fuzz.sh SECONDS build-asan` then fuzzes without a build of its own.
#   address-layers  the same sanitizers on the unit and integration layers only (the numerical core, the loader,
#                   the services on the in-memory bus with their threads, the runner's supervision, the signal
#                   handling, the sweeps): clang, build-asan-layers, with the fuzz target too. A quicker local check.
#   thread          ThreadSanitizer on those layers: gcc, build-tsan. In .ci/run.
# Both at -O1 with line tables only (-g1): about half the compile time of -O2 -g, and reports still give file:line.
# A report fails the test that caused it (halt_on_error). Leaks are not checked (LSan would report CSDP's and
# yaml-cpp's process-lifetime allocations). Fast DDS 2.9 frees objects of its statistics module through a pointer
# of another type (new-delete-type-mismatch, inside libfastrtps, which is not instrumented): that one check is off.
# Usage: scripts/sanitize.sh address|address-layers|thread [extra ctest args]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
kind=${1:-}
extra=()
# The FMU loader against the test FMUs (built without sanitizers, as other tools' FMUs are) and the recording formats
# against their independent readers.
layer_extra=(fmi_tests dobcsim-test-fmus dobcsim-test-fmus-selfcheck formats_tests formats_convert)
case $kind in
  address) flags=address,undefined dir=build-asan compiler=clang++ deps=(--fuzz) extra=(-DDOBCSIM_FUZZ=ON)
           targets=(all) select=(-E '^Load[.]') ;;
  address-layers) flags=address,undefined dir=build-asan-layers compiler=clang++ deps=(--fuzz) extra=(-DDOBCSIM_FUZZ=ON)
                  targets=(core_tests config_tests runtime_tests sweep_tests sdk_unit_tests dobcsim-fuzz-scenario "${layer_extra[@]}")
                  select=(-L 'unit|integration') ;;
  thread) flags=thread dir=build-tsan compiler=g++ deps=()
          targets=(core_tests config_tests runtime_tests sweep_tests sdk_unit_tests "${layer_extra[@]}") select=(-L 'unit|integration') ;;
  *) echo "usage: scripts/sanitize.sh address|address-layers|thread [ctest args]" >&2; exit 2 ;;
esac
shift
"$root/scripts/install-deps.sh" "${deps[@]}"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$root"
  # precompiled headers (scripts/build.sh)
  export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:+$CCACHE_SLOPPINESS,}pch_defines,time_macros
fi
start=$(date +%s)
cmake -S "$root" -B "$root/$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$compiler" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DDOBCSIM_SANITIZE=$flags -DDOBCSIM_BUILD_BENCH=OFF \
  "${extra[@]}" "${launcher[@]}" >/dev/null
cmake --build "$root/$dir" -j "$(nproc)" --target "${targets[@]}"
echo "sanitize $kind: built in $(( $(date +%s) - start )) s"
export ASAN_OPTIONS=detect_leaks=0:new_delete_type_mismatch=0:abort_on_error=0:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
start=$(date +%s)
ctest --test-dir "$root/$dir" -j 2 --output-on-failure --timeout 900 "${select[@]}" "$@"
echo "sanitize $kind: tests passed in $(( $(date +%s) - start )) s"
