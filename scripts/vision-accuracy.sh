#!/usr/bin/env bash
# docs/vision.md's accuracy table: one simulated 30-second game (seed 5) rendered to overhead
# video under each variant below, read back by `soty-record video` and measured against the
# renderer's truth by `soty-record compare`. Usage: bash scripts/vision-accuracy.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${SOTY_BIN_DIR:-build/bin}
out=${1:-out/vision-accuracy}
mkdir -p "$out"
"$bin/soty-record" sim --games 1 --minutes 0.5 --seed 5 --out "$out/sim" --overwrite >/dev/null
variants=(
  "clean-lossless|--codec ffv1"
  "mjpg-q90|"
  "uneven-light|--vignetting 0.4 --gradient 0.2 --flicker 0.15"
  "noise-6|--noise 6"
  "blur-10ms|--exposure 0.01"
  "harsh|--vignetting 0.4 --gradient 0.2 --flicker 0.15 --noise 4 --exposure 0.008 --quality 80"
  "tilt-20-lens|--tilt 20 --camera-height 1.8 --k1 -0.12 --k2 0.02 --noise 2"
  "harsh-1280x720|--width 1280 --height 720 --vignetting 0.4 --gradient 0.2 --flicker 0.15 --noise 4 --exposure 0.008 --quality 80"
)
for v in "${variants[@]}"; do
  name=${v%%|*}
  flags=${v#*|}
  # shellcheck disable=SC2086
  "$bin/soty-record" -q render "$out/sim/game-000.h5" --out "$out/$name.avi" \
    --calibration-out "$out/$name.yaml" --truth-out "$out/$name.truth.h5" --seed 3 --overwrite $flags >/dev/null
  "$bin/soty-record" -q video "$out/$name.avi" --calibration "$out/$name.yaml" \
    --out "$out/$name.h5" --overwrite >/dev/null
  echo "$name ($flags): $("$bin/soty-record" compare "$out/$name.truth.h5" "$out/$name.h5")"
done
