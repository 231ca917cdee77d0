#!/usr/bin/python3
"""The leverage table of research/leverage_lab.cpp (notebook sections 20-21).

    /usr/bin/python3 research/leverage_table.py L.csv [--games-csv L.csv.games.csv |
        --lab-log LAB.out] [--boot 2000] [--seed 1] [--union sweep,block] [--markdown]

L.csv holds a row per branch (game, frame, candidate, robot, base_for, base_against, for,
against: goals in the branched frame's window, R's and O's); L.csv.games.csv (the lab writes
it beside) a row per game played (game, goals_for, goals_against), games without a goal of O's
included. A goal window is a run of branched frames of one game whose windows hold one of O's
goals, merged when they are at most a stride apart (as research/rollout_leverage.py). A branch
undoes the window's goal when its goal difference R - O in the window is above the recorded
game's. With --before R (the lab's --before R: windows before R's goals) the same for R's goals:
a branch undoes one when R - O is below the recorded game's, and the "leverage" is what the
move costs R there, in R's goals a game. Per candidate c and window w: u(c, w) the share of w's frames whose branch undoes it (a
random moment of the 4 s before the goal), b(c, w) = 1 when any does (the best moment, an
oracle's pick). Leverage, in goals a game, net of the placebo:

    random = mean_w (u(c, w) - u(placebo, w)) x O's goals a game
    best   = mean_w (b(c, w) - b(placebo, w)) x O's goals a game

(section 19's formula), each with its standard error and a 95% percentile interval from a
bootstrap over games (games drawn with replacement, their windows and goals together).
"fires": the share of a forced sweep_ball's or block's branches in which R's robot ran it at all
(R's readiness gates them; the lab's fired column), "-" for moves sent as commands.
--union adds a row for "any of these candidates" at the same frame (section 19's "either").
"""
import argparse
import collections
import csv
import math
import os
import re

import numpy as np


