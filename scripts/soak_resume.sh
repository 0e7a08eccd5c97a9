#!/usr/bin/env bash
# Kill-and-resume soak: runs a case once uninterrupted, then TRIALS times with random stops
# (SIGKILL or SIGINT at a random moment, up to KILLS per trial, each followed by
# `feedzone run --resume`), and checks that every trial ends with the uninterrupted run's
# state_hash and the same summary.json in every key but the timings.
#   scripts/soak_resume.sh [TRIALS] [KILLS] [SEED]     (defaults 10 2 1)
# Environment: FEEDZONE (default build/feedzone), CASE (default cases/filling-demo.toml), SETS (the
# overrides, default a 0.4 s demo with checkpoints every 0.02 s), WORK (default a temp folder).
# A stop counts only when it stopped the run (exit 130 or 137); one that came after the run had
# finished is counted apart.
set -euo pipefail
cd "$(dirname "$0")/.."
TRIALS=${1:-10}
KILLS=${2:-2}
SEED=${3:-1}
FEEDZONE=$(realpath "${FEEDZONE:-build/feedzone}")
CASE=$(realpath "${CASE:-cases/filling-demo.toml}")
SETS=${SETS:---set run.duration=0.4 --set output.checkpoint_interval=0.02 --set output.plots=false}
WORK=${WORK:-$(mktemp -d /tmp/feedzone-soak.XXXXXX)}
mkdir -p "$WORK"
cd "$WORK"
RANDOM=$SEED
export OMP_NUM_THREADS=1

start=$(date +%s.%N)
# shellcheck disable=SC2086
"$FEEDZONE" run "$CASE" $SETS --out ref --threads 1 >ref.log 2>&1
wall=$(python3 -c "print($(date +%s.%N) - $start)")
echo "soak: reference run in ${wall} s: $(python3 -c "import json; print(json.load(open('ref/summary.json'))['state_hash'])")"

same_as_ref() {  # $1: run folder; prints what differs, exit 0 when nothing does
  python3 - "$1" <<'PY'
import json, sys
a = json.load(open("ref/summary.json")); b = json.load(open(sys.argv[1] + "/summary.json"))
timing = lambda k: "seconds" in k or "per_second" in k or k in ("threads", "case")
bad = [k for k in set(a) | set(b) if not timing(k) and a.get(k) != b.get(k)]
print(" ".join(sorted(bad)))
sys.exit(1 if bad else 0)
PY
}

kills_int=0 kills_9=0 too_late=0 before_checkpoint=0 survived=0 failed=0
for trial in $(seq 1 "$TRIALS"); do
  out="t$trial"
  rm -rf "$out" "$out.partial" "$out.lock"
  # shellcheck disable=SC2086
  cmd=("$FEEDZONE" run "$CASE" $SETS --out "$out" --threads 1)
  for k in $(seq 1 "$KILLS"); do
    "${cmd[@]}" >>"$out.log" 2>&1 &
    pid=$!
    # A random moment within the reference run's wall time (a resumed run has less left: within
    # the first 40 % of it).
    hi=$([[ $k == 1 ]] && echo 0.95 || echo 0.4)
    delay=$(python3 -c "import random; random.seed($RANDOM); print(round(random.uniform(0.02, $hi) * $wall, 3))")
    sleep "$delay"
    if ((RANDOM % 2)); then sig=INT; else sig=KILL; fi
    kill -s "$sig" "$pid" 2>/dev/null || true
    wait "$pid" && rc=0 || rc=$?
    echo "  trial $trial: SIG$sig after ${delay} s: exit $rc" >>"$out.log"
    if [[ $rc == 0 ]]; then too_late=$((too_late + 1)); break; fi  # it had finished
    case $rc in
      130) kills_int=$((kills_int + 1)) ;;
      137) kills_9=$((kills_9 + 1)) ;;
      *) echo "soak: trial $trial: exit $rc after SIG$sig (log: $WORK/$out.log)" ;;
    esac
    if [[ -f "$out.partial/checkpoint.h5" ]]; then
      cmd=("$FEEDZONE" run --resume "$out")
    else
      before_checkpoint=$((before_checkpoint + 1))  # killed before its first checkpoint: again
      # shellcheck disable=SC2086
      cmd=("$FEEDZONE" run "$CASE" $SETS --out "$out" --threads 1 --force)
    fi
  done
  if [[ ! -f "$out/summary.json" ]]; then
    "${cmd[@]}" >>"$out.log" 2>&1 || true
  fi
  if [[ -f "$out/summary.json" ]] && diff=$(same_as_ref "$out"); then
    survived=$((survived + 1))
  else
    failed=$((failed + 1))
    echo "soak: trial $trial differs: ${diff:-no summary} (log: $WORK/$out.log)"
  fi
done
echo "soak: $TRIALS trials, $((kills_int + kills_9)) runs stopped ($kills_int by SIGINT, $kills_9 by" \
     "SIGKILL; $before_checkpoint before the first checkpoint; $too_late signals came after the run" \
     "had finished): $survived ended as the uninterrupted run, $failed differ"
[[ $failed == 0 ]]
