#!/bin/bash
# feedzone against LIGGGHTS 3.8.0 (Debian package) in the same periodic screw: the shared "screw"
# scene of ../shared/bench/liggghts (six turns of the seed's screw, 11,112 pellets of
# screw_pellets.data at rest), feedzone's linear law against LIGGGHTS's hooke/stiffness (k = 375
# N/m, e = 0.5, mu = 0.29 for pairs and walls, kt = kn), the same start-up, then the same window
# at each speed: mass flow (total axial momentum over the period, sum m v_x / P) and pellet-pellet
# coordination, both measured by periodic_screw_window.py from the pellets of every frame
# (feedzone: `feedzone export` of its snapshots; LIGGGHTS: dumps), mean and spread over the frames.
#
# usage:  bench/periodic_screw_vs_liggghts.sh     (from anywhere; paths relative to the repository)
# env:    RPMS="100 200"     speeds [rpm]
#         PRE=0.02           start-up before the window [s] (from rest)
#         WINDOW=0.04        window [s]
#         FRAME=0.005        time between frames in the window [s]
#         FEEDZONE=build/feedzone   LIGGGHTS_DIR=../shared/bench/liggghts   OUT=bench/out/periodic_screw
#         THREADS=1          feedzone --threads; LIGGGHTS runs on one rank
# Known differences: LIGGGHTS's flight is an STL mesh (72 facets a turn, the root 48 around) with
# a tip clearance of 0.254 mm, feedzone's walls are analytic with none; LIGGGHTS's wall dashpot is
# sqrt(2) feedzone's (its gamman is per unit effective mass, set for the pair's m/2).
set -eu
REPO=$(cd "$(dirname "$0")/.." && pwd)
cd "$REPO"
RPMS=${RPMS:-"100 200"}
PRE=${PRE:-0.02}
WINDOW=${WINDOW:-0.04}
FRAME=${FRAME:-0.005}
FEEDZONE=${FEEDZONE:-build/feedzone}
LIGGGHTS_DIR=${LIGGGHTS_DIR:-$REPO/../shared/bench/liggghts}
OUT=${OUT:-bench/out/periodic_screw}
THREADS=${THREADS:-1}
DT=1e-5
PERIOD=0.3048
command -v liggghts >/dev/null || { echo "error: no liggghts (apt-get install liggghts)" >&2; exit 1; }
[ -x "$FEEDZONE" ] || { echo "error: no $FEEDZONE (build it first)" >&2; exit 1; }
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
LD="$OUT/liggghts"
mkdir -p "$LD"
for f in screw.stl screw_pellets.data in.model_hooke; do
  cp "$LIGGGHTS_DIR/$f" "$LD/$f" && chmod u+w "$LD/$f"
done
cp bench/in.periodic_screw "$LD/"
steps() { python3 -c "print(round($1 / $DT))"; }
NPRE=$(steps "$PRE"); NWIN=$(steps "$WINDOW"); NFRAME=$(steps "$FRAME")
NFRAMES=$(python3 -c "print(round($WINDOW / $FRAME))")
ROWS=""
for rpm in $RPMS; do
  # ---- LIGGGHTS ----
  rm -rf "$LD/post" && mkdir -p "$LD/post"
  t0=$(date +%s)
  (cd "$LD" && liggghts -in in.periodic_screw -var rpm "$rpm" -var npre "$NPRE" -var nwin "$NWIN" \
     -var ndump "$NFRAME" -log "log.rpm$rpm" > "$LD/screen.rpm$rpm" 2>&1)
  tl=$(( $(date +%s) - t0 ))
  L=$(python3 bench/periodic_screw_window.py $PERIOD $(ls "$LD"/post/window_*.dump | sort -V))
  # ---- feedzone: the same pellets, its analytic walls placed as the mesh ----
  CASE="$OUT/periodic_screw_$rpm.toml"
  TURNS=$(python3 -c "print($rpm / 60 * $FRAME)")
  cat > "$CASE" <<TOML
# feedzone side of bench/periodic_screw_vs_liggghts.sh (generated): the LIGGGHTS screw deck's scene.
[run]
duration = $(python3 -c "print($PRE + $WINDOW)")
dt = $DT
[contact]
law = "linear"
stiffness = 375
restitution = 0.5
tangential_stiffness_ratio = 1.0
friction = 0.29
[particles]
diameter = 0.003
density = 945
[initial]
file = "$LD/screw_pellets.data"
format = "liggghts"
[kinematics]
rpm = $rpm
[output]
snapshot_every_turns = $TURNS
plots = false
[barrel]
diameter = 0.0508
friction = 0.29
[screw]
channel_depth = 0.01016
lead = 0.0508
flight_thickness = 0.00508
flight_thickness_kind = "axial"
start_angle = -0.3141592653589793
friction = 0.29
[periodic]
length = $PERIOD
TOML
  RUN="$OUT/feedzone_$rpm"
  t0=$(date +%s)
  "$FEEDZONE" run "$CASE" --out "$RUN" --force --threads "$THREADS" > "$OUT/feedzone_$rpm.log" 2>&1
  tf=$(( $(date +%s) - t0 ))
  FRAMES=""
  for k in $(seq 0 "$NFRAMES"); do
    t=$(python3 -c "print($PRE + $k * $FRAME)")
    "$FEEDZONE" export "$RUN" --format csv --time "$t" --out "$RUN/frame_$k.csv" --force >/dev/null
    FRAMES="$FRAMES $RUN/frame_$k.csv"
  done
  F=$(python3 bench/periodic_screw_window.py $PERIOD $FRAMES)
  ROWS="$ROWS$rpm|$L|$F|$tl|$tf
"
done
echo "# periodic six-turn screw, 11,112 pellets from rest: window $PRE to $(python3 -c "print($PRE + $WINDOW)") s, frames every $FRAME s"
echo "| rpm | code | mass flow [kg/h] | spread | pellet-pellet coordination | spread | wall [s] |"
echo "|---|---|---|---|---|---|---|"
printf "%s" "$ROWS" | while IFS='|' read -r rpm l f tl tf; do
  [ -n "$rpm" ] || continue
  set -- $l; echo "| $rpm | LIGGGHTS hooke | $6 | $8 | ${10} | ${12} | $tl |"
  set -- $f; echo "| $rpm | feedzone linear | $6 | $8 | ${10} | ${12} | $tf |"
done
