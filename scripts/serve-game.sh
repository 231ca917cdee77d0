#!/usr/bin/env bash
# Two match hosts play a one-on-one game through `soty-play serve`'s built-in referee, faster
# than real time (docs/serve.md, "Two hosts through serve's referee"): R (blue, defends -x,
# the shipped model) and O (yellow, +x, no model) both follow serve's VSSRef_Command datagrams
# (--referee) and answer its fouls with VSSRef_Placement; serve keeps the score, places the
# robots, sends STOP and GAME_ON, and writes the game's log (both robots' wheel commands).
# Then R's live log goes through soty-label auto and soty-train dataset.
# Usage: bash scripts/serve-game.sh [MINUTES] [SPEED] [OUT_DIR]   (default 5, 10, out/serve-game)
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${1:-5}
speed=${2:-10}
out=${3:-out/serve-game}
bin=${SOTY_BUILD_DIR:-build}/bin
mkdir -p "$out"
base=${SOTY_SERVE_GAME_PORT:-21200}  # six loopback ports from here
vr=127.0.0.1:$base vo=127.0.0.1:$((base + 1)) cmd=127.0.0.1:$((base + 2))
rr=127.0.0.1:$((base + 3)) ro=127.0.0.1:$((base + 4)) place=127.0.0.1:$((base + 5))
"$bin/soty-play" host --vision "$vr" --commands "$cmd" --team blue --defend=-x \
  --model models/default.h5 --referee "$rr" --placement "$place" --record "$out/r.h5" \
  --overwrite --stats-json "$out/r.json" >/dev/null 2>"$out/r.txt" &
r=$!
"$bin/soty-play" host --vision "$vo" --commands "$cmd" --team yellow --defend=+x \
  --referee "$ro" --placement "$place" --stats-json "$out/o.json" >/dev/null 2>"$out/o.txt" &
o=$!
sleep 0.5
"$bin/soty-play" serve --vision "$vr" --vision "$vo" --commands "$cmd" --blue 1 --yellow 1 \
  --speed "$speed" --referee --referee-to "$rr" --referee-to "$ro" --placement "$place" \
  --minutes "$minutes" --record "$out/series" --overwrite >"$out/serve.out" 2>"$out/serve.txt"
kill -TERM "$r" "$o"
wait "$r" "$o" || true
cat "$out/serve.out"
echo "R: $(cat "$out/r.json")"
echo "O: $(cat "$out/o.json")"
"$bin/soty-label" auto "$out/r.h5" --force
"$bin/soty-train" dataset "$out/r.h5" --out "$out/dataset.h5"
