#!/usr/bin/env bash
# The seed's Table 3: seven flow runs from the settled pre-fill, one per screw speed, each resumable.
# usage: scripts/seed_table3.sh PREFILL.h5 [OUTDIR]   (default OUTDIR results/table3)
#   SHORT=1   shortened flow times (1.5-2 revolutions at 100-180 rpm, 0.75-1 at 10-50 rpm; the
#             window is the last 3/4 of each run, at least three 90-degree intervals): 14.6 s of
#             flow in all instead of the seed's 61 s (a 1.0 s run at 30 rpm had no whole interval
#             in its window)
#   THREADS=N OpenMP threads per run (default 1)
#   RUNS="5 7" only these runs (two invocations with different RUNS share two cores)
#   FEEDZONE=PATH the binary to run (default build/feedzone)
# A run whose folder is complete is skipped; a stopped one (OUTDIR/runK.partial) is resumed.
set -euo pipefail
cd "$(dirname "$0")/.."
prefill=${1:?usage: scripts/seed_table3.sh PREFILL.h5 [OUTDIR]}
out=${2:-results/table3}
threads=${THREADS:-1}
fz=${FEEDZONE:-build/feedzone}   # FEEDZONE=binary: a copy that later rebuilds do not replace mid-study
mkdir -p "$out"
if [ "${SHORT:-0}" = 1 ]; then
  # run  rpm  flow time [s]: 100 rpm first (the figures of the seed's section 3.3 are at 100 rpm)
  table='5 100 1.2
7 180 0.67
6 150 0.8
4 50 0.9
3 30 2.0
2 20 3.0
1 10 6.0'
  window=0.25
else
  # run  rpm  flow time [s]   (seed Table 3), 100 rpm first, the slow and long runs last
  table='5 100 5
4 50 6
6 150 5
7 180 5
3 30 10
2 20 15
1 10 15'
  window=0.5
fi
while read -r run rpm time; do
  if [ -n "${RUNS:-}" ] && [[ " $RUNS " != *" $run "* ]]; then continue; fi
  dir="$out/run$run"
  if [ -f "$dir/summary.json" ]; then echo "run $run: done ($dir)"; continue; fi
  if [ -d "$dir.partial" ] && [ -f "$dir.partial/checkpoint.h5" ]; then
    echo "run $run: resuming"; "$fz" run --resume "$dir" --threads "$threads"; continue
  fi
  echo "run $run: $rpm rpm for $time s"
  "$fz" run cases/seed/table3.toml --from "$prefill" --threads "$threads" \
    --set kinematics.rpm="$rpm" --set run.duration="$time" \
    --set output.average_start_fraction="$window" --out "$dir"
done <<<"$table"
