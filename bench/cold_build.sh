#!/usr/bin/env bash
# The main job from a clone with a cold compiler cache, at two revisions, measured in one run (issue 26, goal 5;
# docs/benchmarks.md, "The main job, cold"): each revision is cloned afresh into a temporary folder and its own
# `scripts/a4d.sh` is run with CCACHE_DISABLE=1, as on a fresh machine after apt (the packages must be installed:
# this measures the build and the run, not apt). Prints, per revision, the wall time of a4d.sh, its build span
# (first to last edge of build/.ninja_log), the sum of the compile and link edges (ninja's log, in seconds of wall
# time per edge: about the CPU on an otherwise idle machine), the CPU of the whole script, and the ratio after/before.
# The two revisions' recording.csv and metrics.json must be the same bytes (checked; the script fails otherwise).
# Usage: bench/cold_build.sh [BEFORE_REV] [AFTER_REV]   (default: 85d70dc, the commit before the compile-time
#        changes, and HEAD). DOBCSIM_DOMAIN: the DDS domain of the runs (default 231).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
before=${1:-85d70dc}
after=${2:-HEAD}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
measure() {  # label rev: prints "wall span edges cpu"
  local label=$1 rev=$2 dir="$work/$1"
  git clone -q "$root" "$dir"
  git -C "$dir" checkout -q "$(git -C "$root" rev-parse "$rev")"
  CCACHE_DISABLE=1 DOBCSIM_OUT="$dir/out" DOBCSIM_DOMAIN=${DOBCSIM_DOMAIN:-231} \
    /usr/bin/time -f "%e %U %S" -o "$work/$label.time" "$dir/scripts/a4d.sh" -q >"$work/$label.log" 2>&1 ||
    { tail -30 "$work/$label.log" >&2; exit 1; }
  python3 - "$dir/build/.ninja_log" "$work/$label.time" <<'PY'
import sys
edges = [l.split("\t") for l in open(sys.argv[1]) if not l.startswith("#")]
start = min(int(e[0]) for e in edges)
end = max(int(e[1]) for e in edges)
total = sum(int(e[1]) - int(e[0]) for e in edges)
wall, user, sys_ = map(float, open(sys.argv[2]).read().split())
print(f"{wall:.1f} {(end - start) / 1000:.1f} {total / 1000:.1f} {user + sys_:.1f}")
PY
}
b=$(measure before "$before")
a=$(measure after "$after")
for f in a4d-robust/recording.csv a4d-robust/metrics.json a4d-dobc/recording.csv a4d-dobc/metrics.json; do
  cmp -s "$work/before/out/$f" "$work/after/out/$f" || { echo "cold_build: $f differs between $before and $after" >&2; exit 1; }
done
python3 - "$before" "$after" "$b" "$a" <<'PY'
import sys
before, after = sys.argv[1], sys.argv[2]
b = list(map(float, sys.argv[3].split()))
a = list(map(float, sys.argv[4].split()))
names = ["a4d.sh wall [s]", "build span [s]", "ninja edges [s]", "script CPU [s]"]
print(f"{'':18} {before:>12} {after:>12}  after/before")
for n, x, y in zip(names, b, a):
    print(f"{n:18} {x:12.1f} {y:12.1f}  {y / x:.2f}")
print("recording.csv and metrics.json: the same bytes")
PY
