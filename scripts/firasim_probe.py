#!/usr/bin/python3
"""Measures a FIRASim-protocol simulator from the outside: FIRASim itself or `soty-play serve`.

Only the documented protocol (docs/host.md, "Wire formats"; protobuf encoded by hand in
scripts/firasim_wire.py, so nothing but Python's standard library is needed): Replacement
and wheel Command packets go to --commands, Environment datagrams are read from --vision. It drives blue robot 0 and the ball
the way issue 15 measured FIRASim and prints one JSON object with each figure next to
FIRASim's (docs/simulator.md, "Presets"):

  robot from rest at 40 rad/s: time to 90% of 0.8 m/s, the ramp (m/s^2), the top speed, and the
    command-to-vision delay (where the ramp's line meets zero speed); then wheels 0: the time
    to below 10% of 0.8 m/s
  60 rad/s: the peak speed
  wheels -10/+10 rad/s: the turn rate
  the ball given 1.0 m/s: its speed 0.1 s later and its deceleration from 0.15 s to 1.25 s
  the ball at about 0.75 m/s into a side wall: restitution (speed out over speed in)
  the robot at 0.5 m/s into a still ball: the ball's mean speed 0.05 s to 0.35 s after it moves

Speeds are position differences over two frames (one at the wall bounce) divided by the
frames' `step` times (FIRASim: 16 ms a frame; soty: 16.67, sent in whole ms); a command goes out right after a frame arrives and times count
from that frame. Every other robot (blue 1-2, yellow 0-2) is switched off first (`turnon`
false). With --check the exit code is 1 if a figure is off FIRASim's by more than 15%
(restitution 0.1, delay one frame). Bounded: gives up (exit 3) after --timeout seconds or
when no frame comes for 2 s.

  scripts/firasim_probe.py --vision 127.0.0.1:21300 --commands 127.0.0.1:21302 [--check]
  (FIRASim: --vision 224.0.0.1:10002 --commands 127.0.0.1:20011)
"""
import argparse
import json
import math
import socket
import struct
import sys
import time

import firasim_wire as wire  # scripts/firasim_wire.py, next to this file

WHEEL_RADIUS = 0.02  # m: rad/s times this is m/s

# FIRASim's figures (issue 15) and the tolerance each is held to: (value, kind, tolerance).
FIRASIM = {
    "top_speed_40": (0.80, "rel", 0.15),
    "peak_speed_60": (0.95, "rel", 0.15),
    "t90_from_rest": (0.61, "rel", 0.15),
    "ramp": (1.25, "rel", 0.15),
    "braking_to_10pc": (0.13, "rel", 0.15),
    "turn_rate": (4.7, "rel", 0.15),
    "ball_at_100ms": (0.70, "rel", 0.15),
    "ball_rolling_deceleration": (0.075, "rel", 0.15),
    "wall_restitution": (0.32, "abs", 0.1),
    "push_ball_speed": (0.51, "rel", 0.15),
    "delay": (0.034, "abs", 1.0 / 60.0),
}


def decode_env(buf):
    """The frame of an Environment datagram: time (s, from `step` in ms), ball (x, y) and each
    team's robots {id: (x, y, orientation)}; None if the datagram has no frame."""
    try:
        env = wire.decode_environment(buf)
    except ValueError:
        return None
    frame = {"t": env["step"] / 1000.0, "ball": None, "blue": {}, "yellow": {}}
    if env["ball"] is not None:
        frame["ball"] = (env["ball"]["x"], env["ball"]["y"])
    for team in ("yellow", "blue"):
        for r in env[team]:
            frame[team][r["id"]] = (r["x"], r["y"], r["orientation"])
    return frame


# --- the link ----------------------------------------------------------------------------
class Link:
    def __init__(self, vision, commands, deadline):
        host, port = vision.rsplit(":", 1)
        self.rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.rx.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        if int(host.split(".")[0]) in range(224, 240):
            self.rx.bind(("", int(port)))
            mreq = struct.pack("4s4s", socket.inet_aton(host), socket.inet_aton("0.0.0.0"))
            self.rx.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, mreq)
        else:
            self.rx.bind((host, int(port)))
        self.rx.settimeout(2.0)
        h, p = commands.rsplit(":", 1)
        self.dest = (h, int(p))
        self.tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.deadline = deadline

    def frame(self):
        while True:
            if time.monotonic() > self.deadline:
                raise TimeoutError("probe: --timeout reached")
            try:
                data = self.rx.recv(65536)
            except socket.timeout:
                raise TimeoutError("probe: no vision frame for 2 s")
            f = decode_env(data)
            if f is not None:
                return f

    def fresh(self):
        """The newest frame: drops what queued up while we were busy."""
        self.rx.setblocking(False)
        last = None
        try:
            while True:
                f = decode_env(self.rx.recv(65536))
                last = f or last
        except BlockingIOError:
            pass
        self.rx.settimeout(2.0)
        return last if last is not None else self.frame()

    def send(self, data):
        self.tx.sendto(data, self.dest)


