#!/usr/bin/env bash
# Configures and builds dobcsim in ./build (Release with debug info).
# Usage: scripts/build.sh [--target T]... [extra cmake configure args]   (no --target: everything, tests included)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
targets=()
while (($#)) && [[ $1 == --target ]]; do
  targets+=(--target "$2")
  shift 2
done
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Paths relative to the checkout and the working directory not hashed: a fresh clone elsewhere, or the image's
  # build in /src (docker/Dockerfile, CCACHE_DIR), reuses the cache.
  export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1
  # The libraries' precompiled headers (common/core/CMakeLists.txt) are cached only with these (ccache's manual,
  # "Precompiled headers": CMake includes the PCH with -include, the form ccache needs no -fpch-preprocess for).
  export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:+$CCACHE_SLOPPINESS,}pch_defines,time_macros
fi
# Everything (no --target) is the tests and benchmarks too: say so, as a build of some targets may have configured
# the tree without them (scripts/a4d.sh, on a machine that has only what --run installs).
everything=()
((${#targets[@]} == 0)) && everything=(-DDOBCSIM_BUILD_TESTS=ON -DDOBCSIM_BUILD_BENCH=ON)
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" "${everything[@]}" "$@" >/dev/null
cmake --build "$root/build" -j "$(nproc)" "${targets[@]}"
