#!/usr/bin/env bash
# Benchmark (issue "Core", item 12): steps per second of dobcsim's four-process A4D DOBC lockstep loop against a
# bare Fast DDS ring with the same number of hops on the loop's critical path (plant → observer → controller →
# plant: 3), both measured in this run, on this machine, one after the other. Prints the ratio.
#   bench/lockstep_vs_bare.sh [build-dir] [repeats]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
repeats=${2:-3}
qos=$root/config/dds/dobcsim_qos.xml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

loop=() cb=() th=()
for i in $(seq "$repeats"); do
  "$build/bin/dobcsim-run" "$root/scenarios/a4d/dobc.yaml" --out "$tmp/run$i" --domain 150 --no-plots -q 2>/dev/null
  loop+=("$(python3 -c "import json;print(json.load(open('$tmp/run$i/run.json'))['steps_per_second'])")")
  cb+=("$("$build/bin/dobcsim-bench-chain" --hops 3 --rounds 20000 --domain 151 --mode callback --qos "$qos" | sed 's/.*rounds_per_second=//')")
  th+=("$("$build/bin/dobcsim-bench-chain" --hops 3 --rounds 20000 --domain 152 --mode thread --qos "$qos" | sed 's/.*rounds_per_second=//')")
done
L=$(printf '%s\n' "${loop[@]}" | median); C=$(printf '%s\n' "${cb[@]}" | median); T=$(printf '%s\n' "${th[@]}" | median)
printf 'dobcsim lockstep, A4D DOBC, 4 processes + runner: %8.0f steps/s   (runs: %s)\n' "$L" "${loop[*]}"
printf 'bare ring, 3 hops, write in callback:             %8.0f rounds/s  (runs: %s)\n' "$C" "${cb[*]}"
printf 'bare ring, 3 hops, hand-off to a thread:          %8.0f rounds/s  (runs: %s)\n' "$T" "${th[*]}"
python3 -c "print(f'ratio vs callback ring: {$L/$C:.2f}x   ratio vs thread ring: {$L/$T:.2f}x   (goal: >= 0.8x)')"
