#!/usr/bin/python3
"""Where R's interventions leave the ball (issue 13, research/README.md; Debian's /usr/bin/python3).

  intervention_outcomes.py [--within S] GAME.h5...

Logs of R (robot 0, team 0) against O (the other robot), recorded with `soty-play match
--record`. For every start of sweep_ball (4) and block (6) in R's action column (and, for
comparison, of shoot, intercept and position_to_shoot), until the action ends (at most S
seconds, default 2; never across a kick-off):
  - how long it ran, R's peak speed and the ball's peak speed during it;
  - which robot touched the ball first after the start and last before the end (a robot
    "touches" when its centre is within 0.065 m of the ball's: half the robot side plus the
    ball's radius plus a few millimetres);
  - how far the ball moved away from R's goal centre by the action's end and 1 s after it
    (metres, positive = away);
  - who is nearer the ball 0.5 s after the end, and the goals within 3 s of the start.
Positions in R's frame (R's goal at -x), taken from the log's `team_sides`.

  intervention_outcomes.py danger GAME.h5...

The counterfactual: at every start of one of the teacher's intervals beside each log
(GAME.labels.h5, `soty-label auto`: the danger the teacher marks, whatever R then did), the
goals within 3 s and R's actions over the interval; on logs of the control (no
intervention) and of the teacher live alike, so the same situations compare. Also the share
of block starts with R goal-side (nearer its goal centre than the ball by 0.05 m, BlockReady's
block_goal_side) and O's goal rate in each part.

  intervention_outcomes.py against GAME.h5...

O's goals: R's action 1.5, 1, 0.5 and 1/6 s before each, whether R's centre was within 0.06 m
of the ball's way into the goal (the segment from the ball to where it crossed the goal line)
1, 0.5 and 1/6 s before, and the ball's speed over the last 1/6 s.
  intervention_outcomes.py arrivals GAME.h5...

What happens once a block has got R into the ball's way: the first frame of each run of R's
block action where R is goal-side (nearer its goal centre than the ball by 0.05 m) and its
centre within 0.06 m of the segment from the ball to R's goal centre. From there: O's goals
within 3 s, R's mean speed over the next 0.5 s, how far R and the ball move towards R's goal
over the next 1 s (positive = goalwards: R pushed back), who touches the ball first, and R's
action 0.5 s later.

  intervention_outcomes.py before GAME.h5...

O's goals and the play before them (needs GAME.labels.h5 beside each log): the share of O's
goals with one of the teacher's labels within 3 s before, the share of frames R is not held
(live play), and 3, 2, 1 and 0.5 s before each goal the ball's distance from R's goal centre,
whether R is goal-side (nearer its goal centre than the ball by 0.05 m), D_BR, D_BO and
whether R is nearer the ball than O.

  intervention_outcomes.py beside GAME.h5...

The room for a sweep from beside the ball (research/README.md section 14): at O's goals (1.5, 1, 0.5 and
1/6 s before, and at any frame from 1.5 to 1/6 s before) and at the starts of the teacher's
labels (GAME.labels.h5, `soty-label auto`) and over their frames, where R stands: "lined up"
(SweepAngle, the angle at the ball between R's goal centre -> ball and R -> ball, at most 0.8
rad and R at most 0.03 m upfield of the ball: SweepReady), "beside" (the angle in (0.8, 1.8]
rad and R within 0.3 m of the ball), and of those beside, "clear" when the ray from the ball
along R -> ball does not cross R's goal line within the mouth widened by 0.04 m (a run
through the ball would not push it at the goal).
"""
import sys

import numpy as np

import soty  # python/soty: PYTHONPATH=build/python, or installed by cmake --install

A, K, C = soty.ACTIONS, soty.EVENT_KINDS, soty.CLASSES
SWEEP, BLOCK = A["sweep_ball"], A["block"]
GOAL, KICKOFF = K["goal"], K["kickoff"]
NAMES = {A["shoot"]: "shoot", A["intercept_ball"]: "intercept", A["position_to_shoot"]: "position",
         SWEEP: "sweep_ball", BLOCK: "block"}
TOUCH = 0.065  # metres centre to centre


