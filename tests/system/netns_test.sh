#!/usr/bin/env bash
# The four components of an A4D run in four network namespaces ("hosts"), joined by veth pairs to a bridge in a
# fifth namespace where the runner and a Fast DDS discovery server run (no multicast, no loopback in common):
#   1. plain, lockstep                     → recording.csv and metrics.json = the loopback run's, byte for byte
#   2. DDS Security, lockstep, discovery by unicast to the peers (Fast DDS 2.9.1 has no secure discovery server)
#                                          → the same bytes
#   3. tc netem 2 ms ± 1 ms on every namespace's link, lockstep → the same bytes (only wall time grows)
# Usage: netns_test.sh BIN_DIR SOURCE_DIR WORK_DIR. Needs root (ip netns); exits 77 (skipped) with the reason if not.
set -euo pipefail
bin=$1 src=$2 work=$3
skip() { echo "netns: skipped: $*"; exit 77; }
[[ $(id -u) -eq 0 ]] || skip "making network namespaces needs root"
command -v ip >/dev/null || skip "no ip (iproute2)"
command -v tc >/dev/null || skip "no tc (iproute2)"
rm -rf "$work"
mkdir -p "$work"
tag=dn$(( $$ % 100000 ))
hub=${tag}h
probe=${tag}p
# Everything the test needs, tried once: a namespace, a veth pair into it, a bridge (a container build step has
# none of this).
if ! { ip netns add "$probe" && ip link add "v$probe" type veth peer name "q$probe" && ip link set "q$probe" netns "$probe" &&
  ip -n "$probe" link add br0 type bridge; } 2>/dev/null; then
  ip link del "v$probe" 2>/dev/null || true
  ip netns del "$probe" 2>/dev/null || true
  skip "cannot make network namespaces, veth pairs and bridges here (not privileged enough)"
fi
ip link del "v$probe" 2>/dev/null || true
ip netns del "$probe"
names=(plant disturbance dob dobc)
cleanup() {
  for ns in "$hub" "${tag}"{1..4}; do
    pids=$(ip netns pids "$ns" 2>/dev/null || true)
    [[ -n $pids ]] && kill -9 $pids 2>/dev/null || true
    ip netns del "$ns" 2>/dev/null || true
  done
}
trap cleanup EXIT

# The network: 10.231.0.1 the hub (bridge), 10.231.0.2..5 the components.
ip netns add "$hub"
ip -n "$hub" link set lo up
ip -n "$hub" link add br0 type bridge
ip -n "$hub" addr add 10.231.0.1/24 dev br0
ip -n "$hub" link set br0 up
for i in 1 2 3 4; do
  ns=${tag}$i
  ip netns add "$ns"
  ip -n "$ns" link set lo up
  ip link add "v$tag$i" type veth peer name "p$tag$i"
  ip link set "v$tag$i" netns "$ns"
  ip link set "p$tag$i" netns "$hub"
  ip -n "$hub" link set "p$tag$i" master br0 up
  ip -n "$ns" addr add "10.231.0.$((i + 1))/24" dev "v$tag$i"
  ip -n "$ns" link set "v$tag$i" up
done

scenario=$work/a4d.yaml
printf 'include: %s/scenarios/a4d/dobc.yaml\ntime: {duration: 2}\nmetrics: {window_start: 1, estimate_window: 0.5}\n' "$src" > "$scenario"
"$bin/dobcsim-run" "$scenario" --out "$work/loopback" --domain 160 --no-plots -q

# dobcsim-run in the hub, each component started in its own namespace (--wrap); discovery: $2.
peers=10.231.0.1,10.231.0.2,10.231.0.3,10.231.0.4,10.231.0.5
across() {
  local out=$1 discovery=$2
  shift 2
  local wraps=()
  for i in 1 2 3 4; do wraps+=(--wrap "${names[$((i - 1))]}=ip netns exec ${tag}$i"); done
  local start=$SECONDS
  ip netns exec "$hub" "$bin/dobcsim-run" "$scenario" --out "$work/$out" --domain 161 --no-plots -q \
    --dds-profile dobcsim.network $discovery "${wraps[@]}" "$@" ||
    { echo "netns: $out failed"; tail -n 20 "$work/$out"/logs/*.log; exit 1; }
  for f in recording.csv metrics.json; do
    cmp "$work/loopback/$f" "$work/$out/$f" || { echo "netns: $out: $f differs from the loopback run"; exit 1; }
  done
  python3 - "$work/$out/run.json" "$out" $((SECONDS - start)) <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(f"netns: {sys.argv[2]:<8} {j['steps_per_second']:8.0f} steps/s, round trip p50 {j['plant_loop']['latency_ms']['p50']:.3f} ms, "
      f"{sys.argv[3]} s wall: recording = loopback, byte for byte")
PY
}
server="--start-discovery-server 10.231.0.1:11811"
across plain "$server"
across secure "--peers $peers" --secure
if ! ip netns exec "$hub" tc qdisc add dev lo root netem delay 1ms 2>/dev/null; then
  echo "netns: 4 components in 4 namespaces (discovery server, or peers when secure): plain and secure give the loopback bytes"
  echo "netns: the netem case is NOT run: this kernel ($(uname -r)) has no netem qdisc (sch_netem)"
  exit 0
fi
ip netns exec "$hub" tc qdisc del dev lo root
for i in 1 2 3 4; do ip netns exec "${tag}$i" tc qdisc add dev "v$tag$i" root netem delay 2ms 1ms; done
across netem "$server"
across netem-sec "--peers $peers" --secure
echo "netns: 4 components in 4 namespaces (discovery server, or peers when secure): plain, secure and netem 2±1 ms give the loopback bytes"
