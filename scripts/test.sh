#!/usr/bin/env bash
# The test suite: installs what is missing, builds, runs every test (unit, in-process, multi-process over
# Fast DDS on loopback). Extra arguments go to ctest (for example -L unit).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
ctest --test-dir "$root/build" -j 2 --output-on-failure --timeout 900 "$@"
