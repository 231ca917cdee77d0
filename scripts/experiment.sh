#!/usr/bin/env bash
# The README's Table-1 experiment (issue 5): 200 simulated 5-minute one-on-one games of R
# against O (the ASM without intervention), three times with the same seeds:
#   R without intervention   (the control: the same ASM on both sides, expect about 0)
#   R with models/default.h5 (the claim: a mean goal difference with its 95% CI above 0)
#   R with the teacher's rules played live (what the model learnt to imitate)
# Usage: scripts/experiment.sh [BIN_DIR] [GAMES] [SEED]   (defaults build/bin 200 1997)
# Prints each run's score table and statistics; exits non-zero if a run fails.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BIN=$(cd "${1:-$ROOT/build/bin}" && pwd)
GAMES=${2:-200}
SEED=${3:-1997}
THREADS=$(nproc 2>/dev/null || echo 2)
[[ -x "$BIN/soty-play" ]] || { echo "experiment.sh: $BIN/soty-play not found (build it, or pass BIN_DIR)" >&2; exit 2; }
cd "$ROOT"
run() {  # title, then soty-play match flags
  local title=$1
  shift
  echo "=== $title"
  "$BIN/soty-play" -q match --games "$GAMES" --minutes 5 --seed "$SEED" --threads "$THREADS" "$@"
  echo
}
run "R without intervention (control)"
run "R with models/default.h5" --model models/default.h5
run "R with the teacher's rules live (what the model imitates)" --teacher
