#!/usr/bin/env bash
# The seed's Table 3: seven flow runs from the settled pre-fill, one per screw speed, each resumable.
# usage: scripts/seed_table3.sh PREFILL.h5 [OUTDIR]   (default OUTDIR results/table3)
# A run whose folder is complete is skipped; a stopped one (OUTDIR/runK.partial) is resumed.
set -euo pipefail
cd "$(dirname "$0")/.."
prefill=${1:?usage: scripts/seed_table3.sh PREFILL.h5 [OUTDIR]}
out=${2:-results/table3}
threads=${THREADS:-1}
mkdir -p "$out"
# run  rpm  flow time [s]   (seed Table 3)
while read -r run rpm time; do
  dir="$out/run$run"
  if [ -f "$dir/summary.json" ]; then echo "run $run: done ($dir)"; continue; fi
  if [ -d "$dir.partial" ] && [ -f "$dir.partial/checkpoint.h5" ]; then
    echo "run $run: resuming"; build/feedzone run --resume "$dir"; continue
  fi
  echo "run $run: $rpm rpm for $time s"
  build/feedzone run cases/seed/table3.toml --from "$prefill" --threads "$threads" \
    --set kinematics.rpm="$rpm" --set run.duration="$time" --set output.checkpoint_interval=0.25 \
    --out "$dir"
done <<'TABLE'
1 10 15
2 20 15
3 30 10
4 50 6
5 100 5
6 150 5
7 180 5
TABLE
