#!/usr/bin/python3
"""The block's danger fired earlier: how often is R ready then? (issue 13, research/README.md section 13)

  early_danger.py GAME.h5...

Logs of R (robot 0, team 0) against O, recorded with `intervention_lab --record` (control
games: nobody intervenes). For each of several block dangers (the teacher's block rule
with the thresholds below, judged in R's frame from the log's positions; O's direction is
its velocity over 0.1 s, its heading when slower than 0.02 m/s), every start of a danger
run (after at least 0.25 s without it, in live play: not from a goal to 0.3 s after the
next kick-off) is taken, and at it:
  - R goal-side: nearer its goal centre than the ball by 0.05 m (BlockReady's goal side);
  - R's straight way to the block point clear of the ball by 0.08 m (block_clearance; the
    block point approximated as R's projection on the goal-centre -> ball line, clamped to
    [0.16 m from the goal centre, 0.12 m short of the ball]);
  - both (the ASM's BlockReady), and O's goals within 3 s of the start.
Also the share of all danger frames with BlockReady. Debian's python.
"""
import sys

import numpy as np

import soty  # python/soty: PYTHONPATH=build/python, or installed by cmake --install

from intervention_outcomes import frame_of_r

# name: (O's reach D_BO, lead (D_BO <= D_BR - lead), danger distance D_BRG, mouth margin,
#        O's angle)
RULES = {
    "default": (0.15, 0.02, 0.60, 0.04, 1.0),
    "reach 0.30": (0.30, 0.02, 0.60, 0.04, 1.0),
    "reach 0.30, lead -0.10": (0.30, -0.10, 0.60, 0.04, 1.0),
    "reach 0.45, lead -0.10": (0.45, -0.10, 0.60, 0.04, 1.0),
    "A: reach 0.45, lead -0.10, danger 0.90": (0.45, -0.10, 0.90, 0.04, 1.0),
    "C: A + mouth 0.20, angle 1.6": (0.45, -0.10, 0.90, 0.20, 1.6),
    "W: reach 0.60, no lead, danger 1.2, any line, any angle": (0.60, -1.0, 1.2, 0.40, 3.1),
}


def seg(p, a, b):
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab),
                                                               1e-12), 0, 1)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=1)


def main(paths):
    acc = {k: [0, 0, 0, 0, 0, 0, 0] for k in RULES}  # starts, gs, clear, ready, O goals, frames, ready frames
    for p in paths:
        f = soty.open_log(p)
        b, r, o, half = frame_of_r(f)
        m = 1.0 if float(f.team_sides[0]) < 0 else -1.0
        team = f.robot_team
        oi = int(np.flatnonzero(team != team[0])[0])
        oh = f.robots[:, oi, 2] + (0.0 if m > 0 else np.pi)
        t = f.time
        ev = f.events
        per = float(t[1] - t[0])
        n = len(t)
        goal = np.array([-half, 0.0])
        w = max(1, int(round(0.1 / per)))
        ov = np.zeros_like(o)
        ov[w:] = (o[w:] - o[:-w]) / (w * per)
        sp = np.linalg.norm(ov, axis=1)
        odir = np.where(sp > 0.02, np.arctan2(ov[:, 1], ov[:, 0]), oh)
        ob = b - o
        th = np.abs((np.arctan2(ob[:, 1], ob[:, 0]) - odir + np.pi) % (2 * np.pi) - np.pi)
        dbo = np.linalg.norm(ob, axis=1)
        dbr = np.linalg.norm(b - r, axis=1)
        dbrg = np.linalg.norm(b - goal, axis=1)
        # where O's line through the ball meets R's goal line (inf when it points away)
        with np.errstate(divide="ignore", invalid="ignore"):
            s = (-half - o[:, 0]) / ob[:, 0]
            yi = o[:, 1] + s * ob[:, 1]
        dirg = np.where((ob[:, 0] < 0) & (s > 0), np.abs(yi), np.inf)
        # live play
        live = np.ones(n, bool)
        kick = np.sort(ev["frame"][ev["kind"] == soty.EVENT_KINDS["kickoff"]])
        g = ev[ev["kind"] == soty.EVENT_KINDS["goal"]]
        gf, gt = g["frame"], g["team"]
        for fr in gf:
            nxt = kick[kick > fr]
            live[fr:(int(nxt[0]) if len(nxt) else n)] = False
        for k in kick:
            live[k:k + int(round(0.3 / per))] = False
        # readiness
        u = (b - goal) / np.maximum(dbrg, 1e-9)[:, None]
        proj = np.einsum("ij,ij->i", r - goal, u)
        hi = np.maximum(dbrg - 0.12, 0.0)
        at = np.clip(proj, np.minimum(0.16, hi), hi)
        q = goal + u * at[:, None]
        gs = np.linalg.norm(r - goal, axis=1) <= dbrg - 0.05
        clear = seg(b, r, q) >= 0.08
        ready = gs & clear
        quiet = int(round(0.25 / per))
        for name, (reach, lead, dd, mm, ang) in RULES.items():
            d = live & (dbo <= reach) & (dbo <= dbr - lead) & (dbrg <= dd) & (th <= ang) & \
                (dirg <= 0.5 * 0.40 + mm)
            a = acc[name]
            a[5] += int(d.sum())
            a[6] += int((d & ready).sum())
            last = -10 ** 9
            for i in np.flatnonzero(d):
                if i - last > quiet:
                    a[0] += 1
                    a[1] += int(gs[i])
                    a[2] += int(clear[i])
                    a[3] += int(ready[i])
                    end = i + int(round(3 / per))
                    a[4] += int(((gf >= i) & (gf <= end) & (gt == 1)).any())
                last = i
    ng = len(paths)
    print(f"{ng} games; at the starts of each block danger:")
    print("| danger | starts a game | R goal-side (%) | way clear (%) | both: BlockReady (%) | "
          "O scores within 3 s (per 100) | danger frames with BlockReady (%) |")
    print("|---|---|---|---|---|---|---|")
    for name, a in acc.items():
        k = max(a[0], 1)
        print(f"| {name} | {a[0] / ng:.1f} | {100 * a[1] / k:.1f} | {100 * a[2] / k:.1f} | "
              f"{100 * a[3] / k:.1f} | {100 * a[4] / k:.1f} | {100 * a[6] / max(a[5], 1):.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
