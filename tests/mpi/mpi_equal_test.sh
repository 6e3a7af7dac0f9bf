#!/usr/bin/env bash
# mpi_equal_test.sh TERRAINFO MPIRUN DEM WORKDIR — `mpirun -np K terrainfo channel|bestviews` for
# K = 1, 2, 3 against the single-process run on a small terrain (docs/mpi.md):
#  - channel, --mpi-accumulate owners (the default) and rows: polygonal.csv, viewpoints.csv and
#    channel.tfc byte for byte (the exact modes); --mpi-accumulate sums within 1e-12 of each
#    column's scale;
#  - bestviews: bestviews.csv and assignment.ply byte for byte.
# A rank that fails in pass 1 is tested in process (mpi_channel_test.sh, ChannelOptions::fault_hook).
set -euo pipefail
terrainfo=$1 mpirun=$2 dem=$3 work=$4
here=$(cd "$(dirname "$0")" && pwd)
compare="python3 $here/compare_csv.py"
rm -rf "$work" && mkdir -p "$work"
# Open MPI refuses to start as root unless told (CI runs as root).
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
export OMPI_MCA_rmaps_base_oversubscribe=1  # more ranks than cores on small machines
opts=(--dem "$dem" --views hemisphere:42 --resolution 160 --threads 2 --quiet --keep-channel)
best=(--n 12 --coverage 1 --criterion quality:0.9 --quiet)

"$terrainfo" channel "${opts[@]}" --out "$work/single"
"$terrainfo" bestviews --channel "$work/single" "${best[@]}" --out "$work/single_best"

for k in 1 2 3; do
  echo "== $k rank(s), --mpi-accumulate owners (each rank adds its triangles' slices in view order)"
  "$mpirun" --oversubscribe -np "$k" "$terrainfo" channel "${opts[@]}" --mpi-accumulate owners \
    --out "$work/mpi$k"
  $compare "$work/single/polygonal.csv" "$work/mpi$k/polygonal.csv" --rel 1e-12
  $compare "$work/single/viewpoints.csv" "$work/mpi$k/viewpoints.csv" --rel 1e-12
  cmp "$work/single/polygonal.csv" "$work/mpi$k/polygonal.csv"
  cmp "$work/single/viewpoints.csv" "$work/mpi$k/viewpoints.csv"
  cmp "$work/single/channel.tfc" "$work/mpi$k/channel.tfc"
  grep -q "\"ranks\": $k" "$work/mpi$k/summary.json"
  grep -q '"accumulation": "owners"' "$work/mpi$k/summary.json"
  echo "polygonal.csv, viewpoints.csv and channel.tfc identical"
  echo "== $k rank(s), --mpi-accumulate rows (rank 0 adds every view in view order)"
  "$mpirun" --oversubscribe -np "$k" "$terrainfo" channel "${opts[@]}" --mpi-accumulate rows \
    --out "$work/rows$k"
  cmp "$work/single/polygonal.csv" "$work/rows$k/polygonal.csv"
  cmp "$work/single/viewpoints.csv" "$work/rows$k/viewpoints.csv"
  cmp "$work/single/channel.tfc" "$work/rows$k/channel.tfc"
  echo "polygonal.csv, viewpoints.csv and channel.tfc identical"
  "$mpirun" --oversubscribe -np "$k" "$terrainfo" bestviews --channel "$work/mpi$k" "${best[@]}" \
    --out "$work/best$k"
  $compare "$work/single_best/bestviews.csv" "$work/best$k/bestviews.csv" --rel 0
  cmp "$work/single_best/assignment.ply" "$work/best$k/assignment.ply"
  echo "bestviews.csv and assignment.ply identical"
done

echo "== --area pixels (rows of whole counts, not sorted by triangle): 2 ranks, 3 ranks owners"
"$terrainfo" channel "${opts[@]}" --area pixels --out "$work/single_pixels"
"$mpirun" --oversubscribe -np 2 "$terrainfo" channel "${opts[@]}" --area pixels --out "$work/pixels2"
$compare "$work/single_pixels/polygonal.csv" "$work/pixels2/polygonal.csv" --rel 1e-12
$compare "$work/single_pixels/viewpoints.csv" "$work/pixels2/viewpoints.csv" --rel 1e-12
cmp "$work/single_pixels/channel.tfc" "$work/pixels2/channel.tfc"
"$mpirun" --oversubscribe -np 3 "$terrainfo" channel "${opts[@]}" --area pixels \
  --mpi-accumulate owners --out "$work/pixels3"
cmp "$work/single_pixels/polygonal.csv" "$work/pixels3/polygonal.csv"
cmp "$work/single_pixels/viewpoints.csv" "$work/pixels3/viewpoints.csv"
cmp "$work/single_pixels/channel.tfc" "$work/pixels3/channel.tfc"

echo "== 3 ranks, --mpi-accumulate sums (per-rank sums, reduced in a fixed order)"
"$mpirun" --oversubscribe -np 3 "$terrainfo" channel "${opts[@]}" --mpi-accumulate sums \
  --out "$work/sums3"
# Not bitwise: the additions run in another order, and a value near 0 (I2 of a triangle seen as
# the whole set sees) keeps the rounding of its larger terms: 1e-12 of each column's largest value.
$compare "$work/single/polygonal.csv" "$work/sums3/polygonal.csv" --rel 1e-12 --columnwise
$compare "$work/single/viewpoints.csv" "$work/sums3/viewpoints.csv" --rel 1e-12 --columnwise
cmp "$work/single/channel.tfc" "$work/sums3/channel.tfc"

echo "PASS"
