#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, from Debian's packages (slurm-wlm, munge), for trying and testing
# `dobcsim-sweep --executor slurm` (docs/sweeps.md). Needs root. Nothing is written outside DIR except munge's own
# run folder (/run/munge), and munged is started only if none runs.
#
#   scripts/slurm-cluster.sh start DIR   writes DIR/slurm.conf, starts munged, slurmctld and slurmd, waits until the
#                                        node is idle; prints `export SLURM_CONF=DIR/slurm.conf`
#   scripts/slurm-cluster.sh stop DIR    stops what start started
set -euo pipefail
cmd=${1:?usage: slurm-cluster.sh start|stop DIR}
dir=$(mkdir -p "${2:?usage: slurm-cluster.sh start|stop DIR}" && cd "$2" && pwd)
conf=$dir/slurm.conf
host=$(hostname -s)

stop_pidfile() {
  local f=$1
  [[ -f $f ]] || return 0
  local pid
  pid=$(cat "$f")
  kill "$pid" 2>/dev/null || true
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null || true
  rm -f "$f"
}

case $cmd in
start)
  [[ $(id -u) -eq 0 ]] || { echo "slurm-cluster: needs root (slurmd runs jobs as their user)" >&2; exit 1; }
  for exe in munged slurmctld slurmd sbatch sinfo; do
    command -v "$exe" >/dev/null || { echo "slurm-cluster: $exe is missing: apt-get install slurm-wlm munge" >&2; exit 1; }
  done
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"
  if ! pgrep -x munged >/dev/null; then
    mkdir -p /run/munge /var/log/munge /var/lib/munge
    [[ -f /etc/munge/munge.key ]] || { dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none; chmod 400 /etc/munge/munge.key; }
    chown -R munge:munge /run/munge /var/log/munge /var/lib/munge /etc/munge
    runuser -u munge -- munged
    echo started > "$dir/munged.ours"
  fi
  cat > "$conf" <<CONF
ClusterName=dobcsim
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$(( 6817 + ${DOBCSIM_SLURM_PORT_OFFSET:-0} ))
SlurmdPort=$(( 6818 + ${DOBCSIM_SLURM_PORT_OFFSET:-0} ))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerParameters=sched_interval=1
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$conf
  slurmctld -f "$conf"
  slurmd -f "$conf"
  for _ in $(seq 100); do
    if sinfo -h -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
      echo "export SLURM_CONF=$conf"
      exit 0
    fi
    sleep 0.2
  done
  echo "slurm-cluster: the node did not become idle within 20 s; logs in $dir/log" >&2
  sinfo >&2 || true
  exit 1
  ;;
stop)
  stop_pidfile "$dir/slurmd.pid"
  stop_pidfile "$dir/slurmctld.pid"
  if [[ -f $dir/munged.ours ]]; then
    stop_pidfile /run/munge/munged.pid
    rm -f "$dir/munged.ours"
  fi
  ;;
*)
  echo "usage: slurm-cluster.sh start|stop DIR" >&2
  exit 2
  ;;
esac
