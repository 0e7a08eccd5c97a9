#!/usr/bin/env bash
# The conveying of a full channel against rolling resistance, channel depth and pellet size
# (docs/validation.md, "Rolling resistance, channel depth and pellet size"): runs of
# cases/seed/periodic-section.toml, one core each, resumable (a run whose folder holds
# summary.json is skipped; a half-done one is run again).
# Usage: scripts/rolling_study.sh [OUT_DIR]            (default results/rolling-study)
# Then:  python3 scripts/rolling_study_report.py OUT_DIR build/feedzone docs
set -uo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/rolling-study}
mkdir -p "$out"
run() {  # name, then --set overrides
  local name=$1; shift
  [ -f "$out/$name/summary.json" ] && { echo "$name done"; return; }
  rm -rf "$out/$name" "$out/$name.partial"
  local s
  s=$(date +%s)
  OMP_NUM_THREADS=1 nice -n 19 build/feedzone run cases/seed/periodic-section.toml --out "$out/$name" \
    --threads 1 "$@" > "$out/$name.log" 2>&1
  echo "$name rc=$? wall=$(( $(date +%s) - s ))s load=$(cut -d' ' -f1 /proc/loadavg)"
}
mr() { echo "--set contact.rolling_friction=$1 --set contact.wall_rolling_friction=$1"; }
# Rolling resistance (the same mu_r for pellet-pellet and pellet-wall pairs), 100 rpm.
for m in 0 0.1 0.3 0.05 0.2; do run r100_mr$m $(mr $m); done
# Channel depth at a fixed barrel: H/d = 2, 2.5, 4 beside the seed's 3.39 (H/d = 1.5 is left out:
# the lattice fills only 0.24 of a 4.5 mm channel, a channel half empty, not a full one).
for m in 0 0.1; do
  for H in 0.006 0.0075 0.012; do run r100_H${H}_mr$m $(mr $m) --set screw.channel_depth=$H; done
done
# Rolling resistance at 50 rpm.
for m in 0 0.1 0.3; do run r50_mr$m $(mr $m) --set kinematics.rpm=50; done
# Pellet size at the seed's geometry, k1 scaled to keep the seed's k* = k d / (m g): k1 = 375 (d / 3 mm)^2.
for m in 0 0.1; do
  run r100_d4_mr$m $(mr $m) --set particles.diameter=0.004 --set contact.stiffness=666.67
  run r100_d2_mr$m $(mr $m) --set particles.diameter=0.002 --set contact.stiffness=166.67
done
