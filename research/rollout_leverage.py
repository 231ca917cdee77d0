#!/usr/bin/python3
"""What the branches of bench/rollout_lab say (research/README.md section 19).

    /usr/bin/python3 research/rollout_leverage.py T.csv [--stride 10]

Per goal window (the branched frames of a game whose 4 s window holds one of O's goals, or one
of R's, runs of them merged when they are at most a stride apart), the share of branches that
undo the goal: at a random frame of the window and at the best one (an oracle). Then, by the
recorded window's goal difference, how often each branch does better and worse than the
recorded game.
"""
import argparse
import collections
import csv
import math


def windows(rows, sign, stride):
    runs, prev = [], None
    for r in rows:
        g, f, b = int(r["game"]), int(r["frame"]), int(r["goals_base"])
        if b * sign > 0:
            if prev and prev[0] == g and f - prev[1] <= stride:
                runs[-1].append(r)
            else:
                runs.append([r])
            prev = (g, f)
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--stride", type=int, default=10, help="the rollout's --stride (frames)")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv)))
    complete = [r for r in rows if None not in r.values()]
    if len(complete) < len(rows):  # a rollout still writing: its last line is cut
        print(f"{a.csv}: {len(rows) - len(complete)} incomplete row(s) left out")
    rows = complete
    if not rows:
        raise SystemExit(f"{a.csv}: no rows")
    actions = ["sweep", "block", "sweep|block"] + (["placebo"] if "goals_placebo" in rows[0] else [])
    games = len({r["game"] for r in rows})
    print(f"{a.csv}: {games} games, {len(rows)} branched frames")
    for sign, who in ((-1, "O"), (1, "R")):
        runs = windows(rows, sign, a.stride)
        if not runs:
            continue
        print(f"{who}'s goal windows: {len(runs)} ({len(runs) / games:.2f} a game)")
        for act in actions:
            def undone(r):
                b = int(r["goals_base"])
                return any((int(r["goals_" + x]) - b) * sign < 0 for x in act.split("|"))
            best = sum(any(undone(r) for r in run) for run in runs) / len(runs)
            mean = sum(sum(undone(r) for r in run) / len(run) for run in runs) / len(runs)
            se = math.sqrt(best * (1 - best) / len(runs))
            print(f"  {act:12s} undone at a random frame {mean:.3f}, at the best frame {best:.3f} (±{se:.3f})")
    print("by the recorded window's goal difference (R - O): share of branches better / worse")
    by = collections.defaultdict(collections.Counter)
    for r in rows:
        b = int(r["goals_base"])
        for act in actions:
            if "|" in act:
                continue
            v = int(r["goals_" + act])
            c = by[(b, act)]
            c["n"] += 1
            c["better"] += v > b
            c["worse"] += v < b
    for (b, act), c in sorted(by.items()):
        print(f"  {b:+d} {act:8s} n {c['n']:6d}  better {c['better'] / c['n']:.3f}  worse {c['worse'] / c['n']:.3f}")


if __name__ == "__main__":
    main()