def first_touch(d_r, d_o):
    """0 = R, 1 = O, -1 = nobody; both within reach on the same frame counts as O's."""
    for a, b in zip(d_r, d_o):
        if b <= TOUCH:
            return 1
        if a <= TOUCH:
            return 0
    return -1


def frame_of_r(f):
    """ball, R, O positions in R's frame and the half length (the ball's farthest x when the
    log does not say its field's length), from a soty.GameLog."""
    m = 1.0 if float(f.team_sides[0]) < 0 else -1.0
    team = f.robot_team
    rob = f.robots
    o_idx = int(np.flatnonzero(team != team[0])[0])
    ball = f.ball * m
    if "field_length" in f.attrs:
        half = float(f.attrs["field_length"]) / 2
    else:
        half = float(np.max(np.abs(ball[:, 0])))
    return ball, rob[:, 0, :2] * m, rob[:, o_idx, :2] * m, half


class Log:
    """One game log in R's frame: t (s), act (R's action column), ev (events), b, r, o (ball,
    R, O positions), half (the half length), gw (the goal width, 0.40 m when not recorded);
    with labels=True also the teacher's intervals beside it (GAME.labels.h5): st, en, cl."""


def read_log(path, labels=False):
    log = Log()
    f = soty.open_log(path)
    log.t = f.time
    log.act = f.action[:, 0]
    log.ev = f.events
    log.b, log.r, log.o, log.half = frame_of_r(f)
    log.gw = float(f.attrs.get("field_goal_width", 0.40))
    if labels:
        lab = soty.open_labels(f.labels_path, f)
        log.st, log.en, log.cl = lab.start, lab.end, lab.cls
    return log


def seg_distance(p, a, b):
    ab = b - a
    t = np.clip(np.dot(p - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * ab)))


def against(paths):
    acts = [[], [], [], []]
    in_way = [[], [], []]
    speed = []
    for p in paths:
        lg = read_log(p)
        t, act, ev, b, r, half = lg.t, lg.act, lg.ev, lg.b, lg.r, lg.half
        fps = 1.0 / float(t[1] - t[0])
        for e in ev[(ev["kind"] == GOAL) & (ev["team"] == 1)]:
            g = int(e["frame"])
            back = [int(round(x * fps)) for x in (1.5, 1.0, 0.5, 1 / 6)]
            if g - back[0] < 0:
                continue
            for j, k in enumerate(back):
                acts[j].append(int(act[g - k]))
            mouth = np.array([-half, b[g, 1]])
            for j, k in enumerate(back[1:]):
                in_way[j].append(seg_distance(r[g - k], b[g - k], mouth) < 0.06)
            speed.append(float(np.linalg.norm(b[g] - b[g - back[3]])) / (1 / 6))
    n = len(speed)
    print(f"{len(paths)} games, {n} goals of O")
    for j, when in enumerate(("1.5 s", "1 s", "0.5 s", "1/6 s")):
        a = np.array(acts[j])
        share = ", ".join(f"{NAMES.get(int(k), str(int(k)))} {100 * (a == k).mean():.0f} %"
                          for k in np.unique(a))
        print(f"R's action {when} before: {share}")
    print("R in the ball's way 1 / 0.5 / 1/6 s before: " +
          " / ".join(f"{100 * np.mean(w):.1f} %" for w in in_way) +
          f"; the ball's speed over the last 1/6 s {np.mean(speed):.2f} m/s")
    return 0


