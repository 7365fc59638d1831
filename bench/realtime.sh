#!/usr/bin/env bash
# Real time: the A4D DOBC loop paced at 1/h by the wall clock, four processes over Fast DDS, with and without
# SCHED_FIFO + mlockall (run.priority, run.lock_memory). Prints, per case, the step latency (x_k published → u_k
# arrived) p50 / p99 / max and the deadline misses, from run.json. A benchmark, not a test: the figures depend on
# the machine and what else runs on it.
# Usage: bench/realtime.sh [BIN_DIR] [SECONDS]     (default build/bin, 60)
#        CASES="fifo-1k fifo-1k-pinned" bench/realtime.sh   runs only the cases named
# The last rows (bare-*) are the floor: a bare Fast DDS ring of 3 hops paced the same way (dobcsim-bench-chain --rate).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build/bin}
seconds=${2:-60}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Pinned cases: the plant (which paces the loop) alone on the last CPU, the other components on the first
# (scenario key cpu:), and a stress-ng load, if any, on the first too.
cpus=$(nproc)
first=0 last=$((cpus - 1))
pinned="plant: {cpu: $last}
disturbance: {cpu: $first}
observers: {dob: {cpu: $first}}
controllers: {dobc: {cpu: $first}}"

# case NAME STEP PRIORITY LOCK [STRESS] [PIN]: one run of `seconds` s at step STEP s.
case_run() {
  local name=$1 step=$2 prio=$3 lock=$4 stress=${5:-} pin=${6:-}
  if [[ -n ${CASES:-} && " $CASES " != *" $name "* ]]; then return 0; fi
  cat >"$work/$name.yaml" <<YAML
include: $root/scenarios/a4d/dobc.yaml
name: $name
time: {step: $step, duration: $seconds}
metrics: {window_start: 1, estimate_window: 1}
run: {mode: realtime, priority: $prio, lock_memory: $lock}
YAML
  [[ -n $pin ]] && echo "$pinned" >>"$work/$name.yaml"
  local spid=""
  if [[ -n $stress ]]; then
    if [[ -n $pin ]]; then
      taskset -c "$first" stress-ng --cpu 1 --timeout $((seconds + 30))s >/dev/null 2>&1 &
    else
      stress-ng --cpu 1 --timeout $((seconds + 30))s >/dev/null 2>&1 &
    fi
    spid=$!
  fi
  "$bin/dobcsim-run" "$work/$name.yaml" --out "$work/$name" --domain 195 --no-plots -q >"$work/$name.log" 2>&1 || true
  [[ -n $spid ]] && { kill "$spid" 2>/dev/null || true; wait "$spid" 2>/dev/null || true; }
  python3 - "$work/$name/run.json" "$name" "$step" "$seconds" "$(grep -rho 'real time: .*' "$work/$name/logs" 2>/dev/null | head -1)" <<'PY'
import json, sys
path, name, step, seconds, rt = sys.argv[1:]
try:
    j = json.load(open(path))
except Exception as e:
    print(f"| {name} | (no run.json: {e}) |"); sys.exit(0)
def find(o):
    if isinstance(o, dict):
        if "latency_ms" in o and "deadline_misses" in o: return o
        for v in o.values():
            r = find(v)
            if r: return r
    return None
s = find(j)
steps = round(float(seconds) / float(step))
l = s["latency_ms"]
print(f"| {name} | {1/float(step):.0f} Hz | {l['p50']:.3f} / {l['p99']:.3f} / {l['max']:.2f} ms | "
      f"{s['deadline_misses']} ({100*s['deadline_misses']/steps:.2f} %) | {rt or 'default scheduler'} |")
PY
}

echo "| case | rate | latency p50 / p99 / max | deadline misses | scheduling |"
echo "|---|---|---|---|---|"
case_run plain-1k 0.001 0 off
case_run fifo-1k 0.001 80 on
case_run fifo-2k 0.0005 80 on
case_run fifo-4k 0.00025 80 on
case_run fifo-500 0.002 80 on
case_run fifo-250 0.004 80 on
case_run plain-1k-stress 0.001 0 off stress
case_run fifo-1k-stress 0.001 80 on stress
case_run fifo-1k-pinned 0.001 80 on "" pin
case_run fifo-2k-pinned 0.0005 80 on "" pin
case_run fifo-1k-pinned-stress 0.001 80 on stress pin

# The floor: a bare 3-hop Fast DDS ring (same QoS, same type, writes in the callback, no dobcsim code) paced the
# same way, its misses counted as the plant counts them (round k not back by T_{k+1}).
bare_run() {
  local name=$1 rate=$2 fifo=$3
  if [[ -n ${CASES:-} && " $CASES " != *" $name "* ]]; then return 0; fi
  local out
  out=$("$bin/dobcsim-bench-chain" --hops 3 --rate "$rate" --rounds $((seconds * rate)) --fifo "$fifo" --domain 194 \
          --qos "$root/config/dds/dobcsim_qos.xml" 2>&1 | grep '^bare_chain paced' || true)
  python3 - "$name" "$rate" "$fifo" "$out" <<'PY'
import re, sys
name, rate, fifo, out = sys.argv[1:]
m = re.search(r"p50=(\S+) p99=(\S+) max=(\S+) misses=(\d+) \((\S+) %\)", out)
if not m:
    print(f"| {name} | (no result: {out!r}) |"); sys.exit(0)
sched = "bare ring; SCHED_FIFO priority 80; memory locked" if fifo != "0" else "bare ring; default scheduler"
print(f"| {name} | {rate} Hz | {float(m[1]):.3f} / {float(m[2]):.3f} / {float(m[3]):.2f} ms | {m[4]} ({m[5]} %) | {sched} |")
PY
}
bare_run bare-fifo-1k 1000 80
bare_run bare-fifo-500 500 80
bare_run bare-fifo-250 250 80
bare_run bare-plain-1k 1000 0
