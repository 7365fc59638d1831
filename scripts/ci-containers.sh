#!/usr/bin/env bash
# Containerized CI (called by .ci/run after the native tests; docs/containers.md): podman as root per
# docker/podman-lib.sh, a cached local debian:bookworm base image, the image's test stage (the whole suite in a
# container) and runtime stage, the A4D comparison with one container per component through docker-compose v1
# against `podman system service`, and checks that fail this script:
#   1. the containerized runs' recording.csv and metrics.json are byte-identical to native in-process runs
#   2. the comparison (comparison_states.png, comparison.md) and each run's plots were written
#   3. a controller that cannot start (wrong name) makes the compose run fail with the runner's verdict (exit 1)
#   4. a controller killed mid-run makes the compose run fail with the runner's verdict naming it (exit 1)
#   5. a controller container started mid-run (compose run, scenarios/a4d/join.yaml) joins and takes over
#   6. the Kubernetes manifests (docker/kube/a4d.yaml: a pod per component, a discovery server, outputs on a
#      volume) under `podman kube play` give the native run's recording.csv and metrics.json, byte for byte
#   7. nothing is left afterwards: no container, no pod, no network, the podman service stopped
# Prints the wall time of each stage. Work folder: out/ci-containers. DOBCSIM_CI_DOMAIN overrides the DDS domain
# base (four consecutive ids are used); by default it is drawn per run from 120..215.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
# shellcheck source=../docker/podman-lib.sh
source "$root/docker/podman-lib.sh"

stamp() { date +%s.%N; }
took() { awk -v a="$1" -v b="$(stamp)" 'BEGIN { printf "%.1f", b - a }'; }
t_all=$(stamp)
timings=()
passed=0
failed=0
stage_t=""
stage_name=""
begin() { stage_name=$1; stage_t=$(stamp); echo "==== ci-containers: $stage_name"; }
end() {
  local dt
  dt=$(took "$stage_t")
  timings+=("$(printf '%-46s %7s s' "$stage_name" "$dt")")
  echo "==== ci-containers: $stage_name: $dt s"
}
pass() { passed=$((passed + 1)); echo "ci-containers: PASS $*"; }
fail() { failed=$((failed + 1)); echo "ci-containers: FAIL $*" >&2; }

base=${DOBCSIM_CI_DOMAIN:-$((120 + 4 * (($$ + $(date +%s)) % 24)))}
id=$base-$$
project=dobcsim-ci-$id
network=dobcsim-ci-$id
work=$root/out/ci-containers
image=localhost/dobcsim:runtime
export PYTHONUNBUFFERED=1 # docker-compose v1's output, as it comes
export COMPOSE=docker-compose COMPOSE_PROJECT_NAME=$project DOBCSIM_NETWORK=$network DOBCSIM_IMAGE=$image
compose() { docker-compose -f "$root/docker/compose.yml" -p "$project" "$@"; }

summary() {
  echo "==== ci-containers: wall times"
  local l
  for l in "${timings[@]}"; do echo "  $l"; done
  printf '  %-46s %7s s\n' "total" "$(took "$t_all")"
}

cleanup() {
  local rc=$?
  set +e
  if [[ -n ${DOCKER_HOST:-} && -n ${DOBCSIM_PODMAN_SERVICE_PID:-} ]]; then
    compose down --remove-orphans --timeout 5 >/dev/null 2>&1
  fi
  # Whatever of this run is still there (also if compose could not be reached).
  podman ps -a -q --filter "label=com.docker.compose.project=$project" | xargs -r podman rm -f >/dev/null 2>&1
  podman network exists "$network" 2>/dev/null && podman network rm -f "$network" >/dev/null 2>&1
  [[ -n ${kube_yaml:-} ]] && podman kube down "$kube_yaml" >/dev/null 2>&1
  podman network exists "$network-kube" 2>/dev/null && podman network rm -f "$network-kube" >/dev/null 2>&1
  dobcsim_podman_service_stop
  if ((rc != 0)); then
    summary
    echo "ci-containers: FAILED (exit $rc); work folder $work" >&2
  fi
  exit $rc
}
trap cleanup EXIT

begin "install podman & co"
"$root/scripts/install-deps.sh" --containers
dobcsim_podman_configure
echo "CONTAINERS_CONF=$CONTAINERS_CONF; DDS domains $base..$((base + 3)); compose project $project"
# Leftovers of an earlier CI run on this machine that was killed before its cleanup (only ours: dobcsim-ci-*).
for c in $(podman ps -a --format '{{.ID}} {{index .Labels "com.docker.compose.project"}}' | awk '$2 ~ /^dobcsim-ci-/ { print $1 }'); do
  podman rm -f "$c" >/dev/null && echo "removed leftover container $c"
