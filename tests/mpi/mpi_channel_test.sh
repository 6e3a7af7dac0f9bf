#!/usr/bin/env bash
# mpi_channel_test.sh CHECK MPIRUN — the distributed channel in process (mpi_channel_check.cpp)
# under `mpirun -np K`, docs/mpi.md:
#  - K = 1, 2, 3: owners and rows bit for bit against the single-process channel (measures and the
#    gathered rows), sums within 1e-12, for analytic areas and pixel counts, from the store and
#    re-rendered;
#  - 2 ranks, a failure injected through ChannelOptions::fault_hook on rank 1 (every mode) and on
#    rank 0 (owners, rows): the failing rank's error comes out of the computation, names the rank,
#    and aborts the job (non-zero exit); no rank completes;
#  - the same failure in the whole channel job (app::RunChannel): no output folder is created.
set -euo pipefail
check=$1 mpirun=$2
# Open MPI refuses to start as root unless told (CI runs as root).
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
export OMPI_MCA_rmaps_base_oversubscribe=1  # more ranks than cores on small machines
log=$(mktemp)
trap 'rm -f "$log"' EXIT

for k in 1 2 3; do
  echo "== $k rank(s): owners, rows and sums against one process"
  timeout 300 "$mpirun" --oversubscribe -np "$k" "$check" equal
done

for case in "owners 1" "rows 1" "sums 1" "owners 0" "rows 0"; do
  set -- $case
  mode=$1 rank=$2
  echo "== 2 ranks, --mpi-accumulate $mode: rank $rank fails in pass 1"
  set +e
  timeout 300 "$mpirun" --oversubscribe -np 2 "$check" fail "$mode" "$rank" > "$log" 2>&1
  rc=$?
  set -e
  cat "$log"
  [ "$rc" -ne 0 ] || { echo "FAIL: the job succeeded"; exit 1; }
  [ "$rc" -ne 124 ] || { echo "FAIL: the job hung"; exit 1; }
  grep -q "terrainfo: rank $rank: error: view [0-9]*: failure injected for the test" "$log" ||
    { echo "FAIL: no error naming rank $rank"; exit 1; }
  if grep -q "the channel completed" "$log"; then echo "FAIL: a rank completed"; exit 1; fi
done

for case in "owners 1" "sums 0"; do
  set -- $case
  mode=$1 rank=$2
  echo "== 2 ranks, the channel job, --mpi-accumulate $mode: rank $rank fails"
  dir=$(mktemp -d)
  set +e
  timeout 300 "$mpirun" --oversubscribe -np 2 "$check" job "$mode" "$rank" "$dir" > "$log" 2>&1
  rc=$?
  set -e
  cat "$log"
  [ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] || { echo "FAIL: exit $rc"; rm -rf "$dir"; exit 1; }
  grep -q "terrainfo: rank $rank: error: view [0-9]*: failure injected for the test" "$log" ||
    { echo "FAIL: no error naming rank $rank"; rm -rf "$dir"; exit 1; }
  left=$(cd "$dir" && ls -A | grep -v '^dem_[0-9]*\.tif' || true)
  rm -rf "$dir"
  [ -z "$left" ] || { echo "FAIL: the failed job left: $left"; exit 1; }
done
echo "PASS"
