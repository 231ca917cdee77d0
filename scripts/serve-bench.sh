#!/usr/bin/env bash
# Measures how fast `soty-play serve` serves outside clients (docs/serve.md, README):
#  1. --speed 10: one minute of game time (the referee's 1-minute game, no stoppage time)
#     between two clients, lockstep so that a frame waits for both (the clients keep up by
#     construction; lockstep_timeouts says whether they did): wall seconds for it.
#     Once with the Python FIRASim client (tests/integration/firasim_client.py), once with two
#     `soty-play host`s (R with models/default.h5) without lockstep, as a team would run it.
#  2. --speed max --lockstep: games per wall second, GAMES games of MINUTES minutes with the
#     league's stoppage times (4 s placement, 8 s after a goal, 4 s STOP to GAME_ON), between
#     two `soty-play host`s, and between two Python clients.
# Usage: bash scripts/serve-bench.sh [OUT_DIR] [GAMES] [MINUTES]. Loopback UDP only.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${SOTY_BIN_DIR:-build/bin}
out=${1:-/tmp/serve-bench}
games=${2:-4}
minutes=${3:-5}
py=/usr/bin/python3
client=tests/integration/firasim_client.py
mkdir -p "$out"
port=$((30000 + RANDOM % 20000))
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

# $1 tag, then serve's extra flags; two Python clients.
python_pair() {
  local tag=$1; shift
  local vb=$port vy=$((port + 1)) c=$((port + 2)) r=$((port + 3)) p=$((port + 4))
  port=$((port + 5))
  "$bin/soty-play" serve --vision 127.0.0.1:$vb --vision 127.0.0.1:$vy --commands 127.0.0.1:$c \
    --referee --referee-to 127.0.0.1:$r --placement 127.0.0.1:$p "$@" >"$out/$tag.serve.txt" 2>&1 &
  local s=$!
  sleep 0.3
  $py $client --vision $vb --commands $c --team blue --out /dev/null --idle 2 --max-wall 3600 \
    2>"$out/$tag.blue.txt" &
  local b=$!
  $py $client --vision $vy --commands $c --team yellow --out /dev/null --idle 2 --max-wall 3600 \
    2>"$out/$tag.yellow.txt" &
  local y=$!
  pids=($s $b $y)
  wait $s; wait $b || true; wait $y || true
  pids=()
  echo "$tag: $(tail -n 1 "$out/$tag.serve.txt")"
}

# $1 tag, then serve's extra flags; two soty-play hosts (R with the shipped model).
host_pair() {
  local tag=$1; shift
  local vr=$port vo=$((port + 1)) c=$((port + 2)) rr=$((port + 3)) ro=$((port + 4)) p=$((port + 5))
  port=$((port + 6))
  "$bin/soty-play" host --vision 127.0.0.1:$vr --commands 127.0.0.1:$c --team blue --defend=-x \
    --model models/default.h5 --referee 127.0.0.1:$rr --placement 127.0.0.1:$p \
    --stats-json "$out/$tag.r.json" >"$out/$tag.r.txt" 2>&1 &
  local r=$!
  "$bin/soty-play" host --vision 127.0.0.1:$vo --commands 127.0.0.1:$c --team yellow --defend=+x \
    --referee 127.0.0.1:$ro --placement 127.0.0.1:$p --stats-json "$out/$tag.o.json" \
    >"$out/$tag.o.txt" 2>&1 &
  local o=$!
  pids=($r $o)
  sleep 0.5
  "$bin/soty-play" serve --vision 127.0.0.1:$vr --vision 127.0.0.1:$vo --commands 127.0.0.1:$c \
    --referee --referee-to 127.0.0.1:$rr --referee-to 127.0.0.1:$ro --placement 127.0.0.1:$p \
    "$@" >"$out/$tag.serve.txt" 2>&1
  kill -TERM $r $o; wait $r || true; wait $o || true
  pids=()
  echo "$tag: $(tail -n 1 "$out/$tag.serve.txt")"
}

echo "== 1. --speed 10, one minute of game time"
python_pair speed10-python --speed 10 --lockstep --minutes 1 --placement-time 0 --stop-time 0
host_pair speed10-hosts --speed 10 --minutes 1 --placement-time 0 --stop-time 0
echo "== 2. --speed max --lockstep, $games games of $minutes min (league stoppage times)"
host_pair max-hosts --speed max --lockstep --games "$games" --minutes "$minutes"
python_pair max-python --speed max --lockstep --games "$games" --minutes "$minutes"
/usr/bin/python3 - "$out" <<'EOF'
import json, sys, glob, os
out = sys.argv[1]
for tag in ["speed10-python", "speed10-hosts", "max-hosts", "max-python"]:
    lines = [l for l in open(os.path.join(out, tag + ".serve.txt")) if l.startswith("{")]
    s = json.loads(lines[-1])
    g = len(s["games"])
    print("%-15s game %7.1f s in %6.2f s wall (%5.1fx real time), %d game(s), %.3f games per "
          "wall second, lockstep timeouts %d" % (tag, s["game_seconds"], s["wall_seconds"],
          s["game_seconds"] / s["wall_seconds"], g, g / s["wall_seconds"],
          s["lockstep_timeouts"]))
EOF
