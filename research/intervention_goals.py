#!/usr/bin/python3
"""Issue 13's measurements behind docs/edge.md (run with Debian's /usr/bin/python3: h5py, numpy).

  intervention_goals.py labels GAME.h5...   # the teacher's labels beside each log: per game,
                                            # intervals and frames of sweep_ball and block
  intervention_goals.py goals [--within S] GAME.h5...
      # logs of R (robot 0, team 0) with an intervention (soty-play match --record): every
      # start of sweep_ball (4) or block (6) in R's action column, and how many of them are
      # followed within S seconds (default 3) by a goal against R or by R's goal; against it,
      # the same counts from every other frame's start of R's internal motive's shoot
      # (1), intercept (2) and position_to_shoot (3) runs, for comparison.
"""
import sys

import h5py
import numpy as np

NAMES = {1: "shoot", 2: "intercept", 3: "position", 4: "sweep_ball", 5: "stop", 6: "block"}


def labels(paths):
    tot = {1: [0, 0], 2: [0, 0]}
    frames = 0
    for p in paths:
        lp = p[:-3] + ".labels.h5"
        with h5py.File(p, "r") as g:
            n = len(g["time"])
            field = g.attrs.get("field_name", g.attrs.get("field", b"?"))
        frames += n
        with h5py.File(lp, "r") as f:
            s, e, c = f["start_frame"][:], f["end_frame"][:], f["class"][:]
        row = []
        for k in (1, 2):
            m = c == k
            tot[k][0] += int(m.sum())
            tot[k][1] += int((e[m] - s[m] + 1).sum())
            row.append(f"{int(m.sum())} intervals / {int((e[m] - s[m] + 1).sum())} frames")
        print(f"{p}: {n} frames; sweep_ball {row[0]}; block {row[1]}")
    g = len(paths)
    print(f"per game ({g} games, {frames / g:.0f} frames each): "
          f"sweep_ball {tot[1][0] / g:.1f} intervals, {tot[1][1] / g:.0f} frames "
          f"({100 * tot[1][1] / frames:.2f} %); block {tot[2][0] / g:.1f} intervals, "
          f"{tot[2][1] / g:.0f} frames ({100 * tot[2][1] / frames:.2f} %)")


def goals(paths, within):
    starts = {a: 0 for a in NAMES}
    against = {a: 0 for a in NAMES}
    scored = {a: 0 for a in NAMES}
    goals_for = goals_against = 0
    for p in paths:
        with h5py.File(p, "r") as f:
            t = f["time"][:]
            act = f["action"][:][:, 0]
            ev = f["events"][:]
        period = float(t[1] - t[0])
        w = int(round(within / period))
        kick = np.sort(ev["frame"][ev["kind"] == 0])
        g = ev[ev["kind"] == 1]
        gf, gt = g["frame"], g["team"]
        goals_for += int((gt == 0).sum())
        goals_against += int((gt == 1).sum())
        begin = np.flatnonzero(np.diff(act.astype(np.int16)) != 0) + 1
        for i in begin:
            a = int(act[i])
            if a not in NAMES:
                continue
            starts[a] += 1
            # the window ends at the next kick-off after i (a goal ends the play)
            nxt = kick[kick > i]
            end = min(i + w, int(nxt[0]) if len(nxt) else len(act))
            m = (gf >= i) & (gf <= end)
            against[a] += int((m & (gt == 1)).any())
            scored[a] += int((m & (gt == 0)).any())
    n = len(paths)
    print(f"{n} games: R {goals_for / n:.2f} : {goals_against / n:.2f} O goals a game")
    print(f"R's action starts and the goals within {within:g} s after them (per 100 starts):")
    print("| action | starts a game | O scores (per 100) | R scores (per 100) |")
    print("|---|---|---|---|")
    for a, name in NAMES.items():
        if starts[a] == 0 or a == 5:
            continue
        print(f"| {name} | {starts[a] / n:.1f} | {100 * against[a] / starts[a]:.1f} | "
              f"{100 * scored[a] / starts[a]:.1f} |")


def main(argv):
    if len(argv) < 2 or argv[0] not in ("labels", "goals"):
        print(__doc__)
        return 2
    if argv[0] == "labels":
        labels(argv[1:])
        return 0
    within = 3.0
    rest = argv[1:]
    if rest[0] == "--within":
        within = float(rest[1])
        rest = rest[2:]
    goals(rest, within)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
