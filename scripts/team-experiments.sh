#!/usr/bin/env bash
# The three-a-side measurements of docs/team.md: soty-play match --team-size 3 under each
# condition, one JSON line per run into OUT_DIR/NAME.json (and the text table in NAME.txt).
# Usage: scripts/team-experiments.sh [BIN_DIR] [OUT_DIR] [GAMES] [THREADS]
set -euo pipefail
bin=${1:-build/bin}
out=${2:-build/team-experiments}
games=${3:-200}
threads=${4:-2}
mkdir -p "$out"
run() {
  local name=$1
  shift
  "$bin/soty-play" match --team-size 3 --games "$games" --minutes 5 --seed 14 \
    --threads "$threads" "$@" --json -q > "$out/$name.json"
  echo "$name done"
}
# Modified against plain zone defense, head to head (same strategy, set plays on).
run zone-modified-vs-plain --strategy 1-1-1 --zone modified --opponent-strategy 1-1-1 --opponent-zone plain
# With and without the intervention model (R's three robots), against the same team.
run model --strategy 1-1-1 --opponent-strategy 1-1-1 --model models/default.h5
run no-model --strategy 1-1-1 --opponent-strategy 1-1-1
# Set plays against none (both teams), the same games otherwise (no-model above has them).
run no-set-plays --strategy 1-1-1 --opponent-strategy 1-1-1 --no-set-plays
# Each strategy against a fast (0.8 m/s) and a slow (0.4 m/s) 1-1-1 team.
for s in 3-0-0 1-1-1 0-2-1; do
  for speed in 0.8 0.4; do
    run "strategy-$s-vs-$speed" --strategy "$s" --opponent-strategy 1-1-1 --opponent-speed "$speed"
  done
done
