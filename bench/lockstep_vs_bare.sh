#!/usr/bin/env bash
# Benchmark (issue "Core", item 12; issue 13): steps per second of dobcsim's four-process A4D DOBC lockstep loop
# against a bare Fast DDS ring with the same number of hops on the loop's critical path (plant → observer →
# controller → plant: 3), all measured in this run, on this machine, one after the other. The loop runs twice:
# with the default run.dispatch: callback (a component handles a sample in the DDS callback that received it) and
# with run.dispatch: thread (it hands the sample to its own thread, as the bare "thread" ring does). Prints the
# ratios and checks that both dispatches recorded the same bytes. dobcsim's rate is run.json's loop_steps_per_second
# (release to the last row recorded), as the ring counts from its first write to its last round; steps_per_second
# (to the end of the run: the components' exit, the files) is printed beside it. A 2-hop callback ring is timed too:
# the critical path a loop would have if the controller completed the observer's estimate itself (issue 26, goal 3:
# lockstep >= 1.2x the 3-hop ring and >= 0.8x the 2-hop ring).
#   bench/lockstep_vs_bare.sh [build-dir] [repeats]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
repeats=${2:-3}
qos=$root/config/dds/dobcsim_qos.xml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
rate() { python3 -c "import json;print(json.load(open('$1/run.json'))['loop_steps_per_second'])"; }  # the loop alone, as the ring counts its rounds
printf 'include: %s\nrun: {dispatch: thread}\n' "$root/scenarios/a4d/dobc.yaml" >"$tmp/dobc_thread.yaml"

loop=() queued=() whole=() cb=() th=() cb2=()
for i in $(seq "$repeats"); do
  "$build/bin/dobcsim-run" "$root/scenarios/a4d/dobc.yaml" --out "$tmp/run$i" --domain 150 --no-plots -q 2>/dev/null
  loop+=("$(rate "$tmp/run$i")")
  whole+=("$(python3 -c "import json;print(round(json.load(open('$tmp/run$i/run.json'))['steps_per_second']))")")
  "$build/bin/dobcsim-run" "$tmp/dobc_thread.yaml" --out "$tmp/thread$i" --domain 153 --no-plots -q 2>/dev/null
  queued+=("$(rate "$tmp/thread$i")")
  cmp -s "$tmp/run$i/recording.csv" "$tmp/thread$i/recording.csv" || { echo "the two dispatches recorded different bytes" >&2; exit 1; }
  cb+=("$("$build/bin/dobcsim-bench-chain" --hops 3 --rounds 20000 --domain 151 --mode callback --qos "$qos" | sed 's/.*rounds_per_second=//')")
  th+=("$("$build/bin/dobcsim-bench-chain" --hops 3 --rounds 20000 --domain 152 --mode thread --qos "$qos" | sed 's/.*rounds_per_second=//')")
  cb2+=("$("$build/bin/dobcsim-bench-chain" --hops 2 --rounds 20000 --domain 154 --mode callback --qos "$qos" | sed 's/.*rounds_per_second=//')")
done
L=$(printf '%s\n' "${loop[@]}" | median); Q=$(printf '%s\n' "${queued[@]}" | median)
C=$(printf '%s\n' "${cb[@]}" | median); T=$(printf '%s\n' "${th[@]}" | median); C2=$(printf '%s\n' "${cb2[@]}" | median)
printf 'dobcsim lockstep, A4D DOBC, dispatch: callback:   %8.0f steps/s   (runs: %s)\n' "$L" "${loop[*]}"
printf '  (the same runs to the end of each, exit and files included: %s steps/s)\n' "${whole[*]}"
printf 'dobcsim lockstep, A4D DOBC, dispatch: thread:     %8.0f steps/s   (runs: %s)\n' "$Q" "${queued[*]}"
printf 'bare ring, 3 hops, write in callback:             %8.0f rounds/s  (runs: %s)\n' "$C" "${cb[*]}"
printf 'bare ring, 3 hops, hand-off to a thread:          %8.0f rounds/s  (runs: %s)\n' "$T" "${th[*]}"
printf 'bare ring, 2 hops, write in callback:             %8.0f rounds/s  (runs: %s)\n' "$C2" "${cb2[*]}"
python3 -c "print(f'callback dispatch vs callback ring: {$L/$C:.2f}x (goal: >= 0.8x)   thread dispatch vs thread ring: {$Q/$T:.2f}x   recordings identical'); print(f'callback dispatch vs the 2-hop callback ring: {$L/$C2:.2f}x; 2-hop ring / 3-hop ring: {$C2/$C:.2f}x')"
