#!/usr/bin/env bash
# The networked-control study (docs/networked.md) in one command: how much delay and loss on each link of the A4D
# loop before DOBC loses its advantage over the robust law? Six sweeps (constant delay 0–50 ms and Bernoulli loss
# 0–30 % on the sensor, estimate and actuator links, each for both controllers; scenarios/networked/), then
# out/networked/networked.png and out/networked/study.md. Installs and builds what it needs; about 4 minutes on 2 cores.
# Usage: scripts/networked-study.sh [OUT]   (default out/networked; runs already done are not redone)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/networked}
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" --target dobcsim-sweep --target dobcsim-run --target dobcsim-plant --target dobcsim-disturbance \
  --target dobcsim-observer --target dobcsim-controller
for quantity in delay loss; do
  for link in sensor estimate actuator; do
    "$root/build/bin/dobcsim-sweep" "$root/scenarios/networked/${quantity}_$link.yaml" --out "$out/$quantity-$link" --no-plots ||
      [[ $? == 1 ]]  # 1: some runs diverged, which is a result here
  done
done
"$root/scripts/dobcsim-plot" network-study "$out"
echo "study: $out/networked.png, $out/study.md"
