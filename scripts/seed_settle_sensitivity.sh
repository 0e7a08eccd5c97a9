#!/usr/bin/env bash
# Sensitivity of the seed's flow runs to the pre-fill's settling threshold (which the paper does
# not give; ours: prefill.settle_kinetic_energy = 1e-3 m g d). The pre-fill is left 0.3 s longer
# at rest (screw stopped, hopper kept filled), then run at 100 rpm for 0.6 s; its 90-degree outputs
# are compared with the first intervals of Table 3 run 5, which started from the pre-fill as it is
# (scripts/validation_report.py --settle OUTDIR/flow).
# usage: scripts/seed_settle_sensitivity.sh PREFILL.h5 [OUTDIR]   (default results/settle)
# Resumable: a finished step (its summary.json) is skipped. About 3e9 particle-steps in all.
set -euo pipefail
cd "$(dirname "$0")/.."
prefill=${1:?usage: scripts/seed_settle_sensitivity.sh PREFILL.h5 [OUTDIR]}
out=${2:-results/settle}
threads=${THREADS:-1}
mkdir -p "$out"
[ -f "$out/longer/summary.json" ] ||
  build/feedzone run cases/seed/table3.toml --from "$prefill" --threads "$threads" \
    --set kinematics.rpm=0 --set run.duration=0.3 --set output.plots=false --out "$out/longer"
[ -f "$out/flow/summary.json" ] ||
  build/feedzone run cases/seed/table3.toml --from "$out/longer/checkpoint.h5" --threads "$threads" \
    --set kinematics.rpm=100 --set run.duration=0.6 --set output.average_start_fraction=0.25 \
    --out "$out/flow"
