#!/usr/bin/env bash
# Runs/s of an in-process sweep and its ratio to the numerics limit, with a dobcsim-run per case (--process-per-run,
# how sweeps ran before) and with the workers (the default), measured in one run (docs/benchmarks.md, "Sweeps").
# ratio = runs × steps per run × numerics per step / (wall × jobs): 1.0 would be every core doing nothing but the
# plant step, the observer update and the control law (dobcsim-bench-core, as bench/inprocess_ceiling.sh).
# That limit is open loop; the loop's own numerics are dearer (ClosedLoopNumerics: the A4D DOBC loop's numerics,
# without services, bus or recorder), so the ratio to those is printed too. It is the nominal case's: a sweep's
# cases vary the plant or the disturbance, and with them the right-hand sides a step.
# The two sweeps' results.csv must be the same bytes (checked; the script fails otherwise).
# Usage: bench/sweep_throughput.sh [BIN_DIR] [SWEEP_FILE] [JOBS]
#   default: build/bin scenarios/sweeps/a4d_epsilon_amplitude.yaml (30 runs of 20,000 steps) and every core.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build/bin}
sweep=${2:-$root/scenarios/sweeps/a4d_epsilon_amplitude.yaml}
jobs=${3:-$(nproc)}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
per_step_ns=$("$bin/dobcsim-bench-core" --benchmark_filter="PlantStep/dopri5/|ObserverUpdate|ControlLaw" \
  --benchmark_format=json --benchmark_min_time=0.5 2>/dev/null |
  python3 -c 'import json,sys; b=json.load(sys.stdin)["benchmarks"]; assert len(b) == 3, b; print(sum(x["real_time"] for x in b))')
closed_ns=$("$bin/dobcsim-bench-core" --benchmark_filter="ClosedLoopNumerics" --benchmark_format=json 2>/dev/null |
  python3 -c 'import json,sys; b=json.load(sys.stdin)["benchmarks"]; assert len(b) == 1, b; print(1e9 / b[0]["steps_per_s"])')
run() {  # label, extra args: prints "wall_seconds"
  local label=$1
  shift
  local t0 t1
  t0=$(date +%s.%N)
  "$bin/dobcsim-sweep" "$sweep" --out "$out/$label" --jobs "$jobs" --no-plots -q "$@" >"$out/$label.log" 2>&1 ||
    { cat "$out/$label.log" >&2; exit 1; }
  t1=$(date +%s.%N)
  python3 -c "print($t1 - $t0)"
}
ppr=$(run per-run --process-per-run)
wk=$(run workers)
cmp -s "$out/per-run/results.csv" "$out/workers/results.csv" || { echo "results.csv differ" >&2; exit 1; }
python3 - "$out/workers" "$per_step_ns" "$ppr" "$wk" "$jobs" "$closed_ns" <<'PY'
import csv, glob, json, sys
folder, ns, ppr, wk, jobs = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
closed = float(sys.argv[6])
rows = list(csv.DictReader(open(f"{folder}/results.csv")))
bad = [r["case"] for r in rows if r["status"] != "ok"]
assert not bad, f"runs that did not complete: {bad}"
steps = [json.load(open(f))["steps"] for f in glob.glob(f"{folder}/runs/*/*/run.json")]
assert len(steps) == len(rows), (len(steps), len(rows))
numerics = sum(steps) * ns * 1e-9
closed_work = sum(steps) * closed * 1e-9
steps = sum(steps) // len(rows)
print(f"{len(rows)} runs of {steps} steps on {jobs} cores; numerics {ns / 1000:.2f} µs a step = {numerics:.2f} s of work; "
      f"closed-loop numerics {closed / 1000:.2f} µs a step = {closed_work:.2f} s")
for label, wall in (("a dobcsim-run per case", ppr), ("workers (default)", wk)):
    print(f"{label:24s}: {wall:7.2f} s  {len(rows) / wall:6.2f} runs/s  ratio to the numerics limit {numerics / (wall * jobs):.2f}"
          f"  to the closed-loop numerics {closed_work / (wall * jobs):.2f}")
print(f"workers / a process per case: {ppr / wk:.2f}x the runs/s; results.csv the same bytes: yes")
PY