class Probe:
    def __init__(self, link):
        self.link = link

    def wheels(self, left, right):
        self.link.send(wire.encode_packet(commands=[(0, 0, left, right)]))

    def place(self, robot=None, ball=None, others=True):
        robots = []
        if robot is not None:
            robots.append((0, 0, robot[0], robot[1], robot[2], 1))
        if others:  # everyone else out of play, parked along the far wall
            for team, ids in ((0, (1, 2)), (1, (0, 1, 2))):
                for i in ids:
                    robots.append((i, team, -0.6 + 0.2 * (i + 3 * team), 0.6, 0.0, 0))
        self.link.send(wire.encode_packet(commands=[(0, 0, 0.0, 0.0)], ball=ball, robots=robots))

    def settle(self, frames=20):
        for _ in range(frames):
            self.link.frame()

    def record(self, seconds, after=None):
        """Frames for `seconds` of step time; the first is the reference (time 0). `after` is
        sent right after the reference frame arrives."""
        ref = self.link.fresh()
        if after:
            after()
        frames = [ref]
        while frames[-1]["t"] - ref["t"] < seconds:
            f = self.link.frame()
            if f["t"] <= frames[-1]["t"]:
                continue  # a duplicate or an old frame
            frames.append(f)
        return frames


def samples(frames, robot, span=2):
    """(t mid-interval from the reference, vx, vy, speed, turn rate) over each `span` frames
    (two by default: a sender's whole-millisecond steps jitter a single frame's time)."""
    out = []
    t0 = frames[0]["t"]
    for a, b in zip(frames, frames[span:]):
        dt = b["t"] - a["t"]
        if robot:
            pa, pb = a["blue"].get(0), b["blue"].get(0)
            if pa is None or pb is None:
                continue
            turn = math.remainder(pb[2] - pa[2], 2 * math.pi) / dt
        else:
            pa, pb = a["ball"], b["ball"]
            if pa is None or pb is None:
                continue
            turn = 0.0
        vx, vy = (pb[0] - pa[0]) / dt, (pb[1] - pa[1]) / dt
        out.append((0.5 * (a["t"] + b["t"]) - t0, vx, vy, math.hypot(vx, vy), turn))
    return out


def crossing(s, level, up):
    for p, q in zip(s, s[1:]):
        if (q[3] >= level) if up else (q[3] <= level):
            return p[0] + (level - p[3]) / (q[3] - p[3]) * (q[0] - p[0])
    return float("nan")


def fit(points):
    n = len(points)
    st = sum(t for t, _ in points)
    sv = sum(v for _, v in points)
    stt = sum(t * t for t, _ in points)
    stv = sum(t * v for t, v in points)
    b = (n * stv - st * sv) / (n * stt - st * st)
    return (sv - b * st) / n, b


def mean(values):
    values = list(values)
    return sum(values) / len(values) if values else float("nan")


