#!/usr/bin/python3
"""Can R win the race to a point on the ball's way? (issue 13, research/README.md section 10)

  block_race.py TURN BALL_SPEED CLEARANCE GAME.h5...

At every start of the teacher's block labels beside each log (GAME.labels.h5, `soty-label
auto`), whether some point on the line from the ball to R's goal centre, 0.07 m goalwards of
the ball or more and 0.03 m short of the goal centre at least, is one R reaches before the
ball: R from rest at 1.25 m/s^2 up to 0.6 m/s (vss3v3's robot at level 7) plus TURN seconds,
by a straight way passing the ball at least CLEARANCE metres off; the ball coming along the
line at its speed towards the goal over the last 1/6 s but at least BALL_SPEED m/s. Prints the
share of starts with such a point and O's goals within 3 s in each part. Debian's python.
"""
import sys

import numpy as np

import soty  # python/soty: PYTHONPATH=build/python, or installed by cmake --install

from intervention_outcomes import frame_of_r, seg_distance

VMAX, ACC = 0.6, 1.25


def t_run(d):
    d0 = VMAX ** 2 / (2 * ACC)
    return np.sqrt(2 * d / ACC) if d < d0 else (d - d0) / VMAX + VMAX / ACC


def main(argv):
    if len(argv) < 4:
        print(__doc__)
        return 2
    turn, floor, clear = (float(x) for x in argv[:3])
    rows = []
    for p in argv[3:]:
        f = soty.open_log(p)
        b, r, _, half = frame_of_r(f)
        t, ev = f.time, f.events
        lab = soty.open_labels(f.labels_path, f)
        st, cl = lab.start, lab.cls
        per = float(t[1] - t[0])
        goal = np.array([-half, 0.0])
        kick = np.sort(ev["frame"][ev["kind"] == soty.EVENT_KINDS["kickoff"]])
        g = ev[ev["kind"] == soty.EVENT_KINDS["goal"]]
        gf, gt = g["frame"], g["team"]
        w = int(round(1 / 6 / per))
        for a, c in zip(st, cl):
            if int(c) != soty.CLASSES["block"] or a < w:
                continue
            v = (b[a] - b[a - w]) / (w * per)
            d = goal - b[a]
            dist = np.linalg.norm(d)
            u = d / dist
            tow = max(float(np.dot(v, u)), floor)
            ok = False
            for s in np.arange(0.07, dist - 0.03, 0.01):
                q = b[a] + u * s
                if seg_distance(b[a], r[a], q) < clear and np.linalg.norm(r[a] - q) > 0.03:
                    continue
                if t_run(np.linalg.norm(q - r[a])) + turn <= s / tow:
                    ok = True
                    break
            nxt = kick[kick > a]
            end = min(a + int(round(3 / per)), int(nxt[0]) if len(nxt) else len(t))
            rows.append((ok, int(((gf >= a) & (gf <= end) & (gt == 1)).any())))
    x = np.array(rows, float)
    won = x[:, 0] == 1
    print(f"{len(x)} block starts; R wins the race to a point on the ball's way: "
          f"{100 * won.mean():.1f} %")
    print(f"O scores within 3 s: {100 * x[won, 1].mean() if won.any() else 0:.0f} per 100 then, "
          f"{100 * x[~won, 1].mean():.0f} otherwise")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