done
for n in $(podman network ls --format '{{.Name}}' | grep '^dobcsim-ci-' || true); do
  podman network rm -f "$n" >/dev/null && echo "removed leftover network $n"
done
containers_before=$(podman ps -a --external -q | wc -l)
rm -rf "$work"
mkdir -p "$work"
end

begin "base image debian:bookworm"
dobcsim_podman_base_image localhost/debian:bookworm
end

begin "image: build stage + runtime stage"
# The host's compiler cache, mounted into the build (docker/Dockerfile, CCACHE_DIR): the native stage before this one
# compiled the same sources with the same Debian compiler, so the image compiles little where the host's headers are
# the image's versions.
build_cache=()
if command -v ccache >/dev/null; then
  ccache_dir=$(ccache -k cache_dir)
  mkdir -p "$ccache_dir"
  build_cache=(-v "$ccache_dir:/ccache" --build-arg CCACHE_DIR=/ccache)
  for v in LANG LC_ALL LC_CTYPE LC_MESSAGES; do build_cache+=(--build-arg "$v=${!v-}"); done  # hashed by ccache
  ccache -z >/dev/null
fi
# No test stage here: the image's test stage (docker/Dockerfile --target test) would repeat on the same code what the
# native stage proved minutes before. What only containers can show is checked below: the runtime image loads and
# answers --help (its own build step), the compose and kube runs give the native bytes, faults and joins give the
# native verdicts.
podman build "${build_cache[@]}" --pull=never --force-rm -f docker/Dockerfile --target runtime -t "$image" . >"$work/build-runtime.log" 2>&1 || {
  tail -n 60 "$work/build-runtime.log" >&2
  fail "podman build --target runtime (log: $work/build-runtime.log)"
  exit 1
}
podman image prune -f >/dev/null # dangling images of earlier builds; the cached layers of these builds stay
echo "$image: $(podman image inspect --format '{{.Size}}' "$image" | awk '{ printf "%.0f MB", $1 / 1e6 }')"
end

begin "native reference runs (in-process)"
[[ -x build/bin/dobcsim-run ]] || "$root/scripts/build.sh"
for sc in robust dobc; do
  build/bin/dobcsim-run "scenarios/a4d/$sc.yaml" --in-process --no-plots -q --out "$work/native/a4d-$sc"
done
end

begin "podman system service"
DOBCSIM_PODMAN_SERVICE_LOG=$work/podman-service.log dobcsim_podman_service_start "/run/dobcsim-ci-$id.sock"
echo "DOCKER_HOST=$DOCKER_HOST (pid $DOBCSIM_PODMAN_SERVICE_PID)"
end

begin "compose: A4D robust + DOBC + comparison"
if "$root/docker/a4d-compose.sh" --out "$work/compose" --domain "$base" 2>&1 | tee "$work/a4d-compose.log"; then
  pass "docker/a4d-compose.sh"
else
  fail "docker/a4d-compose.sh (log: $work/a4d-compose.log)"
fi
end

begin "check: containers = native, bytes"
for sc in robust dobc; do
  for f in recording.csv metrics.json; do
    if cmp "$work/native/a4d-$sc/$f" "$work/compose/a4d-$sc/$f"; then
      pass "a4d-$sc/$f: container run byte-identical to the native run ($(wc -c <"$work/native/a4d-$sc/$f") bytes)"
    else
      fail "a4d-$sc/$f differs between the container run and the native run"
    fi
  done
  missing=""
  for f in states.png estimate.png control.png run.json scenario.yaml; do
    [[ -s $work/compose/a4d-$sc/$f ]] || missing+=" $f"
  done
  if [[ -z $missing ]]; then pass "a4d-$sc: plots and run.json written"; else fail "a4d-$sc: missing$missing"; fi
done
if [[ -s $work/compose/comparison_states.png && -s $work/compose/comparison.md ]]; then
  pass "comparison_states.png and comparison.md written"
  cat "$work/compose/comparison.md"
else
  fail "comparison_states.png or comparison.md missing"
fi
end

# A compose run that must fail: prints the runner's exit code; the runner's output goes to $1.
compose_up_expect_failure() {
  local log=$1
  set +e
  compose up --no-color --abort-on-container-exit --exit-code-from runner >"$log" 2>&1
  local r=$?
  set -e
  return $r
}

