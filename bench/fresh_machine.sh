#!/usr/bin/env bash
# A fresh machine to the first plot (issue 26, goal 5; docs/benchmarks.md, "The main job, cold"): the README's
# first quick-start command, ./scripts/a4d.sh, run from a fresh clone of REV in a fresh Debian 12 — a container of
# localhost/debian:bookworm, the debootstrap minbase image docker/podman-lib.sh builds from this host's mirror, with
# nothing else installed. a4d.sh's own apt step (scripts/install-deps.sh --run) is run first on its own, so that its
# time is printed apart; a4d.sh then finds every package and builds and runs (no compiler cache: ccache is new
# there). Prints apt, a4d.sh, and the time from the start to the first plot written (the oldest out/a4d/**/*.png).
# The network is the host's (apt); the runs use DDS domain DOBCSIM_DOMAIN (default 232) over it.
# Needs root and podman (scripts/install-deps.sh --containers). Usage: bench/fresh_machine.sh [REV]  (default HEAD)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
rev=$(git -C "$root" rev-parse "${1:-HEAD}")
command -v podman >/dev/null || { echo "fresh_machine: podman is missing (scripts/install-deps.sh --containers)" >&2; exit 2; }
# shellcheck source=../docker/podman-lib.sh
source "$root/docker/podman-lib.sh"
dobcsim_podman_configure
dobcsim_podman_base_image >/dev/null
work=$(mktemp -d /var/tmp/dobcsim-fresh.XXXXXX)
name=dobcsim-fresh-$$
cleanup() { podman rm -f "$name" >/dev/null 2>&1 || true; rm -rf "$work"; }
trap cleanup EXIT
git clone -q "$root" "$work/src"
git -C "$work/src" checkout -q "$rev"
podman run --rm --name "$name" --network host -e DOBCSIM_DOMAIN="${DOBCSIM_DOMAIN:-232}" -v "$work/src:/src" \
  localhost/debian:bookworm bash -c '
    set -euo pipefail
    cd /src
    t0=$(date +%s.%N)
    ./scripts/install-deps.sh --run >apt.log 2>&1 || { tail -20 apt.log >&2; exit 1; }
    t1=$(date +%s.%N)
    ./scripts/a4d.sh -q >a4d.log 2>&1 || { tail -30 a4d.log >&2; exit 1; }
    t2=$(date +%s.%N)
    first=$(find out/a4d -name "*.png" -printf "%T@\n" | sort -n | head -1)
    [[ -n $first ]] || { echo "fresh_machine: no plot was written" >&2; exit 1; }
    python3 -c "
t0, t1, t2, first = map(float, \"$t0 $t1 $t2 $first\".split())
m = lambda s: f\"{int(s // 60)} min {s % 60:04.1f} s\"
print(f\"apt (install-deps --run): {m(t1 - t0)}\")
print(f\"a4d.sh (build and runs):  {m(t2 - t1)}\")
print(f\"start to the first plot:  {m(first - t0)}\")
print(f\"start to the end:         {m(t2 - t0)}\")"
    echo "packages on the machine after apt: $(dpkg-query -W -f=. | wc -c)"
  '
echo "revision: $rev"
