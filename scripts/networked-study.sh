#!/usr/bin/env bash
# The networked-control study (docs/networked.md) in one command: how much delay and loss on each link of the A4D
# loop before DOBC loses its advantage over the robust law? Six sweeps (constant delay 0–50 ms and Bernoulli loss
# 0–30 % on the sensor, estimate and actuator links, each for both controllers; scenarios/networked/), then
# OUT/networked.png and OUT/study.md.
#
# From the source tree (scripts/networked-study.sh) it installs and builds what it needs (about 4 minutes on 2
# cores) and runs build/bin/dobcsim-sweep on scenarios/networked; OUT defaults to out/networked.
# Installed (bin/dobcsim-networked-study) it builds nothing: it runs the dobcsim-sweep and dobcsim-plot beside it
# (else the ones on $PATH) on the installed share/dobcsim/scenarios/networked; OUT defaults to ./networked.
#
# Usage: networked-study.sh [--list] [OUT]   (runs already done are not redone)
#   --list   print the files it uses and each sweep's cases (dobcsim-sweep --list), run nothing
#   --help   this text
set -euo pipefail
here=$(cd "$(dirname "$(readlink -f "$0")")" && pwd)
list=0
while (($#)); do
  case $1 in
    -h | --help)
      sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"
      exit 0
      ;;
    --list)
      list=1
      shift
      ;;
    -*)
      echo "networked-study: unknown option '$1'; expected --list, --help or the output folder" >&2
      exit 2
      ;;
    *) break ;;
  esac
done
if [[ -x $here/build.sh && -f $here/../CMakeLists.txt ]]; then  # scripts/ of the source tree
  root=$(cd "$here/.." && pwd)
  out=${1:-$root/out/networked}
  scenarios=$root/scenarios
  "$root/scripts/install-deps.sh"
  "$root/scripts/build.sh" --target dobcsim-sweep --target dobcsim-run --target dobcsim-plant --target dobcsim-disturbance \
    --target dobcsim-observer --target dobcsim-controller
  sweep=$root/build/bin/dobcsim-sweep
  plot=$root/scripts/dobcsim-plot
else  # installed: <prefix>/bin, with the data in <prefix>/share/dobcsim
  out=${1:-$PWD/networked}
  find_tool() {  # beside this script, else on $PATH
    if [[ -x $here/$1 ]]; then
      echo "$here/$1"
    elif command -v "$1" >/dev/null; then
      command -v "$1"
    else
      echo "networked-study: $1 is neither beside $here/$(basename "$0") nor on \$PATH" >&2
      exit 3
    fi
  }
  sweep=$(find_tool dobcsim-sweep)
  plot=$(find_tool dobcsim-plot)
  scenarios=$(cd "$(dirname "$(readlink -f "$sweep")")/.." && pwd)/share/dobcsim/scenarios  # the sweep's own prefix
fi
if [[ ! -d $scenarios/networked ]]; then
  echo "networked-study: no folder $scenarios/networked (the study's sweep files)" >&2
  exit 3
fi
if ((list)); then
  echo "sweep: $sweep"
  echo "plot: $plot"
  echo "sweeps: $scenarios/networked"
fi
for quantity in delay loss; do
  for link in sensor estimate actuator; do
    if ((list)); then
      "$sweep" "$scenarios/networked/${quantity}_$link.yaml" --list
      continue
    fi
    "$sweep" "$scenarios/networked/${quantity}_$link.yaml" --out "$out/$quantity-$link" --no-plots ||
      [[ $? == 1 ]]  # 1: some runs diverged, which is a result here
  done
done
if ((list)); then
  exit 0
fi
"$plot" network-study "$out"
echo "study: $out/networked.png, $out/study.md"