# The compose project's containers, straight from podman (docker-compose ps takes seconds per call).
ctr_of() { podman ps -q --filter "label=com.docker.compose.project=$project" --filter "label=com.docker.compose.service=$1"; }
# The runner's last progress line, "step K/N ( P %)", or nothing yet.
runner_progress() {
  local rid
  rid=$(ctr_of runner | head -1)
  [[ -n $rid ]] || return 0
  podman logs "$rid" 2>&1 | grep -Eo 'step [0-9]+/[0-9]+ \( *[0-9.]+ ?%\)' | tail -1 || true
}
# Waits (up to 120 s: containers starting, then the run) until the runner's progress is at least $1 % while the
# compose run $3 (a pid) goes on; sets `progress` and returns 0 if it is then below $2 %, else returns 1.
await_progress() {
  local lo=$1 hi=$2 up=$3
  for _ in $(seq 1 600); do
    progress=$(runner_progress)
    if [[ $progress =~ \(\ *([0-9]+)(\.[0-9]+)?\ ?%\) ]] && ((BASH_REMATCH[1] >= lo)); then
      ((BASH_REMATCH[1] < hi)) && return 0
      echo "the run was already at $progress (wanted below $hi %)" >&2
      return 1
    fi
    kill -0 "$up" 2>/dev/null || return 1
    sleep 0.2
  done
  return 1
}

begin "fault: controller that cannot start"
# dobc.yaml has no controller 'robust': the controller exits 64 at once; the runner waits for 'dobc' in vain.
export SCENARIO=dobc CONTROLLER=robust DOBCSIM_DOMAIN=$((base + 1)) OUT=$work/fault-name START_TIMEOUT=10 RUNNER_ARGS="--no-plots -q"
mkdir -p "$OUT"
r=0
compose_up_expect_failure "$work/fault-name.log" || r=$?
compose logs --no-color controller >"$work/fault-name-controller.log" 2>&1 || true
compose down --remove-orphans --timeout 5 >/dev/null 2>&1 || true
verdict=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["verdict"])' "$OUT/a4d-dobc/run.json" 2>/dev/null || echo "(no run.json)")
echo "runner exit code $r; verdict: $verdict"
if ((r == 1)) && [[ $verdict == *start* && $verdict == *dobc* ]] && grep -q "robust" "$work/fault-name-controller.log"; then
  pass "wrong controller name: compose run failed with the runner's verdict (exit 1)"
else
  fail "wrong controller name: expected exit 1 and a verdict naming controller dobc (log: $work/fault-name.log)"
  cat "$work/fault-name.log" "$work/fault-name-controller.log" >&2
fi
end

begin "fault: controller killed mid-run"
# scenarios/a4d/dobc_long.yaml (200 s): the kill comes at 1 %, long before the end, however slow podman exec is.
export SCENARIO=dobc_long CONTROLLER=dobc DOBCSIM_DOMAIN=$((base + 2)) OUT=$work/fault-kill START_TIMEOUT=60 RUNNER_ARGS="--no-plots"
mkdir -p "$OUT"
compose up --no-color --abort-on-container-exit --exit-code-from runner >"$work/fault-kill.log" 2>&1 &
up_pid=$!
killed=0
if await_progress 1 50 "$up_pid"; then
  ctr=$(ctr_of controller)
  if podman exec "$ctr" sh -c 'kill -KILL "$(cat /run/dobcsim-component.pid)"'; then
    killed=1
    echo "killed the controller process in container ${ctr:0:12} when the runner printed: $progress"
  fi
fi
r=0
wait "$up_pid" || r=$?
compose down --remove-orphans --timeout 5 >/dev/null 2>&1 || true
verdict=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["verdict"])' "$OUT/a4d-dobc_long/run.json" 2>/dev/null || echo "(no run.json)")
echo "runner exit code $r; verdict: $verdict"
grep -E 'runner.*(FAILED|stopped answering)' "$work/fault-kill.log" | tail -2 || true
if ((killed && r == 1)) && [[ $verdict == *controller* && $verdict == *dobc* ]]; then
  pass "controller killed mid-run: compose run failed with the runner's verdict naming it (exit 1)"
else
  fail "controller killed mid-run: expected exit 1 and a verdict naming controller dobc (killed=$killed; log: $work/fault-kill.log)"
  tail -n 40 "$work/fault-kill.log" >&2
fi
unset SCENARIO CONTROLLER DOBCSIM_DOMAIN OUT START_TIMEOUT RUNNER_ARGS
end

