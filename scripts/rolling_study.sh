#!/usr/bin/env bash
# The conveying of a full channel against rolling resistance, channel depth and pellet size
# (docs/validation.md, "Rolling resistance, channel depth and pellet size"): runs of
# cases/seed/periodic-section.toml, one core each, resumable (a run whose folder holds
# summary.json is skipped; a half-done one is run again).
# Usage: scripts/rolling_study.sh [OUT_DIR] [ROWS]     (default results/rolling-study; ROWS:
#        all, the default; shape: only the clump pellets' rows; repose: only the heaps)
# Then:  python3 scripts/rolling_study_report.py OUT_DIR build/feedzone docs
set -uo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/rolling-study}
rows=${2:-all}
mkdir -p "$out"
run() {  # name, then --set overrides
  local name=$1; shift
  [ -f "$out/$name/summary.json" ] && { echo "$name done"; return; }
  rm -rf "$out/$name" "$out/$name.partial"
  local s
  s=$(date +%s)
  OMP_NUM_THREADS=1 nice -n 19 "${FEEDZONE:-build/feedzone}" run "${case:-cases/seed/periodic-section.toml}" --out "$out/$name" \
    --threads 1 "$@" > "$out/$name.log" 2>&1
  echo "$name rc=$? wall=$(( $(date +%s) - s ))s load=$(cut -d' ' -f1 /proc/loadavg)"
}
mr() { echo "--set contact.rolling_friction=$1 --set contact.wall_rolling_friction=$1"; }
sphere_rows() {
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
}
[ "$rows" = all ] && sphere_rows
# The angle of repose against mu_r (cases/repose.toml, the seed's pellet on a steel plate; the same
# mu_r for pellet-pellet and pellet-plate), and the lentil clump without rolling resistance:
# the calibration curve of docs/pellet-shape.md.
repose_rows() {
  for m in 0 0.05 0.1 0.2 0.3; do case=cases/repose.toml run repose_mr$m $(mr $m); done
  case=cases/repose.toml run repose_lentil_mr0 --set pellet.shape=clump --set pellet.preset=lentil \
    --set pellet.spheres=3 --set pellet.aspect=0.6
}
if [ "$rows" = repose ]; then repose_rows; exit 0; fi
# The pellet's shape (mu_r = 0): rigid clumps of the sphere's volume on the clump lattice at its
# densest (degree of fill 1 of the clump lattice), beside the spheres' rows r100_mr0 and r50_mr0.
# SHAPE_RPMS (default "100 50") picks the speeds, so that two shells can share them out. FEEDZONE
# names the binary (default build/feedzone), so that a rebuild cannot swap it mid-study.
lentil="--set pellet.shape=clump --set pellet.preset=lentil --set pellet.spheres=3 --set pellet.aspect=0.6"
cylinder="--set pellet.shape=clump --set pellet.preset=cylinder --set pellet.spheres=2 --set pellet.aspect=1.6"
# The clump lattice packs less densely than the spheres' (0.35-0.38 of the channel against 0.49),
# so spheres at 0.75 of their dense packing (0.365, between the two) are the control at the same
# solid fill.
for rpm in ${SHAPE_RPMS:-100 50}; do
  run r${rpm}_lentil $lentil --set kinematics.rpm=$rpm
  run r${rpm}_cylinder $cylinder --set kinematics.rpm=$rpm
  run r${rpm}_mr0_fill0.75 --set kinematics.rpm=$rpm --set fill.degree_of_fill=0.75
done
[ "$rows" = all ] && repose_rows
