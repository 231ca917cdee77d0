#!/usr/bin/env bash
# The README's Table-1 experiment (issue 5): 200 simulated 5-minute one-on-one games of R
# against O (the ASM without intervention), three times with the same seeds:
#   R without intervention   (the control: the same ASM on both sides, expect about 0)
#   R with models/default.h5 (the claim: a mean goal difference with its 95% CI above 0)
#   R with the teacher's rules played live (what the model learnt to imitate)
# Usage: scripts/experiment.sh [BIN_DIR] [GAMES] [SEED]   (defaults build/bin 200 1997)
# Prints each run's score table and statistics; exits non-zero if a run fails.
#
# Issue 13's conditions: each condition's own model, trained by the README's recipe
# (scripts/make-datasets.sh: 6 training games seed 1, 2 held-out games seed 2, the teacher's
# labels, --none-ratio 1, fit --seed 1) from games recorded in that condition (the noise
# condition tells soty-label and soty-train dataset the camera's noise; the latency
# condition's agents predict forward, and soty-train dataset builds its rows as they saw
# the frames, --vision-latency 0.05 --predict), then the three
# runs above with the condition's flags:
#   scripts/experiment.sh --conditions [BIN_DIR] [GAMES] [SEED] [WORK_DIR]
# Conditions: mirosot96, vss3v3, noise 5 mm / 0.05 rad, and, when soty-play and
# soty-record have the flags (issue 13's sensing), vision latency 50 ms
# (--vision-latency 0.05 --predict) and the paper preset (--preset paper1997); a condition whose flag
# is missing is reported as skipped. SOTY_CONDITIONS="mirosot96 vss3v3" picks some.
# team3v3 (issue 29) is three a side on
# vss3v3, both teams 1-1-1 with the modified zone defense and set plays (docs/team.md): its
# recipe games are that team's own games (soty-play match --record, the control's teams;
# soty-record sim has no strategies), the teacher labels each robot of R's team (soty-label
# auto: GAME.labels.h5 and GAME.robotK.labels.h5, each robot's O the opponent nearest to the
# ball) and the dataset takes all three robots' rows; each of R's robots plays the model.
# WORK_DIR (default: a temporary folder, removed at the end) keeps the logs, labels,
# datasets and models. Ends with one table: condition, control, own model, teacher (R - O
# with its 95% CI), and the own model's held-out accuracy.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [[ "${1:-}" == "--conditions" ]]; then
  shift
  BIN=$(cd "${1:-$ROOT/build/bin}" && pwd)
  GAMES=${2:-200}
  SEED=${3:-1997}
  WORK=${4:-}
  THREADS=$(nproc 2>/dev/null || echo 2)
  for app in soty-record soty-label soty-train soty-play; do
    [[ -x "$BIN/$app" ]] || { echo "experiment.sh: $BIN/$app not found (build it, or pass BIN_DIR)" >&2; exit 2; }
  done
  export SOTY_NN_KERNEL=${SOTY_NN_KERNEL:-x86-64-v3}  # as scripts/make-datasets.sh
  if [[ -z "$WORK" ]]; then
    WORK=$(mktemp -d "${TMPDIR:-/tmp}/soty-conditions.XXXXXX")
    trap 'rm -rf "$WORK"' EXIT
  fi
  mkdir -p "$WORK"
  WORK=$(cd "$WORK" && pwd)
  has_flag() {  # app subcommand flag (grep reads all of --help: with -q it would stop early
    # and, under pipefail, the app's SIGPIPE would make the flag look missing)
    "$BIN/$1" "$2" --help 2>/dev/null | grep -- "$3" >/dev/null
  }
  flags_of() {  # condition -> the flags of soty-record sim and soty-play match, or "skip: why"
    case $1 in
      mirosot96) echo "" ;;
      vss3v3) echo "--field vss3v3" ;;
      noise5mm) echo "--position-noise 0.005 --heading-noise 0.05" ;;
      latency50ms)  # both ASMs predict forward over the frame's age (research/README.md section 9)
        if has_flag soty-play match --vision-latency && has_flag soty-record sim --vision-latency; then
          echo "--vision-latency 0.05 --predict"
        else echo "skip: no --vision-latency flag yet"; fi ;;
      paper1997)
        if has_flag soty-play match --preset && has_flag soty-record sim --preset; then
          echo "--preset paper1997"
        else echo "skip: no --preset flag yet"; fi ;;
      team3v3)
        if has_flag soty-play match --team-size && has_flag soty-play match --opponent-strategy; then
          echo "--field vss3v3 --team-size 3 --strategy 1-1-1 --opponent-strategy 1-1-1"
        else echo "skip: no --team-size or --strategy flag of soty-play match yet"; fi ;;
      *) echo "skip: unknown condition" ;;
    esac
  }
  label_flags_of() {  # condition -> the flags of soty-label auto and soty-train dataset: the
    # camera noise the labels' situation variables allow for (rules::NoiseAwareSituation)
    case $1 in
      noise5mm) echo "--position-noise 0.005" ;;
      *) echo "" ;;
    esac
  }
  dataset_flags_of() {  # condition -> soty-train dataset's flags beyond label_flags_of: how
    # the agent saw the recorded frames (rules::HostView: late, predicted forward)
    case $1 in
      latency50ms) echo "--vision-latency 0.05 --predict" ;;
      *) echo "" ;;
    esac
  }
  record() {  # condition name games seed flags: the recipe's games, logs NAME/game-NNN.h5
    local cond=$1 name=$2 games=$3 seed=$4
    shift 4
    case $cond in
      team3v3)  # the team's own games (soty-record sim plays no strategies)
        "$BIN/soty-play" -q match --games "$games" --minutes 5 --seed "$seed" --threads "$THREADS" \
          --record "$name" --overwrite "$@" > /dev/null ;;
      *) "$BIN/soty-record" -q sim --games "$games" --minutes 5 --seed "$seed" --out "$name" \
          --overwrite "$@" ;;
    esac
  }
  ci_of() {  # soty-play output -> "+0.12 [-0.34, +0.56]"
    sed -n 's/.*mean goal difference (R - O): \([-+0-9.]*\) per game, 95% CI \[\([-+0-9.]*\), \([-+0-9.]*\)\].*/\1 [\2, \3]/p' "$1"
  }
  summary=()
  for cond in ${SOTY_CONDITIONS:-mirosot96 vss3v3 noise5mm latency50ms paper1997 team3v3}; do
    flags=$(flags_of "$cond")
    lflags=$(label_flags_of "$cond")
    dflags=$(dataset_flags_of "$cond")
    if [[ $flags == skip:* ]]; then
      echo "=== $cond: ${flags#skip: }, skipped"
      summary+=("| $cond | skipped (${flags#skip: }) | | | |")
      continue
    fi
    dir="$WORK/$cond"
    mkdir -p "$dir"
    echo "=== $cond (${flags:-defaults}): record, label, train"
    for set in "train 6 1" "heldout 2 2"; do
      read -r name games seed <<<"$set"
      # shellcheck disable=SC2086  # flags are words
      (cd "$dir" && record "$cond" "$name" "$games" "$seed" $flags &&
        "$BIN/soty-label" auto $lflags "$name"/game-???.h5 > /dev/null &&
        "$BIN/soty-train" dataset "$name"/game-???.h5 --out "$name.h5" --none-ratio 1 $lflags \
          $dflags --seed "$seed" > /dev/null)
    done
    "$BIN/soty-train" -q fit "$dir/train.h5" --out "$dir/model.h5" --seed 1 > /dev/null
    acc=$("$BIN/soty-train" evaluate "$dir/model.h5" "$dir/heldout.h5" --json |
      sed -n 's/.*"accuracy": *\([0-9.]*\).*/\1/p' | head -1)
    for run in "control" "model --model $dir/model.h5" "teacher --teacher"; do
      read -r what extra <<<"$run"
      echo "=== $cond: R $what"
      # shellcheck disable=SC2086
      "$BIN/soty-play" -q match --games "$GAMES" --minutes 5 --seed "$SEED" --threads "$THREADS" \
        $flags $extra | tee "$dir/$what.txt"
      echo
    done
    summary+=("| $cond | $(ci_of "$dir/control.txt") | $(ci_of "$dir/model.txt") | $(ci_of "$dir/teacher.txt") | ${acc:-?} |")
  done
  echo "=== R - O over $GAMES games, seed $SEED (95% CI)"
  echo "| condition | control | own model | teacher live | own model's held-out accuracy |"
  echo "|---|---|---|---|---|"
  printf '%s\n' "${summary[@]}"
  exit 0
fi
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
