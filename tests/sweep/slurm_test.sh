#!/usr/bin/env bash
# A sweep on a real (single-node) Slurm cluster gives the bytes of the same sweep on the local executor, also for
# the runs that fail, which both list. Usage: slurm_test.sh BIN_DIR SOURCE_DIR WORK_DIR
# Skipped (exit 77) when DOBCSIM_SKIP_SLURM=1 (the container image, whose tests run without daemons) or not root.
set -euo pipefail
bin=$1 src=$2 work=$3
if [[ ${DOBCSIM_SKIP_SLURM:-0} == 1 ]]; then
  echo "sweep.slurm: skipped (DOBCSIM_SKIP_SLURM=1)"
  exit 77
fi
if [[ $(id -u) -ne 0 ]]; then
  echo "sweep.slurm: skipped: starting munged, slurmctld and slurmd needs root"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
cluster=$work/cluster
cleanup() { "$src/scripts/slurm-cluster.sh" stop "$cluster" || true; }
trap cleanup EXIT
export DOBCSIM_SLURM_PORT_OFFSET=${DOBCSIM_SLURM_PORT_OFFSET:-100}  # beside a cluster that may already run here
eval "$("$src/scripts/slurm-cluster.sh" start "$cluster")"

for law in robust dobc; do
  printf 'include: %s/scenarios/sweeps/%s.yaml\ntime: {duration: 1}\nmetrics: {window_start: 0.5, estimate_window: 0.25}\n' \
    "$src" "$law" > "$work/$law.yaml"
done
# 2 scenarios × 2 steps × 5 draws = 20 runs; h = 0.3 s does not divide T = 1 s, so those 10 runs fail.
cat > "$work/sweep.yaml" <<YAML
name: slurm-test
scenarios: [robust.yaml, dobc.yaml]
seed: 4
grid:
  time.step: [0.001, 0.3]
sample:
  count: 5
  keys:
    plant.f01[1].seed: {integers: [1, 1000000]}
    plant.x0[1]: {uniform: [-0.3, 0.3]}
YAML
rc=0
"$bin/dobcsim-sweep" "$work/sweep.yaml" --out "$work/slurm" --executor slurm --tasks 4 --cpus-per-task 1 --wait --no-plots || rc=$?
echo "slurm executor: exit $rc (1 expected: some runs fail)"
[[ $rc == 1 ]] || { cat "$work/slurm/slurm/"*.log; exit 1; }
ls "$work/slurm/slurm/task-"{0,1,2,3}.log >/dev/null
rc=0
"$bin/dobcsim-sweep" "$work/sweep.yaml" --out "$work/local" --jobs 2 --no-plots -q || rc=$?
[[ $rc == 1 ]] || { echo "local executor: exit $rc, expected 1"; exit 1; }
cmp "$work/slurm/results.csv" "$work/local/results.csv"
cmp "$work/slurm/summary.csv" "$work/local/summary.csv"
rows=$(($(wc -l < "$work/slurm/results.csv") - 1))
ok=$(grep -c ',ok,' "$work/slurm/results.csv" || true)
failed=$(grep -c ',failed,' "$work/slurm/results.csv" || true)
[[ $rows == 20 && $ok == 10 && $failed == 10 ]] || { echo "rows $rows ok $ok failed $failed, expected 20/10/10"; exit 1; }
grep -q 'a4d-dobc/1-4: failed' "$work/slurm/summary.md" || { echo "summary.md does not list the failed runs"; exit 1; }
echo "sweep.slurm: 20 runs on Slurm (4 array tasks + gather) = the local executor's results, byte for byte"
