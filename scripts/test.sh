#!/usr/bin/env bash
# The test suite: installs what is missing, builds, runs every test (unit, in-process, multi-process over
# Fast DDS on loopback). Extra arguments go to ctest (for example -L unit). Not the label `realtime` (the network
# model in a paced loop, tests/system/realtime_network_test.cpp): whether that loop survives depends on the
# machine's scheduling (tests/CMakeLists.txt), so it runs on demand: ctest --test-dir build -L realtime.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
ctest --test-dir "$root/build" -j 2 --output-on-failure --timeout 900 -LE '^realtime$' "$@"
