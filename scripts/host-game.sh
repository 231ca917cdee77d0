#!/usr/bin/env bash
# Two match hosts play a one-on-one game through `soty-play serve` over loopback UDP
# (docs/host.md, "A game of two hosts"): R (blue, defends -x) with the shipped model runs soty's
# referee on live vision and places ball and robots with Replacement packets; O (yellow, +x,
# no model) follows R's referee decisions as VSSReferee commands. Real time: a 5-minute game
# takes 5 minutes. Then the live log goes through soty-label auto and soty-train dataset.
# Usage: bash scripts/host-game.sh [MINUTES] [OUT_DIR]   (default 5, out/host-game)
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${1:-5}
out=${2:-out/host-game}
bin=${SOTY_BUILD_DIR:-build}/bin
mkdir -p "$out"
base=${SOTY_HOST_GAME_PORT:-21100}  # five loopback ports from here
v1=127.0.0.1:$base v2=127.0.0.1:$((base + 1)) cmd=127.0.0.1:$((base + 2))
ref=127.0.0.1:$((base + 3)) place=127.0.0.1:$((base + 4))
"$bin/soty-play" serve --vision "$v1" --vision "$v2" --commands "$cmd" --blue 1 --yellow 1 \
  >"$out/serve.json" 2>"$out/serve.txt" &
serve=$!
"$bin/soty-play" host --vision "$v2" --commands "$cmd" --team yellow --defend=+x \
  --referee "$ref" --placement "$place" --stats-json "$out/o.json" >/dev/null 2>"$out/o.txt" &
o=$!
sleep 0.5
"$bin/soty-play" host --vision "$v1" --commands "$cmd" --team blue --defend=-x \
  --model models/default.h5 --self-referee --minutes "$minutes" --referee-out "$ref" \
  --record "$out/game.h5" --overwrite --stats-json "$out/r.json" >/dev/null 2>"$out/r.txt"
kill -TERM "$o" "$serve"
wait "$o" "$serve" || true
echo "R: $(cat "$out/r.json")"
echo "O: $(cat "$out/o.json")"
echo "serve: $(cat "$out/serve.json")"
"$bin/soty-label" auto "$out/game.h5" --force
"$bin/soty-train" dataset "$out/game.h5" --out "$out/dataset.h5"