def danger(paths):
    out = {C["sweep_ball"]: [0, 0, 0, 0], C["block"]: [0, 0, 0, 0]}  # starts, O scores, R scores, frames R intervened
    frames = {C["sweep_ball"]: 0, C["block"]: 0}
    side = [[0, 0], [0, 0]]  # block starts [R not goal-side, goal-side]: [starts, O scores]
    for p in paths:
        lg = read_log(p, labels=True)
        t, act, ev, b, r, half = lg.t, lg.act, lg.ev, lg.b, lg.r, lg.half
        st, en, cl = lg.st, lg.en, lg.cl
        period = float(t[1] - t[0])
        kick = np.sort(ev["frame"][ev["kind"] == KICKOFF])
        g = ev[ev["kind"] == GOAL]
        gf, gt = g["frame"], g["team"]
        for a, e, c in zip(st, en, cl):
            c = int(c)
            if c not in out:
                continue
            nxt = kick[kick > a]
            end = min(a + int(round(3.0 / period)), int(nxt[0]) if len(nxt) else len(act))
            m = (gf >= a) & (gf <= end)
            out[c][0] += 1
            out[c][1] += int((m & (gt == 1)).any())
            out[c][2] += int((m & (gt == 0)).any())
            out[c][3] += int(np.isin(act[a:e + 1], (SWEEP, BLOCK)).sum())
            frames[c] += int(e - a + 1)
            if c == C["block"]:
                goal = np.array([-half, 0.0])
                gs = int(np.linalg.norm(r[a] - goal) < np.linalg.norm(b[a] - goal) - 0.05)
                side[gs][0] += 1
                side[gs][1] += int((m & (gt == 1)).any())
    n = len(paths)
    print(f"{n} games; at the starts of the teacher's labels:")
    print("| label | starts a game | O scores within 3 s (per 100) | R scores (per 100) | "
          "frames R sweeps or blocks (%) |")
    print("|---|---|---|---|---|")
    for c, name in ((C["sweep_ball"], "sweep_ball"), (C["block"], "block")):
        k = max(out[c][0], 1)
        print(f"| {name} | {out[c][0] / n:.1f} | {100 * out[c][1] / k:.1f} | "
              f"{100 * out[c][2] / k:.1f} | {100 * out[c][3] / max(frames[c], 1):.0f} |")
    k = max(side[0][0] + side[1][0], 1)
    print(f"block starts with R goal-side: {100 * side[1][0] / k:.1f} %; O scores within 3 s "
          f"{100 * side[1][1] / max(side[1][0], 1):.0f} per 100 then, "
          f"{100 * side[0][1] / max(side[0][0], 1):.0f} otherwise")
    return 0


def arrivals(paths):
    rows = []
    for p in paths:
        lg = read_log(p)
        t, act, ev, b, r, o, half = lg.t, lg.act, lg.ev, lg.b, lg.r, lg.o, lg.half
        period = float(t[1] - t[0])
        goal = np.array([-half, 0.0])
        kick = np.sort(ev["frame"][ev["kind"] == KICKOFF])
        g = ev[ev["kind"] == GOAL]
        gf, gt = g["frame"], g["team"]
        n = len(act)
        d_rg = np.linalg.norm(r - goal, axis=1)
        d_bg = np.linalg.norm(b - goal, axis=1)
        d_r = np.linalg.norm(r - b, axis=1)
        d_o = np.linalg.norm(o - b, axis=1)
        i = 0
        while i < n:
            if act[i] != BLOCK:
                i += 1
                continue
            j = i
            while j + 1 < n and act[j + 1] == BLOCK:
                j += 1
            for k in range(i, j + 1):
                if d_rg[k] < d_bg[k] - 0.05 and seg_distance(r[k], b[k], goal) < 0.06:
                    nxt = kick[kick > k]
                    stop = int(nxt[0]) if len(nxt) else n
                    s1 = min(k + int(round(1.0 / period)), stop - 1)
                    h = min(k + int(round(0.5 / period)), stop - 1)
                    g3 = min(k + int(round(3.0 / period)), stop)
                    mm = (gf >= k) & (gf <= g3)
                    v = np.linalg.norm(np.diff(r[k:h + 1], axis=0), axis=1).sum() / max(
                        (h - k) * period, period)
                    rows.append((int((mm & (gt == 1)).any()), v, d_rg[k] - d_rg[s1],
                                 d_bg[k] - d_bg[s1],
                                 first_touch(d_r[k:s1 + 1], d_o[k:s1 + 1]), int(act[h]),
                                 d_o[k], d_bg[k]))
                    break
            i = j + 1
    a = np.array(rows) if rows else np.zeros((0, 8))
    k = max(len(rows), 1)
    print(f"{len(paths)} games, {len(rows)} blocks that got R into the ball's way "
          f"({len(rows) / len(paths):.2f} a game)")
    if not rows:
        return 0
    print(f"O scores within 3 s: {100 * a[:, 0].mean():.1f} per 100; R's mean speed over the "
          f"next 0.5 s {a[:, 1].mean():.2f} m/s (below 0.1 m/s: {100 * (a[:, 1] < 0.1).mean():.0f} %)")
    print(f"over the next 1 s R moves {a[:, 2].mean():+.3f} m goalwards, the ball {a[:, 3].mean():+.3f} m;"
          f" R pushed back > 0.05 m in {100 * (a[:, 2] > 0.05).mean():.0f} %")
    print(f"first touch R / O / none: {100 * (a[:, 4] == 0).mean():.0f} / "
          f"{100 * (a[:, 4] == 1).mean():.0f} / {100 * (a[:, 4] == -1).mean():.0f} %; at arrival "
          f"D_BO {a[:, 6].mean():.2f} m, ball {a[:, 7].mean():.2f} m from R's goal")
    acts = a[:, 5]
    print("R's action 0.5 s later: " + ", ".join(
        f"{NAMES.get(int(x), str(int(x)))} {100 * (acts == x).mean():.0f} %" for x in np.unique(acts)))
    goals = a[a[:, 0] == 1]
    if len(goals):
        print(f"when O scores: R's speed {goals[:, 1].mean():.2f} m/s, R moves {goals[:, 2].mean():+.3f} m "
              f"goalwards, first touch O {100 * (goals[:, 4] == 1).mean():.0f} %")
    return 0


