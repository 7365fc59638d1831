#!/bin/bash
# Entrypoint of the dobcsim runtime image: starts one component by name, with its arguments.
#   plant|disturbance|observer|controller|run|reference|plot [ARGS...]   (each takes --help)
#   discovery-server [ARGS...]                                           fast-discovery-server (Fast DDS)
#   help                                                                 this text
# Example: podman run --rm --network NET localhost/dobcsim:runtime controller \
#            --scenario /opt/dobcsim/share/dobcsim/scenarios/a4d/dobc.yaml --name dobc --domain 7 --run-id compose --dds-profile dobcsim.network
#
# DOBCSIM_HOLD_ON_EXIT=1 (set by docker/compose.yml for the four components): when the component ends, for any
# reason, the container does not end with it but waits until it is stopped. The runner notices the component is
# gone (its status says why, or its heartbeat stops) and gives the verdict; with `--abort-on-container-exit` the
# runner's exit is then the one that ends the compose run, and its exit code is the compose result.
set -u
bin=/opt/dobcsim/bin

usage() {
  sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'
  echo "Installed: $(cd "$bin" 2>/dev/null && ls dobcsim-* 2>/dev/null | sed 's/^dobcsim-//' | tr '\n' ' ')"
  echo "Data: /opt/dobcsim/share/dobcsim (config/dds/dobcsim_qos.xml, scenarios/a4d/*.yaml)"
}

case ${1:-help} in
  help | -h | --help) usage; exit 0 ;;
  discovery-server) shift; exec fast-discovery-server "$@" ;;
esac
# Any installed dobcsim-NAME answers to NAME (plant ... plot above, and whatever is added later).
if [[ $1 =~ ^[a-z][a-z0-9-]*$ && -x $bin/dobcsim-$1 ]]; then
  exe=$bin/dobcsim-$1
  shift
else
  echo "dobcsim-entrypoint: unknown component '$1'" >&2
  usage >&2
  exit 64
fi

if [[ ${DOBCSIM_HOLD_ON_EXIT:-0} != 1 ]]; then
  exec "$exe" "$@"
fi

# Hold mode: the component runs as a child; SIGTERM/SIGINT are passed on to it while it runs and end the
# container once it has ended. Its pid is in /run/dobcsim-component.pid (for `exec ... kill`, e.g. in tests).
name=$(basename "$exe")
child=""
rc=""
sleeper=""
stopping=0
on_stop() {
  stopping=1
  if [[ -n $child ]] && kill -0 "$child" 2>/dev/null; then
    kill -TERM "$child" 2>/dev/null
  elif [[ -n $rc ]]; then
    [[ -n $sleeper ]] && kill "$sleeper" 2>/dev/null
    exit "$rc"
  fi
}
trap on_stop TERM INT

"$exe" "$@" &
child=$!
echo "$child" >/run/dobcsim-component.pid
while :; do
  wait "$child"
  rc=$?
  kill -0 "$child" 2>/dev/null || break   # else wait was interrupted by a signal: the child still runs
done
wait "$child" 2>/dev/null
rc=$?   # the child's own status, also when a trapped signal interrupted the first wait
rm -f /run/dobcsim-component.pid
((stopping)) && exit "$rc"
if ((rc == 0)); then
  echo "dobcsim-entrypoint: $name is done; the container waits to be stopped (DOBCSIM_HOLD_ON_EXIT=1)" >&2
else
  echo "dobcsim-entrypoint: $name exited with code $rc; the container waits to be stopped (DOBCSIM_HOLD_ON_EXIT=1)" >&2
fi
while :; do
  sleep 3600 &
  sleeper=$!
  wait "$sleeper" 2>/dev/null
done
