#!/usr/bin/env bash
# The paper's Section 5 comparison in containers: two compose runs of docker/compose.yml (robust, then DOBC; one
# container per component, Fast DDS over UDP on a bridge network), then the comparison plot, in a container too.
# Output in OUT (default out/a4d-compose): a4d-robust/, a4d-dobc/ (recording.csv, metrics.json, run.json,
# states.png, ...), comparison_states.png and comparison.md — the layout of scripts/a4d.sh's out/a4d.
#
# Usage: docker/a4d-compose.sh [--podman] [--build] [--out DIR] [--domain N]
#   --podman   use podman: configure it (docker/podman-lib.sh), start `podman system service` on a private unix
#              socket for docker-compose v1 and stop it at the end
#   --build    build the runtime image first (with --podman also the local debian:bookworm base image if missing)
#   --out DIR  output folder (OUT); --domain N  DDS domain id (DOBCSIM_DOMAIN, default 0)
# Environment: COMPOSE (default: `docker compose` if it works, else docker-compose), COMPOSE_PROJECT_NAME
# (default dobcsim-a4d), DOBCSIM_IMAGE, DOBCSIM_NETWORK, START_TIMEOUT, RUNNER_ARGS (see docker/compose.yml).
# Exit code: the first failing runner's (1 a component failed, 2 bad input, ...), else the plot's.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)

use_podman=0
build=0
OUT=${OUT:-$root/out/a4d-compose}
DOBCSIM_DOMAIN=${DOBCSIM_DOMAIN:-0}
while (($#)); do
  case $1 in
    --podman) use_podman=1 ;;
    --build) build=1 ;;
    --out) OUT=$2; shift ;;
    --domain) DOBCSIM_DOMAIN=$2; shift ;;
    -h | --help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "a4d-compose: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
export OUT DOBCSIM_DOMAIN
image=${DOBCSIM_IMAGE:-localhost/dobcsim:runtime}
project=${COMPOSE_PROJECT_NAME:-dobcsim-a4d}

stamp() { date +%s.%N; }
took() { awk -v a="$1" -v b="$(stamp)" 'BEGIN { printf "%.1f", b - a }'; }

if ((use_podman)); then
  # shellcheck source=podman-lib.sh
  source "$here/podman-lib.sh"
  dobcsim_podman_configure
  if ((build)); then
    dobcsim_podman_base_image
    t=$(stamp)
    podman build --pull=never --force-rm -q -f "$root/docker/Dockerfile" --target runtime -t "$image" "$root" >/dev/null
    echo "a4d-compose: built $image in $(took "$t") s"
  fi
  dobcsim_podman_service_start "${DOBCSIM_PODMAN_SOCKET_PATH:-/run/dobcsim-podman-$$.sock}"
  trap dobcsim_podman_service_stop EXIT
elif ((build)); then
  t=$(stamp)
  docker build -q -f "$root/docker/Dockerfile" --target runtime -t "$image" "$root" >/dev/null
  echo "a4d-compose: built $image in $(took "$t") s"
fi

if [[ -z ${COMPOSE:-} ]]; then
  if docker compose version >/dev/null 2>&1; then COMPOSE="docker compose"; else COMPOSE=docker-compose; fi
fi
compose() { $COMPOSE -f "$here/compose.yml" -p "$project" "$@"; }

rc=0
for sc in robust dobc; do
  t=$(stamp)
  echo "a4d-compose: $sc: compose up (domain $DOBCSIM_DOMAIN, output $OUT/a4d-$sc)"
  set +e
  SCENARIO=$sc CONTROLLER=$sc compose up --no-color --abort-on-container-exit --exit-code-from runner
  r=$?
  set -e
  SCENARIO=$sc CONTROLLER=$sc compose down --remove-orphans --timeout 5 >/dev/null 2>&1 || true
  echo "a4d-compose: $sc: runner exit code $r, $(took "$t") s"
  if ((r != 0)); then
    rc=$r
    break
  fi
done
if ((rc == 0)); then
  t=$(stamp)
  set +e
  compose run --rm -T --no-deps runner plot compare --out /out /out/a4d-robust /out/a4d-dobc
  rc=$?
  set -e
  compose down --remove-orphans --timeout 5 >/dev/null 2>&1 || true
  echo "a4d-compose: comparison: exit code $rc, $(took "$t") s"
fi
((rc == 0)) && echo "a4d-compose: plots and metrics in $OUT (comparison_states.png, comparison.md, a4d-*/)"
exit $rc