def before(paths):
    rows, n, labelled, live, total = [], 0, 0, 0, 0
    secs = (3.0, 2.0, 1.0, 0.5)
    for p in paths:
        lg = read_log(p, labels=True)
        t, act, ev, b, r, o, half = lg.t, lg.act, lg.ev, lg.b, lg.r, lg.o, lg.half
        st, en, cl = lg.st, lg.en, lg.cl
        fps = 1.0 / float(t[1] - t[0])
        goal = np.array([-half, 0.0])
        total += len(act)
        live += int((act != A["stop"]).sum())
        for e in ev[(ev["kind"] == GOAL) & (ev["team"] == 1)]:
            g = int(e["frame"])
            n += 1
            labelled += int(((en >= g - 3 * fps) & (st <= g) & (cl != C["none"])).any())
            for k, sec in enumerate(secs):
                i = g - int(round(sec * fps))
                if i < 0:
                    continue
                d_rg, d_bg = np.linalg.norm(r[i] - goal), np.linalg.norm(b[i] - goal)
                rows.append((k, d_bg, d_rg < d_bg - 0.05, np.linalg.norm(r[i] - b[i]),
                             np.linalg.norm(o[i] - b[i])))
    a = np.array(rows) if rows else np.zeros((0, 5))
    print(f"{len(paths)} games, {n} goals of O; a teacher's label within 3 s before "
          f"{100 * labelled / max(n, 1):.0f} %; R not held in {100 * live / max(total, 1):.1f} % "
          f"of the frames")
    for k, sec in enumerate(secs):
        m = a[a[:, 0] == k]
        if not len(m):
            continue
        print(f"{sec:g} s before: ball {np.median(m[:, 1]):.2f} m from R's goal (median), R "
              f"goal-side {100 * m[:, 2].mean():.0f} %, D_BR {np.median(m[:, 3]):.2f} m, D_BO "
              f"{np.median(m[:, 4]):.2f} m, R nearer the ball {100 * (m[:, 3] < m[:, 4]).mean():.0f} %")
    return 0


def sweep_angle(b, r, half):
    """SweepAngle in R's frame, per frame (arrays of shape (n, 2))."""
    away = b - np.array([-half, 0.0])
    line = b - r
    a = np.arctan2(line[:, 1], line[:, 0]) - np.arctan2(away[:, 1], away[:, 0])
    return np.abs((a + np.pi) % (2 * np.pi) - np.pi)


def run_clear(b, r, half, mouth):
    """True where the ray from the ball along R -> ball misses R's mouth (|y| <= mouth)."""
    u = b - r
    n = np.maximum(np.linalg.norm(u, axis=1), 1e-9)
    ux, uy = u[:, 0] / n, u[:, 1] / n
    goalwards = ux < -1e-6
    t = np.where(goalwards, (-half - b[:, 0]) / np.where(goalwards, ux, -1.0), 0.0)
    y = b[:, 1] + uy * t
    return ~(goalwards & (np.abs(y) <= mouth))


