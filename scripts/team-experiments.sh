#!/usr/bin/env bash
# The three-a-side measurements of docs/team.md: soty-play match --team-size 3 under each
# condition, one JSON line per run into OUT_DIR/NAME.json, then docs/team.md's table of them
# (Debian's /usr/bin/python3 reads the JSON files).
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
# The table (docs/team.md "Measurements"): means a game with their 95% CIs.
/usr/bin/python3 - "$out" <<'PYEOF'
import json, sys, os
out = sys.argv[1]
print("| condition | games | goal difference R − O [95% CI] | stalls R / O | teammate collisions R / O | conceded ≤ 5 s after a foul R / O | penalty kicks / free kicks a game |")
print("|---|---|---|---|---|---|---|")
rows = [
 ("zone-modified-vs-plain", "R 1-1-1 modified zone vs O 1-1-1 plain zone"),
 ("no-model", "R 1-1-1 modified, no intervention model, vs O 1-1-1 modified"),
 ("model", "R 1-1-1 modified with models/default.h5 (each robot) vs O 1-1-1 modified"),
 ("no-set-plays", "both 1-1-1 modified, no set plays"),
 ("strategy-3-0-0-vs-0.8", "R 3-0-0 vs a fast O (1-1-1, 0.8 m/s)"),
 ("strategy-3-0-0-vs-0.4", "R 3-0-0 vs a slow O (1-1-1, 0.4 m/s)"),
 ("strategy-1-1-1-vs-0.8", "R 1-1-1 vs a fast O (0.8 m/s)"),
 ("strategy-1-1-1-vs-0.4", "R 1-1-1 vs a slow O (0.4 m/s)"),
 ("strategy-0-2-1-vs-0.8", "R 0-2-1 vs a fast O (0.8 m/s)"),
 ("strategy-0-2-1-vs-0.4", "R 0-2-1 vs a slow O (0.4 m/s)"),
]
def s(x): return ("+" if x >= 0 else "−") + f"{abs(x):.2f}"
for f, title in rows:
    d = json.load(open(os.path.join(out, f + ".json")))
    t = d["team"]; n = d["num_games"]
    def c(k, w):
        return " / ".join(f"{t[k][w2]['mean']:.2f} [{t[k][w2]['ci95'][0]:.2f}, {t[k][w2]['ci95'][1]:.2f}]" for w2 in ("R","O"))
    lo, hi = d["ci95"]; r = d["restarts"]
    print(f"| {title} | {n} | {s(d['mean_goal_difference'])} [{s(lo)}, {s(hi)}] | {c('stalls',0)} | {c('teammate_collisions',0)} | {c('conceded_after_foul',0)} | {r['penalty_kick']/n:.2f} / {r['free_kick']/n:.2f} |")
PYEOF
