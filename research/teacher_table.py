#!/usr/bin/env python3
"""The tables of teacher_lab's CSVs (notebook sections 22-25, research/notebook/sections-22-25.md).

  teacher_table.py OUT [OUT2 ...] [--markdown] [--pool]
                                                       per arm: games, goals, mean R - O with its
                                                       95% CI, the paired difference against the
                                                       arm `control` of the same file (same games);
                                                       --pool: the runs' games as one run (runs of
                                                       other games of the same seed, --first-game;
                                                       a game two runs share must agree);
                                                       --against ARM pairs against ARM instead
  teacher_table.py episodes OUT [...] [--markdown]     per arm and action: episodes a game, their
                                                       mean length, R's and O's goals in the
                                                       horizon after each start, and (with
                                                       --truth runs) the goals after episodes the
                                                       truth rule agreed with (>= 50 % of their
                                                       frames) and after those it did not

OUT is teacher_lab's --out prefix (OUT.games.csv, OUT.episodes.csv). The CI is Student's t at
95 % (as soty-play match's); the paired difference pairs each arm's game i with the control's.
"""
import csv
import math
import os
import sys
from collections import OrderedDict, defaultdict

# Two-sided 95 % t quantiles for small dof; the normal's beyond.
_T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
        9: 2.262, 10: 2.228, 15: 2.131, 20: 2.086, 30: 2.042, 40: 2.021, 60: 2.000,
        120: 1.980}


def t95(dof):
    if dof <= 0:
        return float("nan")
    keys = sorted(_T95)
    for k in keys:
        if dof <= k:
            return _T95[k]
    return 1.960


def mean_ci(xs):
    n = len(xs)
    if n == 0:
        return float("nan"), float("nan"), float("nan")
    m = sum(xs) / n
    if n == 1:
        return m, float("nan"), float("nan")
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    h = t95(n - 1) * sd / math.sqrt(n)
    return m, m - h, m + h


def fmt(m, lo, hi):
    if math.isnan(lo):
        return f"{m:+.2f}"
    return f"{m:+.2f} [{lo:+.2f}, {hi:+.2f}]"


def read_games(prefix):
    arms = OrderedDict()
    with open(prefix + ".games.csv") as f:
        for row in csv.DictReader(f):
            arms.setdefault(row["arm"], {})[int(row["game"])] = row
    return arms


def pooled(prefixes):
    """The arms of several runs as one (their games must not overlap)."""
    out = OrderedDict()
    for prefix in prefixes:
        for arm, games in read_games(prefix).items():
            into = out.setdefault(arm, {})
            for g, row in games.items():
                if g in into and (into[g]["goals_for"], into[g]["goals_against"]) != \
                        (row["goals_for"], row["goals_against"]):
                    sys.exit(f"teacher_table.py --pool: game {g} of arm {arm} differs between runs")
                into[g] = row
    return out


def games_table(prefixes, markdown, pool=False, against="control"):
    lines = [f"| run | rule | games | goals R : O | mean R - O, 95% CI | paired vs {against}, 95% CI | fires a game |",
             "|---|---|---|---|---|---|---|"]
    runs = [("+".join(os.path.basename(p) for p in prefixes), pooled(prefixes))] if pool else \
        [(os.path.basename(p), read_games(p)) for p in prefixes]
    for run, arms in runs:
        control = arms.get(against)
        if control is None:
            sys.exit(f"teacher_table.py: {run} has no arm {against}")
        for arm, games in arms.items():
            keys = sorted(games)
            diff = [int(games[g]["goals_for"]) - int(games[g]["goals_against"]) for g in keys]
            gf = sum(int(games[g]["goals_for"]) for g in keys)
            ga = sum(int(games[g]["goals_against"]) for g in keys)
            fires = sum(int(games[g]["fires"]) for g in keys) / max(1, len(keys))
            paired = [d - (int(control[g]["goals_for"]) - int(control[g]["goals_against"]))
                      for g, d in zip(keys, diff) if g in control]
            p = "0" if arm == against else fmt(*mean_ci(paired))
            lines.append(f"| {run} | {arm} | {len(keys)} | {gf} : {ga} | {fmt(*mean_ci(diff))} | {p} | {fires:.1f} |")
    print("\n".join(lines) if markdown else "\n".join(l.replace("|", " ") for l in lines if "---" not in l))


def episodes_table(prefixes, markdown):
    lines = ["| run | arm | action | episodes a game | mean length (s) | R's goals after | O's goals after | "
             "O's after, truth agreed / not (episodes) |",
             "|---|---|---|---|---|---|---|---|"]
    for prefix in prefixes:
        run = os.path.basename(prefix)
        games = read_games(prefix)
        ngames = {arm: len(g) for arm, g in games.items()}
        rows = defaultdict(list)
        with open(prefix + ".episodes.csv") as f:
            for row in csv.DictReader(f):
                rows[(row["arm"], row["action"])].append(row)
        for (arm, action), eps in rows.items():
            n = ngames.get(arm.split("@")[0], 1)
            length = sum(int(e["frames"]) for e in eps) / len(eps) / 60.0
            gf = sum(int(e["for"]) for e in eps) / len(eps)
            ga = sum(int(e["against"]) for e in eps) / len(eps)
            agree = [e for e in eps if float(e["truth_agree"]) >= 0.5]
            disagree = [e for e in eps if 0 <= float(e["truth_agree"]) < 0.5]
            truth = ""
            if agree or disagree:
                a = sum(int(e["against"]) for e in agree) / max(1, len(agree))
                d = sum(int(e["against"]) for e in disagree) / max(1, len(disagree))
                truth = f"{a:.3f} ({len(agree)}) / {d:.3f} ({len(disagree)})"
            lines.append(f"| {run} | {arm} | {action} | {len(eps) / n:.1f} | {length:.2f} | {gf:.3f} | {ga:.3f} | {truth} |")
    print("\n".join(lines) if markdown else "\n".join(l.replace("|", " ") for l in lines if "---" not in l))


def main(argv):
    markdown = "--markdown" in argv
    pool = "--pool" in argv
    against = "control"
    if "--against" in argv:
        i = argv.index("--against")
        against = argv[i + 1]
        argv = argv[:i] + argv[i + 2:]
    args = [a for a in argv if a not in ("--markdown", "--pool")]
    if not args:
        sys.exit(__doc__)
    if args[0] == "episodes":
        episodes_table(args[1:], markdown)
    else:
        games_table(args, markdown, pool, against)


if __name__ == "__main__":
    main(sys.argv[1:])