def beside(paths):
    kinds = ("lined up", "beside", "beside, clear")
    at_goal = {k: [[], [], [], []] for k in kinds}
    any_goal = {k: [] for k in kinds}
    lab = {c: {"n": 0, "o": {k: [0, 0] for k in kinds}, "frames": 0,
               "ff": {k: 0 for k in kinds}, "anyf": {k: 0 for k in kinds}} for c in (C["sweep_ball"], C["block"])}
    for p in paths:
        lg = read_log(p, labels=True)
        t, ev, b, r, half, gw = lg.t, lg.ev, lg.b, lg.r, lg.half, lg.gw
        st, en, cl = lg.st, lg.en, lg.cl
        fps = 1.0 / float(t[1] - t[0])
        mouth = 0.5 * gw + 0.04
        ang = sweep_angle(b, r, half)
        d_r = np.linalg.norm(b - r, axis=1)
        lined = (ang <= 0.8) & (r[:, 0] <= b[:, 0] + 0.03)
        side = (ang > 0.8) & (ang <= 1.8) & (d_r <= 0.3)
        clear = side & run_clear(b, r, half, mouth)
        masks = {"lined up": lined, "beside": side, "beside, clear": clear}
        for e in ev[(ev["kind"] == GOAL) & (ev["team"] == 1)]:
            g = int(e["frame"])
            back = [int(round(x * fps)) for x in (1.5, 1.0, 0.5, 1 / 6)]
            if g - back[0] < 0:
                continue
            for k in kinds:
                for j, q in enumerate(back):
                    at_goal[k][j].append(bool(masks[k][g - q]))
                any_goal[k].append(bool(masks[k][g - back[0]:g - back[3] + 1].any()))
        kick = np.sort(ev["frame"][ev["kind"] == KICKOFF])
        gl = ev[ev["kind"] == GOAL]
        for a, e, c in zip(st, en, cl):
            c = int(c)
            if c not in lab:
                continue
            a, e = int(a), int(e)
            nxt = kick[kick > a]
            end = min(a + int(round(3.0 * fps)), int(nxt[0]) if len(nxt) else len(b))
            o_goal = bool(((gl["frame"] >= a) & (gl["frame"] <= end) & (gl["team"] == 1)).any())
            L = lab[c]
            L["n"] += 1
            L["frames"] += e - a + 1
            for k in kinds:
                if masks[k][a]:
                    L["o"][k][0] += 1
                    L["o"][k][1] += int(o_goal)
                L["ff"][k] += int(masks[k][a:e + 1].sum())
                L["anyf"][k] += int(masks[k][a:e + 1].any())
    n = len(any_goal["beside"])
    print(f"{len(paths)} games, {n} goals of O; R's place (share of the goals):")
    print("| R | 1.5 s before | 1 s | 0.5 s | 1/6 s | any frame 1.5 to 1/6 s before |")
    print("|---|---|---|---|---|---|")
    for k in kinds:
        cells = " | ".join(f"{100 * np.mean(at_goal[k][j]):.1f} %" for j in range(4))
        print(f"| {k} | {cells} | {100 * np.mean(any_goal[k]):.1f} % |")
    for c, name in ((C["sweep_ball"], "sweep_ball"), (C["block"], "block")):
        L = lab[c]
        m = max(L["n"], 1)
        print(f"{name} labels: {L['n']} ({L['n'] / len(paths):.1f} a game), {L['frames']} frames")
        for k in kinds:
            s0, s1 = L["o"][k]
            print(f"  {k}: at the start {100 * s0 / m:.1f} % (O scores within 3 s after "
                  f"{100 * s1 / max(s0, 1):.0f} per 100 of those), in any frame "
                  f"{100 * L['anyf'][k] / m:.1f} %, of the frames {100 * L['ff'][k] / max(L['frames'], 1):.1f} %")
    return 0


