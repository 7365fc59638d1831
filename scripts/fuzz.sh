#!/usr/bin/env bash
# Fuzzes the scenario loader for a bounded time (libFuzzer, ASan, UBSan; tests/fuzz/scenario_fuzzer.cpp): the corpus
# starts from every scenario in scenarios/, the fuzzer runs in scenarios/a4d (so includes of the A4D files load).
# A crash, a sanitizer report or an input slower than 20 s fails it; the input is kept in BUILD/crashes.
# Usage: scripts/fuzz.sh [SECONDS] [BUILD]   (default 60, build-fuzz)
#   BUILD: a build folder configured with -DDOBCSIM_FUZZ=ON already (e.g. build-asan-layers, which
#   scripts/sanitize.sh address-layers makes): the target is built there, nothing is configured.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
build="$root/${2:-build-fuzz}"
"$root/scripts/install-deps.sh" --fuzz
if [ -z "${2:-}" ]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$root"
  # precompiled headers (scripts/build.sh)
  export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:+$CCACHE_SLOPPINESS,}pch_defines,time_macros
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
    -DDOBCSIM_FUZZ=ON -DDOBCSIM_BUILD_TESTS=OFF -DDOBCSIM_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
elif ! grep -q '^DOBCSIM_FUZZ:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null; then
  echo "fuzz: $build is not a build configured with -DDOBCSIM_FUZZ=ON" >&2
  exit 2
fi
cmake --build "$build" -j "$(nproc)" --target dobcsim-fuzz-scenario
corpus="$build/corpus"
crashes="$build/crashes"
mkdir -p "$corpus" "$crashes"
while IFS= read -r f; do  # scenarios/a4d/dobc.yaml → corpus/a4d_dobc.yaml (names repeat across folders)
  rel=${f#"$root/scenarios/"}
  cp "$f" "$corpus/${rel//\//_}"
done < <(find "$root/scenarios" -name '*.yaml')
cd "$root/scenarios/a4d"
# Fast DDS is not linked; LSan would report CSDP's and yaml-cpp's process-lifetime allocations: leaks are not checked.
ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 \
  "$build/bin/dobcsim-fuzz-scenario" "$corpus" -max_total_time="$seconds" -timeout=20 -max_len=16384 \
  -rss_limit_mb=4096 -artifact_prefix="$crashes/" -print_final_stats=1 2>&1 | tail -25
echo "fuzz: no crash in $seconds s"
