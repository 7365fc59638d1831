#!/usr/bin/env bash
# Steps/s of the distributed A4D DOBC run with DDS Security (authentication, access control, AES-GCM on discovery,
# liveliness, metadata and data) against the same run without, interleaved so both see the same machine load; the
# ratio is the median of the pairs' ratios. Also checks that every secure recording equals the plain one.
# LEVEL: the protection level of the secure runs (run.protection: encrypt, payload or sign; docs/security.md).
# Usage: bench/secure_vs_plain.sh [BIN_DIR] [SCENARIO] [PAIRS] [LEVEL]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build/bin}
scenario=${2:-$root/scenarios/a4d/dobc.yaml}
pairs=${3:-3}
level=${4:-encrypt}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
secure_scenario="$out/secure.yaml"
printf 'include: %s\nrun: {protection: %s}\n' "$(realpath "$scenario")" "$level" > "$secure_scenario"
rates=()
for i in $(seq "$pairs"); do
  for mode in plain secure; do
    extra=() file=$scenario
    [[ $mode == secure ]] && extra=(--secure) file=$secure_scenario
    "$bin/dobcsim-run" "$file" --out "$out/$mode-$i" --domain $((190 + i)) --no-plots -q "${extra[@]}" 2>/dev/null
  done
  cmp -s "$out/plain-$i/recording.csv" "$out/secure-$i/recording.csv" || { echo "pair $i: secure recording differs"; exit 1; }
done
python3 - "$out" "$pairs" "$level" <<'PY'
import json, statistics, sys
out, pairs, level = sys.argv[1], int(sys.argv[2]), sys.argv[3]
rate = lambda m, i: json.load(open(f"{out}/{m}-{i}/run.json"))["steps_per_second"]
rows = [(rate("plain", i), rate("secure", i)) for i in range(1, pairs + 1)]
for i, (p, s) in enumerate(rows, 1):
    print(f"pair {i}: plain {p:8,.0f} steps/s   secure {s:8,.0f} steps/s   secure/plain {s / p:.2f}")
print(f"protection {level}: median secure/plain {statistics.median(s / p for p, s in rows):.2f}   recordings identical: yes")
PY