def main(argv):
    if argv and argv[0] == "danger":
        return danger(argv[1:])
    if argv and argv[0] == "against":
        return against(argv[1:])
    if argv and argv[0] == "arrivals":
        return arrivals(argv[1:])
    if argv and argv[0] == "before":
        return before(argv[1:])
    if argv and argv[0] == "beside":
        return beside(argv[1:])
    within = 2.0
    if argv and argv[0] == "--within":
        within = float(argv[1])
        argv = argv[2:]
    if not argv:
        print(__doc__)
        return 2
    rows = {a: [] for a in NAMES}
    for p in argv:
        lg = read_log(p)
        t, act, ev, ball, r, o, half = lg.t, lg.act, lg.ev, lg.b, lg.r, lg.o, lg.half
        period = float(t[1] - t[0])
        goal = np.array([-half, 0.0])
        kick = np.sort(ev["frame"][ev["kind"] == KICKOFF])
        g = ev[ev["kind"] == GOAL]
        gf, gt = g["frame"], g["team"]
        d_r = np.linalg.norm(r - ball, axis=1)
        d_o = np.linalg.norm(o - ball, axis=1)
        d_g = np.linalg.norm(ball - goal, axis=1)
        v_r = np.r_[0.0, np.linalg.norm(np.diff(r, axis=0), axis=1) / period]
        v_b = np.r_[0.0, np.linalg.norm(np.diff(ball, axis=0), axis=1) / period]
        w = int(round(within / period))
        n = len(act)
        begin = np.flatnonzero(np.diff(act.astype(np.int16)) != 0) + 1
        for i in begin:
            a = int(act[i])
            if a not in NAMES:
                continue
            nxt = kick[kick > i]
            stop = int(nxt[0]) if len(nxt) else n
            e = i
            while e + 1 < min(stop, i + w, n) and act[e + 1] == a:
                e += 1
            after = min(e + int(round(1.0 / period)), stop - 1, n - 1)
            half_s = min(e + int(round(0.5 / period)), stop - 1, n - 1)
            lst = -1
            for k in range(e, i - 1, -1):
                if d_o[k] <= TOUCH or d_r[k] <= TOUCH:
                    lst = 1 if d_o[k] <= d_r[k] else 0
                    break
            g3 = min(i + int(round(3.0 / period)), stop)
            mm = (gf >= i) & (gf <= g3)
            rows[a].append((
                (e - i + 1) * period,
                float(v_r[i:e + 1].max()),
                float(v_b[i + 1:e + 1].max()) if e > i else 0.0,
                first_touch(d_r[i:e + 1], d_o[i:e + 1]),
                lst,
                float(d_g[e] - d_g[i]),
                float(d_g[after] - d_g[i]),
                1 if d_o[half_s] < d_r[half_s] else 0,
                int((mm & (gt == 1)).any()),
                int((mm & (gt == 0)).any()),
                float(ball[i, 0]),
            ))
    ng = len(argv)
    print(f"{ng} games; touch = centre within {TOUCH} m of the ball's")
    print("| R's action | starts a game | mean s | R peak m/s | ball peak m/s | first touch R / O / none (%) "
          "| last touch R / O (%) | ball away from R's goal at end / +1 s (m) | O nearer 0.5 s after (%) "
          "| O scores / R scores within 3 s (per 100) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for a, name in NAMES.items():
        x = rows[a]
        if not x:
            continue
        arr = np.array(x)
        k = len(x)
        ft = arr[:, 3]
        lt = arr[:, 4]
        print(f"| {name} | {k / ng:.1f} | {arr[:, 0].mean():.2f} | {arr[:, 1].mean():.2f} | "
              f"{arr[:, 2].mean():.2f} | {100 * (ft == 0).mean():.0f} / {100 * (ft == 1).mean():.0f} / "
              f"{100 * (ft == -1).mean():.0f} | {100 * (lt == 0).mean():.0f} / {100 * (lt == 1).mean():.0f} | "
              f"{arr[:, 5].mean():+.3f} / {arr[:, 6].mean():+.3f} | {100 * arr[:, 7].mean():.0f} | "
              f"{100 * arr[:, 8].mean():.1f} / {100 * arr[:, 9].mean():.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
