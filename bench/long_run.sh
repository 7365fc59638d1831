#!/usr/bin/env bash
# Benchmark (issue 27 item 4, "Long runs"): a long A4D DOBC run (scenarios/a4d/dobc.yaml, h = 1 ms) and the
# resident memory (VmRSS) and open file descriptors of the runner and of each component it starts, sampled every
# 0.1 s: the figures at a fifth of the run (the first sample with at least STEPS/5 rows recorded) and at the end (the
# last sample before the last row was recorded: the loop still runs, every component is still in it, and the runner
# holds everything it keeps for the run), their ratio, and whether each meets
#   end ≤ 1.1 × fifth + 4 MiB   (file descriptors: end ≤ 1.1 × fifth + 4).
# A figure that was not measured fails too: the runner with no sample at a fifth, or an end sample before 3/4 of the
# run (the samples would not span the run). A process gone before a fifth of the run (none in these scenarios) is
# listed, not judged.
# Also shown, not judged: each process's peak RSS over its life (VmHWM, at the last sample it was alive; the
# runner's includes writing its files at the end). The recorded rows are read from the end of
# recording.csv.partial at each sample.
#   bench/long_run.sh [STEPS] [--in-process] [--domain N] [--bin DIR] [--keep DIR]
# STEPS defaults to 500000 (500 s of simulated time); distributed (4 processes over Fast DDS, domain 225) unless
# --in-process; --bin: the folder of dobcsim-run and the components (default build/bin); --keep DIR: the scenario, the
# run's folder (DIR/out) and its log (DIR/run.log) stay in DIR. Exit status 0 if every process meets the bound, 1 if
# one does not, 2 if the run itself failed. A TERM or INT stops the run (the runner stops its components).
# tests/CMakeLists.txt runs it at 100,000 steps as the slow-labelled test long_run.*.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
steps=500000 mode=distributed domain=225 bin=$root/build/bin keep=
while [[ $# -gt 0 ]]; do
  case $1 in
    --in-process) mode=in-process ;;
    --domain) domain=$2; shift ;;
    --bin) bin=$2; shift ;;
    --keep) keep=$2; shift ;;
    [0-9]*) steps=$1 ;;
    *) echo "usage: bench/long_run.sh [STEPS] [--in-process] [--domain N] [--bin DIR] [--keep DIR]" >&2; exit 2 ;;
  esac
  shift
done
if [[ -n $keep ]]; then
  tmp=$keep
  rm -rf "$tmp" && mkdir -p "$tmp"
else
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
fi
# The scenario's windows stay the paper's (peak and RMS over [5 s, T], d − d̂ over [T − 5 s, T]): at least 10 s.
(( steps >= 10000 )) || { echo "bench/long_run.sh: STEPS must be at least 10000" >&2; exit 2; }
cat >"$tmp/long.yaml" <<YAML
include: $root/scenarios/a4d/dobc.yaml
time: {duration: $(python3 -c "print($steps / 1000)")}
YAML
flags=(--domain "$domain")
[[ $mode == in-process ]] && flags=(--in-process)

python3 - "$bin/dobcsim-run" "$tmp/long.yaml" "$tmp/out" "$steps" "$mode" "${flags[@]}" <<'PY' &
import os, signal, subprocess, sys, time

run, scenario, out, steps, mode, flags = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5], sys.argv[6:]
signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # → the runner is stopped below
MiB = 1024 * 1024

