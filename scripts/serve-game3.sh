#!/usr/bin/env bash
# Three against three through `soty-play serve`'s built-in referee (docs/host.md, "A 3v3 game
# against soty-play serve"): two match hosts with --team-size 3, blue (defends -x) 1-1-1 with
# the shipped model, yellow (+x) 0-2-1 plain zone without one, both following serve's
# VSSRef_Command datagrams (--referee) and answering every foul with a VSSRef_Placement of
# their three robots. Halfway through (in wall time) the operator switches blue to 3-0-0 over
# its --operator port. Prints serve's table and JSON, both hosts' statistics and the restarts
# and goals of serve's log.
# Usage: bash scripts/serve-game3.sh [MINUTES] [SPEED] [OUT_DIR]   (default 5, 10, out/serve-game3)
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${1:-5}
speed=${2:-10}
out=${3:-out/serve-game3}
bin=${SOTY_BUILD_DIR:-build}/bin
mkdir -p "$out"
base=${SOTY_SERVE_GAME_PORT:-21300}  # seven loopback ports from here
vb=127.0.0.1:$base vy=127.0.0.1:$((base + 1)) cmd=127.0.0.1:$((base + 2))
rb=127.0.0.1:$((base + 3)) ry=127.0.0.1:$((base + 4)) place=127.0.0.1:$((base + 5))
op_port=$((base + 6))
"$bin/soty-play" host --vision "$vb" --commands "$cmd" --team blue --defend=-x --team-size 3 \
  --strategy 1-1-1 --model models/default.h5 --referee "$rb" --placement "$place" \
  --operator "127.0.0.1:$op_port" --record "$out/blue.h5" --overwrite \
  --stats-json "$out/blue.json" >/dev/null 2>"$out/blue.txt" &
b=$!
"$bin/soty-play" host --vision "$vy" --commands "$cmd" --team yellow --defend=+x --team-size 3 \
  --strategy 0-2-1 --zone plain --referee "$ry" --placement "$place" --overwrite \
  --stats-json "$out/yellow.json" >/dev/null 2>"$out/yellow.txt" &
y=$!
sleep 0.5
half=$(awk -v m="$minutes" -v s="$speed" 'BEGIN { print m * 60 / s / 2 }')
( sleep "$half"; printf 'strategy 3-0-0' >"/dev/udp/127.0.0.1/$op_port" ) &
"$bin/soty-play" serve --vision "$vb" --vision "$vy" --commands "$cmd" --blue 3 --yellow 3 \
  --speed "$speed" --referee --referee-to "$rb" --referee-to "$ry" --placement "$place" \
  --minutes "$minutes" --record "$out/series" --overwrite >"$out/serve.out" 2>"$out/serve.txt"
kill -TERM "$b" "$y"
wait "$b" "$y" || true
cat "$out/serve.out"
echo "blue: $(cat "$out/blue.json")"
echo "yellow: $(cat "$out/yellow.json")"
grep "operator" "$out/blue.txt" || true
/usr/bin/python3 - "$out/series/game-000.h5" <<'PY'
import collections, sys
import h5py
names = {0: "kick-off", 1: "goal", 2: "free ball", 3: "end", 4: "penalty kick", 5: "free kick",
         6: "goal kick"}
with h5py.File(sys.argv[1], "r") as f:
    events = f["events"][:]
count = collections.Counter(names[int(e["kind"])] for e in events)
print("serve's log:", ", ".join(f"{n} {count[n]}" for n in names.values() if count[n]))
PY
