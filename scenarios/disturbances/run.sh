#!/usr/bin/env bash
# Runs each disturbance scenario, DOBC against robust, over Fast DDS, and prints the metrics table.
#   scenarios/disturbances/run.sh [out-dir] [extra dobcsim-run args]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-$root/out/disturbances}
shift || true
for d in constant ramp two_harmonics; do
  "$root/build/bin/dobcsim-run" "$here/${d}_robust.yaml" "$here/${d}_dobc.yaml" --out "$out/$d" -q "$@"
done
for d in constant ramp two_harmonics; do echo "## $d"; cat "$out/$d/comparison.md"; echo; done
