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
  export CCACHE_BASEDIR="$root"  # paths relative to the checkout: a fresh clone elsewhere reuses the cache
fi
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" "$@" >/dev/null
cmake --build "$root/build" -j "$(nproc)" "${targets[@]}"
