#!/usr/bin/python3
"""Issue 13's measurements behind the notebook (research/README.md; Debian's /usr/bin/python3 with
the package soty: PYTHONPATH=build/python).

  intervention_goals.py labels GAME.h5...   # the teacher's labels beside each log: per game,
                                            # intervals and frames of sweep_ball and block
  intervention_goals.py goals [--within S] GAME.h5...
      # logs of R (robot 0, team 0) with an intervention (soty-play match --record): every
      # start of sweep_ball or block in R's action column, and how many of them are
      # followed within S seconds (default 3) by a goal against R or by R's goal; against it,
      # the same counts from every other frame's start of R's internal motive's shoot
      # (1), intercept (2) and position_to_shoot (3) runs, for comparison.
"""
import sys

import numpy as np

import soty  # python/soty: PYTHONPATH=build/python, or installed by cmake --install

A, C = soty.ACTIONS, soty.CLASSES
NAMES = {A["shoot"]: "shoot", A["intercept_ball"]: "intercept", A["position_to_shoot"]: "position",
         A["sweep_ball"]: "sweep_ball", A["stop"]: "stop", A["block"]: "block"}
SWEEP, BLOCK = C["sweep_ball"], C["block"]


def labels(paths):
    tot = {SWEEP: [0, 0], BLOCK: [0, 0]}
    frames = 0
    for p in paths:
        log = soty.open_log(p)
        n = log.num_frames
        frames += n
        lab = soty.open_labels(log.labels_path, log)
        s, e, c = lab.start, lab.end, lab.cls
        row = []
        for k in (SWEEP, BLOCK):
            m = c == k
            tot[k][0] += int(m.sum())
            tot[k][1] += int((e[m] - s[m] + 1).sum())
            row.append(f"{int(m.sum())} intervals / {int((e[m] - s[m] + 1).sum())} frames")
        print(f"{p}: {n} frames; sweep_ball {row[0]}; block {row[1]}")
    g = len(paths)
    print(f"per game ({g} games, {frames / g:.0f} frames each): "
          f"sweep_ball {tot[SWEEP][0] / g:.1f} intervals, {tot[SWEEP][1] / g:.0f} frames "
          f"({100 * tot[SWEEP][1] / frames:.2f} %); block {tot[BLOCK][0] / g:.1f} intervals, "
          f"{tot[BLOCK][1] / g:.0f} frames ({100 * tot[BLOCK][1] / frames:.2f} %)")


def goals(paths, within):
    starts = {a: 0 for a in NAMES}
    against = {a: 0 for a in NAMES}
    scored = {a: 0 for a in NAMES}
    goals_for = goals_against = 0
    for p in paths:
        log = soty.open_log(p)
        t, act, ev = log.time, log.action[:, 0], log.events
        period = float(t[1] - t[0])
        w = int(round(within / period))
        kick = np.sort(ev["frame"][ev["kind"] == soty.EVENT_KINDS["kickoff"]])
        g = ev[ev["kind"] == soty.EVENT_KINDS["goal"]]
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
        if starts[a] == 0 or a == A["stop"]:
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