def status(pid):
    """(VmRSS, VmHWM in bytes, open file descriptors) of a live process, None once it has gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            kb = {l.split(":")[0]: int(l.split()[1]) * 1024 for l in f if l.startswith(("VmRSS:", "VmHWM:"))}
        return kb["VmRSS"], kb["VmHWM"], len(os.listdir(f"/proc/{pid}/fd"))
    except (FileNotFoundError, ProcessLookupError, KeyError):
        return None

def children(pid):
    """The processes whose parent is pid: {pid: name}."""
    kids = {}
    for task in os.listdir(f"/proc/{pid}/task") if os.path.exists(f"/proc/{pid}/task") else []:
        try:
            with open(f"/proc/{pid}/task/{task}/children") as f:
                for c in f.read().split():
                    with open(f"/proc/{c}/cmdline", "rb") as g:
                        kids[int(c)] = os.path.basename(g.read().split(b"\0")[0].decode())
        except (FileNotFoundError, ProcessLookupError):
            pass
    return kids

def rows_recorded():
    """The step of the last row of recording.csv.partial + 1 (0 before the first); None once the file is renamed
    (the run has ended) or before it exists."""
    try:
        with open(os.path.join(out, "recording.csv.partial"), "rb") as f:
            f.seek(0, os.SEEK_END)
            size = f.tell()
            f.seek(max(0, size - 4096))
            lines = f.read().split(b"\n")
    except FileNotFoundError:
        return None
    complete = [l for l in lines[:-1] if l and l[:1].isdigit()]  # the last entry is partial or empty
    return int(complete[-1].split(b",")[0]) + 1 if complete else 0

log = open(os.path.join(os.path.dirname(out), "run.log"), "w")
t0 = time.monotonic()
p = subprocess.Popen([run, scenario, "--out", out, "-q", "--no-plots", *flags], stdout=log, stderr=log)
names = {p.pid: "runner"}
fifth, end, peak = {}, {}, {}  # pid → (rows, rss, fds); pid → VmHWM
try:
    while p.poll() is None:
        names.update(children(p.pid))  # read again each time: a child seen before its exec has the runner's name
        rows = rows_recorded()
        for pid in list(names):
            s = status(pid)
            if s is None:
                continue
            rss, hwm, fds = s
            peak[pid] = hwm
            if rows is None or rows >= steps:  # not started, or over: the components are leaving
                continue
            if rows >= steps // 5 and pid not in fifth:
                fifth[pid] = (rows, rss, fds)
            if pid in fifth:
                end[pid] = (rows, rss, fds)
        time.sleep(0.1)
except BaseException:
    p.send_signal(signal.SIGTERM)  # the runner stops what it started
    p.wait()
    raise
wall = time.monotonic() - t0
if p.returncode != 0:
    print(f"long run: dobcsim-run exited {p.returncode} (log: {log.name})")
    sys.exit(2)

print(f"long run: {steps} steps of A4D DOBC, {mode}" + (f" ({len(names) - 1} component processes over Fast DDS)" if mode == "distributed" else "")
      + f", {wall:.1f} s wall ({steps / wall:.0f} steps/s)")
print(f"{'process':<20} {'RSS at 1/5':>18} {'RSS at end':>18} {'ratio':>6} {'bound':>9} {'fds 1/5 → end':>14} {'peak':>9}  ok")
ok = True
for pid, name in names.items():
    if pid not in fifth:
        print(f"{name:<20} no sample at a fifth of the run" + (": not measured" if pid == p.pid else " (it had ended): not judged"))
        ok = ok and pid != p.pid
        continue
    (r5, m5, f5), (re, me, fe) = fifth[pid], end[pid]
    bound = 1.1 * m5 + 4 * MiB
    good = me <= bound and fe <= 1.1 * f5 + 4 and re >= 3 * steps // 4
    ok = ok and good
    print(f"{name:<20} {m5 / MiB:7.1f} MiB @{r5:>7} {me / MiB:7.1f} MiB @{re:>7} {me / m5:6.3f} {bound / MiB:5.1f} MiB "
          f"{f5:>6} → {fe:<5} {peak[pid] / MiB:5.1f} MiB  {'yes' if good else 'NO'}"
          + ("" if re >= 3 * steps // 4 else " (its last sample came before 3/4 of the run)"))
print("every process meets end ≤ 1.1 × fifth + 4 MiB (fds: + 4)" if ok else "NOT every process meets end ≤ 1.1 × fifth + 4 MiB (fds: + 4)")
sys.exit(0 if ok else 1)
PY
sampler=$!
trap 'kill -TERM "$sampler" 2>/dev/null; wait "$sampler"' TERM INT
rc=0
wait "$sampler" || rc=$?
exit "$rc"
