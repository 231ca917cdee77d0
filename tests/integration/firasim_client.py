#!/usr/bin/python3
"""A FIRASim-protocol team client written outside soty's code, for the tests of
`soty-play serve` (docs/serve.md). It uses only the documented protocol (the field numbers in
docs/host.md, "Wire formats") and encodes and decodes protobuf's wire format by hand
(scripts/firasim_wire.py, shared with the probe): no protobuf package, no soty code.

It behaves as the league's team codes do: it sends nothing before its first frame (it waits
for vision), may be started before or after serve, and for every Environment datagram that
arrives on 127.0.0.1:VISION sends ONE Packet with a wheel command for each robot of its team
to 127.0.0.1:COMMANDS: a deterministic chaser (turn towards the ball, drive when facing it).
It answers every datagram, copies too: serve's lockstep sends the first frame again until
every client answered it (docs/serve.md), and the same frame gets the same command.

Every frame received is written to --out as one line, a frame's copies once: step, ball x y,
then each robot (colour, id, x, y, orientation), floats as repr (exact). It exits after --idle
seconds without a frame (once frames came), after --frames distinct frames, or after
--max-wall seconds.
"""
import argparse
import math
import os
import socket
import sys
import time

# The hand-written codec is shared with scripts/firasim_probe.py (one codec in one place).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import firasim_wire as wire  # noqa: E402


def encode_packet(yellow, wheels):
    """wheels: list of (id, left rad/s, right rad/s) for the team's robots."""
    return wire.encode_packet(commands=[(i, yellow, left, right) for i, left, right in wheels])


# ---- the team -------------------------------------------------------------------------------

def chase(robot, ball):
    """Wheel speeds (rad/s) turning robot towards the ball and driving when it faces it."""
    angle = math.atan2(ball["y"] - robot["y"], ball["x"] - robot["x"])
    error = math.remainder(angle - robot["orientation"], 2 * math.pi)
    forward = 20.0 * max(0.0, math.cos(error))
    turn = 12.0 * error
    return forward - turn, forward + turn


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--vision", type=int, required=True, help="UDP port on 127.0.0.1")
    p.add_argument("--commands", type=int, required=True, help="serve's --commands port")
    p.add_argument("--team", choices=["blue", "yellow"], required=True)
    p.add_argument("--out", required=True, help="one line per frame received")
    p.add_argument("--idle", type=float, default=2.0, help="seconds without a frame to exit")
    p.add_argument("--frames", type=int, default=0, help="exit after this many frames (0: no)")
    p.add_argument("--max-wall", type=float, default=120.0, help="seconds of wall time at most")
    a = p.parse_args()
    yellow = a.team == "yellow"
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", a.vision))
    to = ("127.0.0.1", a.commands)
    start = time.monotonic()
    last_frame = None
    last_step = None
    frames = 0
    copies = 0
    malformed = 0
    with open(a.out, "w") as out:
        while time.monotonic() - start < a.max_wall:
            now = time.monotonic()
            if last_frame is not None and now - last_frame > a.idle:
                break
            sock.settimeout(0.05)
            try:
                data = sock.recv(65536)
            except socket.timeout:
                continue
            try:
                env = wire.decode_environment(data)
            except ValueError:
                malformed += 1
                continue
            last_frame = time.monotonic()
            mine = env["yellow"] if yellow else env["blue"]
            wheels = []
            if env["ball"] is not None:
                wheels = [(r["id"],) + chase(r, env["ball"]) for r in mine]
            sock.sendto(encode_packet(yellow, wheels or [(0, 0.0, 0.0)]), to)
            if env["step"] == last_step:
                copies += 1  # a copy of the frame before: answered again, logged once
                continue
            last_step = env["step"]
            frames += 1
            b = env["ball"] or {"x": 0.0, "y": 0.0}
            parts = [str(env["step"]), repr(b["x"]), repr(b["y"])]
            for colour in ("blue", "yellow"):
                for r in env[colour]:
                    parts += [colour, str(r["id"]), repr(r["x"]), repr(r["y"]),
                              repr(r["orientation"])]
            out.write(" ".join(parts) + "\n")
            if a.frames and frames >= a.frames:
                break
    print("frames %d copies %d malformed %d" % (frames, copies, malformed), file=sys.stderr)
    return 0 if frames > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