def measure(p):
    r = {}
    p.place(robot=(0.0, 0.0, 0.0), ball=(0.6, 0.55, 0.0, 0.0))
    p.settle(30)
    # Robot from rest at 40 rad/s, then braking.
    p.place(robot=(-0.6, -0.3, 0.0), ball=(0.6, 0.55, 0.0, 0.0), others=False)
    p.settle(20)
    run = samples(p.record(1.0, lambda: p.wheels(40, 40)), True)
    t90 = crossing(run, 0.72, True)
    a, b = fit([(s[0], s[3]) for s in run if 0.1 < s[3] < 0.7])
    r["t90_from_rest"] = t90
    r["ramp"] = b
    r["delay"] = -a / b
    r["top_speed_40"] = mean(s[3] for s in run if t90 + 0.15 <= s[0] <= 1.0)
    brake = samples(p.record(0.5, lambda: p.wheels(0, 0)), True)
    r["braking_to_10pc"] = crossing(brake, 0.08, False)
    # Peak at 60 rad/s.
    p.place(robot=(-0.65, 0.3, 0.0), others=False)
    p.settle(20)
    run = samples(p.record(1.1, lambda: p.wheels(60, 60)), True)
    p.wheels(0, 0)
    r["peak_speed_60"] = mean(s[3] for s in run if 0.9 <= s[0] <= 1.1)
    # Turn on the spot.
    p.settle(20)
    p.place(robot=(0.0, 0.0, 0.0), others=False)
    p.settle(20)
    run = samples(p.record(1.5, lambda: p.wheels(-10, 10)), True)
    p.wheels(0, 0)
    r["turn_rate"] = mean(s[4] for s in run if 0.5 <= s[0] <= 1.5)
    # The ball given 1.0 m/s.
    p.place(robot=(0.5, 0.5, 0.0), ball=(0.6, 0.55, 0.0, 0.0), others=False)
    p.settle(20)
    run = samples(p.record(1.3, lambda: p.place(ball=(-0.6, -0.45, 1.0, 0.0), others=False)), False)
    r["ball_at_100ms"] = mean(s[3] for s in run if 0.09 <= s[0] <= 0.11)
    a, b = fit([(s[0], s[3]) for s in run if 0.15 <= s[0] <= 1.25])
    r["ball_rolling_deceleration"] = -b
    # The ball into the +y side wall.
    p.place(robot=(-0.5, -0.5, 0.0), ball=(0.3, 0.0, 0.0, 0.0), others=False)
    p.settle(20)
    run = samples(p.record(0.8, lambda: p.place(ball=(0.3, 0.40, 0.0, 1.07), others=False)), False,
                  span=1)
    k = next((i for i, s in enumerate(run) if s[2] < 0), None)
    if k is not None and 5 <= k < len(run) - 4:
        vin = mean(run[i][2] for i in range(k - 4, k - 1))
        vout = -mean(run[i][2] for i in range(k + 1, k + 4))
        r["wall_speed_in"], r["wall_speed_out"] = vin, vout
        r["wall_restitution"] = vout / vin
    # The robot at 0.5 m/s into a still ball.
    p.place(robot=(-0.55, 0.2, 0.0), ball=(-0.3, 0.2, 0.0, 0.0), others=False)
    p.settle(20)
    run = samples(p.record(1.5, lambda: p.wheels(25, 25)), False)
    p.wheels(0, 0)
    c = next((s[0] for s in run if s[3] >= 0.02), None)
    if c is not None:
        r["push_ball_speed"] = mean(s[3] for s in run if c + 0.05 <= s[0] <= c + 0.35)
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vision", default="224.0.0.1:10002", help="where Environment arrives")
    ap.add_argument("--commands", default="127.0.0.1:20011", help="where Packets go")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds before giving up")
    ap.add_argument("--check", action="store_true", help="exit 1 if a figure is off FIRASim's")
    ap.add_argument("--json", help="also write the JSON object to this file")
    a = ap.parse_args()
    link = Link(a.vision, a.commands, time.monotonic() + a.timeout)
    try:
        got = measure(Probe(link))
    except TimeoutError as e:
        print(e, file=sys.stderr)
        return 3
    finally:
        link.send(wire.encode_packet(commands=[(0, 0, 0.0, 0.0)]))
    rows, ok = {}, True
    for name, (ref, kind, tol) in FIRASIM.items():
        v = got.get(name)
        good = v is not None and not math.isnan(v) and (
            abs(v - ref) <= tol * ref if kind == "rel" else abs(v - ref) <= tol)
        ok &= good
        rows[name] = {"measured": v, "firasim": ref, "within": good,
                      "tolerance": ("%g%%" % (100 * tol)) if kind == "rel" else tol}
    for extra in ("wall_speed_in", "wall_speed_out"):
        if extra in got:
            rows[extra] = {"measured": got[extra]}
    text = json.dumps({"rows": rows, "all_within": ok}, indent=1, sort_keys=True)
    print(text)
    if a.json:
        with open(a.json, "w") as f:
            f.write(text + "\n")
    return 1 if a.check and not ok else 0


if __name__ == "__main__":
    sys.exit(main())