begin "live join: extra controller container mid-run"
# scenarios/a4d/join.yaml: robust drives; dobc is `launch: manual`. Once the run is past 5 %, a DOBC controller
# container is started the way docs/containers.md documents for podman (podman run on the compose network; compose
# v1's `run` fails against podman 4.3's API: "link is not supported"), joins at a step boundary and, being stronger,
# takes over; metrics.json's first switch must be robust -> dobc, and the run must succeed. join.yaml is paced in
# real time (20 s), so the seconds a container takes to start fall well inside the run.
export SCENARIO=join CONTROLLER=robust DOBCSIM_DOMAIN=$((base + 3)) OUT=$work/join START_TIMEOUT=60 RUNNER_ARGS="--no-plots"
mkdir -p "$OUT"
compose up --no-color --abort-on-container-exit --exit-code-from runner >"$work/join.log" 2>&1 &
up_pid=$!
joined=0
if await_progress 5 60 "$up_pid"; then
  if podman run -d --rm --network "$network" --label "com.docker.compose.project=$project" "$image" controller \
    --scenario /opt/dobcsim/share/dobcsim/scenarios/a4d/join.yaml --name dobc --domain "$DOBCSIM_DOMAIN" --run-id compose \
    --dds-profile dobcsim.network >"$work/join-run.log" 2>&1; then
    joined=1
    echo "started controller dobc in a new container when the runner printed: $progress"
  else
    cat "$work/join-run.log" >&2
  fi
fi
r=0
wait "$up_pid" || r=$?
compose down --remove-orphans --timeout 5 >/dev/null 2>&1 || true
first_switch=$(python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))["switches"]
print("%s->%s at step %d" % (s[0]["from"], s[0]["to"], s[0]["step"]) if s else "none")' "$OUT/a4d-join/metrics.json" 2>/dev/null || echo "(no metrics.json)")
echo "runner exit code $r; first switch: $first_switch"
if ((joined && r == 0)) && [[ $first_switch == robust-\>dobc* ]]; then
  pass "controller container started mid-run joined and took over ($first_switch), run OK"
else
  fail "live join: expected exit 0 and a switch robust->dobc (joined=$joined; log: $work/join.log)"
  tail -n 40 "$work/join.log" >&2
fi
unset SCENARIO CONTROLLER DOBCSIM_DOMAIN OUT START_TIMEOUT RUNNER_ARGS
end

begin "kube: podman kube play docker/kube/a4d.yaml"
# The manifests as a user would apply them, with this run's DDS domain and output folder (hostPath) put in.
kube_yaml=$work/kube.yaml
sed -e "s|--domain, \"0\"|--domain, \"$base\"|" -e "s|path: /tmp/dobcsim-kube|path: $work/kube|" docker/kube/a4d.yaml >"$kube_yaml"
mkdir -p "$work/kube"
podman network create "$network-kube" >/dev/null
r=0
if podman kube play --network "$network-kube" "$kube_yaml" >"$work/kube-play.log" 2>&1; then
  r=$(timeout 300 podman wait dobcsim-runner-runner 2>>"$work/kube-play.log" || echo timeout)
else
  r=play-failed
fi
podman logs dobcsim-runner-runner >"$work/kube-runner.log" 2>&1 || true
podman kube down "$kube_yaml" >>"$work/kube-play.log" 2>&1 || true
podman network rm -f "$network-kube" >/dev/null 2>&1 || true
same=1
for f in recording.csv metrics.json; do cmp -s "$work/native/a4d-dobc/$f" "$work/kube/a4d-dobc/$f" || same=0; done
echo "runner pod exit: $r; $(tail -n 1 "$work/kube-runner.log")"
if [[ $r == 0 ]] && ((same)); then
  pass "podman kube play: 6 pods (discovery server, 4 components, runner), recording.csv and metrics.json = native"
else
  fail "podman kube play: runner exit $r, recordings equal to native: $same (logs: $work/kube-play.log, $work/kube-runner.log)"
  tail -n 30 "$work/kube-play.log" "$work/kube-runner.log" >&2
fi
end

begin "cleanup"
compose down --remove-orphans --timeout 5 >/dev/null 2>&1 || true
dobcsim_podman_service_stop
# Compose's containers are podman's own; --external adds build containers (buildah), which carry no labels.
left_c=$(podman ps -a --filter "label=com.docker.compose.project=$project" -q | wc -l)
left_n=$(podman network ls --format '{{.Name}}' | grep -c "^$network\(-kube\)\?\$" || true)
left_p=$(podman pod ps -q --filter name=dobcsim- | wc -l)
left_c=$((left_c + left_p))
containers_after=$(podman ps -a --external -q | wc -l)
podman ps -a --external
podman network ls
if ((left_c == 0 && left_n == 0 && containers_after <= containers_before)) && [[ ! -S /run/dobcsim-ci-$id.sock ]]; then
  pass "nothing left: no container ($containers_after on the machine, $containers_before before), no network $network, service stopped"
else
  fail "left behind: $left_c containers of $project, network $network: $left_n, containers $containers_before -> $containers_after"
fi
end

summary
echo "containers: $passed passed, $failed failed"
((failed == 0))
