#!/usr/bin/env bash
# Steps/s of the A4D DOBC case in-process and distributed against the numerics alone, as ratios measured in one
# run (docs/benchmarks.md). The numerics ceiling is 1 / (plant step + observer update + control law) from
# dobcsim-bench-core; "ratio to the ceiling" = steps/s × that per-step time. That ceiling is open loop (u = 0.5):
# the closed loop's plant needs more right-hand sides a step, so the script also times ClosedLoopNumerics (the
# loop's own numerics in its order, without services, bus or recorder) and gives the ratio to it, where 1.0
# would be no overhead at all.
# Usage: bench/inprocess_ceiling.sh [BIN_DIR] [SCENARIO] [REPEATS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build/bin}
scenario=${2:-$root/scenarios/a4d/dobc.yaml}
repeats=${3:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
best() {  # the best steps/s of `repeats` runs in a mode
  local mode=$1 best=0
  for i in $(seq "$repeats"); do
    if [[ $mode == in-process ]]; then
      "$bin/dobcsim-run" "$scenario" --out "$out/$mode-$i" --in-process --no-plots -q 2>/dev/null
    else
      "$bin/dobcsim-run" "$scenario" --out "$out/$mode-$i" --domain $((180 + i)) --no-plots -q 2>/dev/null
    fi
    best=$(python3 -c "import json; print(max($best, json.load(open('$out/$mode-$i/run.json'))['steps_per_second']))")
  done
  echo "$best"
}
inproc=$(best in-process)
dist=$(best distributed)
# The plant step of the scenario's own integrator (plant.integrator.method of the resolved scenario).
method=$(sed -n 's/^ *method: *\([a-z0-9]*\).*/\1/p' "$out/in-process-1/scenario.yaml" | head -1)
per_step_ns=$("$bin/dobcsim-bench-core" --benchmark_filter="PlantStep/$method/|ObserverUpdate|ControlLaw" \
  --benchmark_format=json --benchmark_min_time=0.5 2>/dev/null |
  python3 -c 'import json,sys; b=json.load(sys.stdin)["benchmarks"]; assert len(b) == 3, b; print(sum(x["real_time"] for x in b))')
closed_ns=$("$bin/dobcsim-bench-core" --benchmark_filter="ClosedLoopNumerics" --benchmark_format=json 2>/dev/null |
  python3 -c 'import json,sys; b=json.load(sys.stdin)["benchmarks"]; assert len(b) == 1, b; print(1e9 / b[0]["steps_per_s"])')
cmp -s "$out/in-process-1/recording.csv" "$out/distributed-1/recording.csv" && same=yes || same=NO
python3 - "$per_step_ns" "$inproc" "$dist" "$same" "$method" "$closed_ns" <<'PY'
import sys
ns, ip, d, same, method, closed = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), sys.argv[4], sys.argv[5], float(sys.argv[6])
ceiling = 1e9 / ns
print(f"numerics per step (plant {method} + observer + law): {ns / 1000:.2f} µs → ceiling {ceiling:,.0f} steps/s")
print(f"closed-loop numerics (ClosedLoopNumerics): {closed / 1000:.2f} µs a step; the ceiling's best ratio with no "
      f"overhead at all: {ns / closed:.2f}")
print(f"in-process : {ip:>9,.0f} steps/s   ratio to the ceiling {ip / ceiling:.2f}   to the closed-loop numerics {ip * closed / 1e9:.2f}")
print(f"distributed: {d:>9,.0f} steps/s   ratio to the ceiling {d / ceiling:.2f}   in-process / distributed {ip / d:.1f}×")
print(f"recordings in-process = distributed, byte for byte: {same}")
PY
