#!/usr/bin/env bash
# The README's main job: installs what is missing, builds, then runs the whole pipeline on the
# shipped defaults into out/demo/ (a few minutes on 2 cores):
#   record 4 simulated games -> teacher labels -> dataset -> fit -> evaluate on the shipped
#   held-out set -> a 20-game match of the trained model against the ASM without intervention.
# GAMES, MINUTES, MATCH_GAMES and SEED override the sizes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
bin=${SOTY_BUILD_DIR:-build}/bin
out=out/demo
games=${GAMES:-4}; minutes=${MINUTES:-5}; match_games=${MATCH_GAMES:-20}; seed=${SEED:-11}
rm -rf "$out" && mkdir -p "$out"
step() { printf '\n== %s\n' "$*" >&2; }

step "record $games simulated games ($minutes min each, seed $seed)"
"$bin/soty-record" sim --games "$games" --minutes "$minutes" --seed "$seed" --out "$out/logs"
logs=("$out"/logs/game-???.h5)

step "pre-label them with the rule-based teacher"
"$bin/soty-label" auto "${logs[@]}"

step "build the dataset (ten situation variables per labelled frame, none ratio 1)"
"$bin/soty-train" dataset "${logs[@]}" --out "$out/train.h5" --none-ratio 1 --seed "$seed"

step "fit the 10-12-6-2 sigmoid MLP"
"$bin/soty-train" fit "$out/train.h5" --out "$out/model.h5" --seed "$seed"

heldout=datasets/heldout.h5
if [[ -f $heldout ]]; then
  step "evaluate on the shipped held-out set ($heldout)"
  "$bin/soty-train" evaluate "$out/model.h5" "$heldout"
fi

step "replay check: the model on every frame of the first game"
"$bin/soty-train" evaluate "$out/model.h5" --log "${logs[0]}" --plot "$out/replay-check.png"

step "export the weights as a C header"
"$bin/soty-train" export "$out/model.h5" --header "$out/model.h"

step "match: R (ASM + trained intervention) vs O (ASM without intervention), $match_games games"
"$bin/soty-play" match --model "$out/model.h5" --games "$match_games" --minutes "$minutes" \
  --seed 1000 --threads "$(nproc)"
printf '\nAll outputs are in %s/\n' "$out" >&2
