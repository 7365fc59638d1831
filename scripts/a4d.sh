#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper's Section 5 comparison on the A4D aircraft
# (Petersen–Hollot robust control vs DOBC, Figs. 1 and 2), four processes over Fast DDS per run.
# Output: out/a4d/{a4d-robust,a4d-dobc}/ (recording.csv, metrics.json, states.png, estimate.png, ...),
#         out/a4d/comparison_states.png and out/a4d/comparison.md.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" --run  # not what only the tests need (scripts/test.sh installs that)
# Only what the comparison runs. A tree configured before keeps its settings (and its tests); a new one is configured
# without the tests, which need packages --run does not install, and, being a cold build, with the libraries in unity
# batches, which need less compile CPU (DOBCSIM_UNITY_BUILD, top-level CMakeLists.txt). The setting stays in ./build's
# cache, so a later scripts/build.sh there recompiles a whole batch for an edit (-DDOBCSIM_UNITY_BUILD=OFF to undo).
configure=()
[[ -f $root/build/CMakeCache.txt ]] || configure=(-DDOBCSIM_BUILD_TESTS=OFF -DDOBCSIM_BUILD_BENCH=OFF -DDOBCSIM_UNITY_BUILD=ON)
"$root/scripts/build.sh" --target dobcsim-run --target dobcsim-plant --target dobcsim-disturbance \
  --target dobcsim-observer --target dobcsim-controller "${configure[@]}"
out=${DOBCSIM_OUT:-$root/out/a4d}
"$root/build/bin/dobcsim-run" "$root/scenarios/a4d/robust.yaml" "$root/scenarios/a4d/dobc.yaml" --out "$out" \
  --domain "${DOBCSIM_DOMAIN:-0}" "$@"
echo "plots and metrics: $out (comparison_states.png, comparison.md, a4d-*/states.png, a4d-*/estimate.png)"