def read_rows(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            if None in r.values() or "" in r.values():
                continue  # a run still writing: its last line is cut
            rows.append(r)
    return rows


def windows_of(rows, stride):
    """{game: [[frame, ...], ...]}: runs of branched frames, merged when <= stride apart."""
    frames = collections.defaultdict(set)
    for r in rows:
        frames[int(r["game"])].add(int(r["frame"]))
    out = {}
    for g, fs in frames.items():
        runs = []
        for f in sorted(fs):
            if runs and f - runs[-1][-1] <= stride:
                runs[-1].append(f)
            else:
                runs.append([f])
        out[g] = runs
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", nargs="+", help="the lab's CSVs (runs of the same games and frames, "
                    "e.g. more candidates, merge: a branch is one per game, frame and candidate)")
    ap.add_argument("--before", choices=("O", "R"), default="O",
                    help="the lab's --before: O's goals (leverage) or R's (what a move costs)")
    ap.add_argument("--games-csv", help="the games' goals (default: CSV.games.csv)")
    ap.add_argument("--lab-log", help="read the games' goals from the lab's output instead")
    ap.add_argument("--stride", type=int, help="the lab's --stride (default: from the frames)")
    ap.add_argument("--boot", type=int, default=2000, help="bootstrap resamples over games")
    ap.add_argument("--seed", type=int, default=1, help="the bootstrap's seed")
    ap.add_argument("--union", default="sweep,block",
                    help="candidates whose union gets a row ('' for none)")
    ap.add_argument("--markdown", action="store_true", help="the table as Markdown")
    ap.add_argument("--reference", default="placebo",
                    help="the candidate every leverage is net of (placebo; or a control of the "
                    "moves' size, e.g. wander)")
    a = ap.parse_args()
    seen, rows = set(), []
    for path in a.csv:
        for r in read_rows(path):
            key = (r["game"], r["frame"], r["candidate"])
            if key not in seen:
                seen.add(key)
                rows.append(r)
    name = " + ".join(a.csv)
    if not rows:
        raise SystemExit(f"{name}: no rows")
    if a.lab_log:  # the lab's output: "game G: R a : b O, ..."
        games = {}
        with open(a.lab_log) as f:
            for line in f:
                m = re.match(r"game (\d+): R (\d+) : (\d+) O", line)
                if m:
                    games[int(m[1])] = (int(m[2]), int(m[3]))
    else:
        # The games every run finished (a run still going has written fewer).
        paths = [a.games_csv] if a.games_csv else [p + ".games.csv" for p in a.csv]
        games = None
        for games_csv in paths:
            if not os.path.exists(games_csv):
                raise SystemExit(f"{games_csv}: missing (the games' goals; give --games-csv)")
            these = {int(r["game"]): (int(r["goals_for"]), int(r["goals_against"]))
                     for r in read_rows(games_csv)}
            games = these if games is None else {g: v for g, v in games.items() if g in these}
    if not games:
        raise SystemExit(f"{name}: no games' goals")
    cands = list(dict.fromkeys(r["candidate"] for r in rows))
    if "placebo" not in cands:
        raise SystemExit(f"{name}: no placebo rows: every leverage is net of the placebo")
    if a.reference not in cands:
        raise SystemExit(f"{name}: no {a.reference} rows (--reference)")
    stride = a.stride
    if stride is None:
        diffs = collections.Counter()
        by_game = collections.defaultdict(set)
        for r in rows:
            by_game[r["game"]].add(int(r["frame"]))
        for fs in by_game.values():
            fs = sorted(fs)
            diffs.update(y - x for x, y in zip(fs, fs[1:]))
        stride = min(diffs) if diffs else 1
    # A game may be cut (a run still writing): keep the games whose goals are known.
    rows = [r for r in rows if int(r["game"]) in games]
    undone = {}  # (game, frame, candidate) -> bool
    robot = collections.defaultdict(collections.Counter)
    fired = collections.defaultdict(list)  # candidate -> [ran the forced class at all]
    for r in rows:
        base = int(r["base_for"]) - int(r["base_against"])
        diff = int(r["for"]) - int(r["against"])
        undone[(int(r["game"]), int(r["frame"]), r["candidate"])] = (
            diff > base if a.before == "O" else diff < base)
        robot[r["candidate"]][r["robot"]] += 1
        if r.get("fired") not in (None, "", "-1"):
            fired[r["candidate"]].append(int(r["fired"]) > 0)
    union = [c for c in a.union.split(",") if c]
    if union and all(c in cands for c in union):
        joined = "|".join(union)
        for (g, f, c) in list(undone):
            if c == union[0]:
                undone[(g, f, joined)] = any(undone.get((g, f, u), False) for u in union)
        cands.append(joined)
    wins = windows_of(rows, stride)
    # Per game: its windows' (u, b) per candidate.
    game_ids = sorted(games)
    n_games = len(game_ids)
    o_goals = np.array([games[g][1 if a.before == "O" else 0] for g in game_ids], dtype=float)
    per_game = {c: [] for c in cands}
    for g in game_ids:
        for c in cands:
            us, bs = [], []
            for run in wins.get(g, []):
                hits = [undone.get((g, f, c), False) for f in run]
                us.append(sum(hits) / len(run))
                bs.append(float(any(hits)))
            per_game[c].append((np.array(us), np.array(bs)))
    n_windows = sum(len(wins.get(g, [])) for g in game_ids)
    rng = np.random.default_rng(a.seed)
    draws = [rng.integers(0, n_games, n_games) for _ in range(a.boot)]

    def leverage(c, idx, which):
        d = np.concatenate([per_game[c][i][which] - per_game[a.reference][i][which] for i in idx])
        if d.size == 0:
            return float("nan")
        return d.mean() * o_goals[idx].mean()

    everything = np.arange(n_games)
    print(f"net of {a.reference}; {name}: {n_games} games, O's goals a game "
          f"{np.mean([games[g][1] for g in game_ids]):.3f}, R's "
          f"{np.mean([games[g][0] for g in game_ids]):.3f}; {n_windows} windows before "
          f"{a.before}'s goals (stride {stride}), {len(rows)} branches")
    head = ("candidate", "robot(s)", "undone: random", "best", "net random", "SE", "95% CI",
            "net best", "SE", "95% CI", "windows", "fires")
    table = []
    for c in cands:
        share_r = np.concatenate([per_game[c][i][0] for i in everything]).mean()
        share_b = np.concatenate([per_game[c][i][1] for i in everything]).mean()
        out = [c, ",".join(f"{k}:{v}" for k, v in sorted(robot[c].items())) if c in robot else "",
               f"{share_r:.3f}", f"{share_b:.3f}"]
        for which in (0, 1):
            point = leverage(c, everything, which)
            boot = np.array([leverage(c, idx, which) for idx in draws])
            boot = boot[np.isfinite(boot)]
            se = boot.std(ddof=1) if boot.size > 1 else float("nan")
            lo, hi = (np.percentile(boot, [2.5, 97.5]) if boot.size else (float("nan"),) * 2)
            out += [f"{point:+.3f}", f"{se:.3f}", f"[{lo:+.3f}, {hi:+.3f}]"]
        out.append(str(n_windows))
        out.append(f"{np.mean(fired[c]):.2f}" if fired.get(c) else "-")
        table.append(out)
    if a.markdown:  # compact: point, its SE and the interval in one cell
        mh = ("candidate", "robot(s)", "undone at a random moment / at the best",
              f"net of {a.reference}, random moment (SE) [95%]", "best moment (SE) [95%]",
              "fires")
        print("| " + " | ".join(mh) + " |")
        print("|" + "---|" * len(mh))
        for r in table:
            print(f"| {r[0].replace('|', ' or ')} | {r[1]} | {r[2]} / {r[3]} | {r[4]} ({r[5]}) {r[6]} | "
                  f"{r[7]} ({r[8]}) {r[9]} | {r[11]} |")
    else:
        widths = [max(len(h), *(len(r[i]) for r in table)) for i, h in enumerate(head)]
        print("  ".join(h.ljust(w) for h, w in zip(head, widths)))
        for row in table:
            print("  ".join(x.ljust(w) for x, w in zip(row, widths)))
    if a.before == "R":
        return
    clear = [r[0] for r in table if r[0] != a.reference and float(r[4]) > 0.3]
    sure = [r[0] for r in table if r[0] != a.reference and float(r[6].split(",")[0][1:]) > 0.3]
    print(f"net of {a.reference}, random-moment leverage above 0.3 goals a game: " + (", ".join(clear) or "none") +
          "; with the 95% CI above 0.3: " + (", ".join(sure) or "none"))


if __name__ == "__main__":
    main()
