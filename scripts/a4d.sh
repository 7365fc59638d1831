#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper's Section 5 comparison on the A4D aircraft
# (Petersen–Hollot robust control vs DOBC, Figs. 1 and 2), four processes over Fast DDS per run.
# Output: out/a4d/{a4d-robust,a4d-dobc}/ (recording.csv, metrics.json, states.png, estimate.png, ...),
#         out/a4d/comparison_states.png and out/a4d/comparison.md.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" --run  # not what only the tests need (scripts/test.sh installs that)
# Only what the comparison runs. A tree configured before with the tests keeps them; a new one is configured without
# them, which need packages --run does not install.
configure=()
[[ -f $root/build/CMakeCache.txt ]] || configure=(-DDOBCSIM_BUILD_TESTS=OFF -DDOBCSIM_BUILD_BENCH=OFF)
"$root/scripts/build.sh" --target dobcsim-run --target dobcsim-plant --target dobcsim-disturbance \
  --target dobcsim-observer --target dobcsim-controller "${configure[@]}"
out=${DOBCSIM_OUT:-$root/out/a4d}
"$root/build/bin/dobcsim-run" "$root/scenarios/a4d/robust.yaml" "$root/scenarios/a4d/dobc.yaml" --out "$out" \
  --domain "${DOBCSIM_DOMAIN:-0}" "$@"
echo "plots and metrics: $out (comparison_states.png, comparison.md, a4d-*/states.png, a4d-*/estimate.png)"
