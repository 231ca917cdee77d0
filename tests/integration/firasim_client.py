#!/usr/bin/python3
"""A FIRASim-protocol team client written outside soty's code, for the tests of
`soty-play serve` (docs/serve.md). It uses only the documented protocol (the field numbers in
docs/host.md, "Wire formats") and encodes and decodes protobuf's wire format by hand: no
protobuf package, no soty code.

It listens for Environment datagrams on 127.0.0.1:VISION, and for every frame sends ONE Packet
with a wheel command for each robot of its team to 127.0.0.1:COMMANDS: a deterministic chaser
(turn towards the ball, drive when facing it). Before the first frame it sends a stop command
every 3 s ("I am up": serve's lockstep waits for a first packet of each client; start serve
first, so that the first one arrives: a late repeat would count as an answer to a frame).

Every frame received is written to --out as one line: step, ball x y, then each robot
(colour, id, x, y, orientation), floats as repr (exact). It exits after --idle seconds without
a frame (once frames came), after --frames frames, or after --max-wall seconds.
"""
import argparse
import math
import socket
import struct
import sys
import time


# ---- protobuf wire format, by hand --------------------------------------------------------

def read_varint(buf, i):
    shift = 0
    value = 0
    while True:
        if i >= len(buf):
            raise ValueError("truncated varint")
        b = buf[i]
        i += 1
        value |= (b & 0x7F) << shift
        if not b & 0x80:
            return value, i
        shift += 7
        if shift > 63:
            raise ValueError("varint too long")


def fields(buf):
    """Yields (field number, wire type, value) of one message; value is an int for varints,
    a float for 64-bit fields (all of the protocol's 64-bit fields are doubles), bytes for
    length-delimited ones."""
    i = 0
    while i < len(buf):
        key, i = read_varint(buf, i)
        number, wire = key >> 3, key & 7
        if wire == 0:
            value, i = read_varint(buf, i)
        elif wire == 1:
            if i + 8 > len(buf):
                raise ValueError("truncated double")
            value = struct.unpack_from("<d", buf, i)[0]
            i += 8
        elif wire == 2:
            n, i = read_varint(buf, i)
            if i + n > len(buf):
                raise ValueError("truncated field")
            value = bytes(buf[i:i + n])
            i += n
        elif wire == 5:
            value = struct.unpack_from("<f", buf, i)[0]
            i += 4
        else:
            raise ValueError("wire type %d" % wire)
        yield number, wire, value


def decode_ball(buf):
    ball = {"x": 0.0, "y": 0.0}
    for n, _, v in fields(buf):
        if n == 1:
            ball["x"] = v
        elif n == 2:
            ball["y"] = v
    return ball


def decode_robot(buf):
    # Robot: 1 uint32 robot_id, 2 double x, 3 y, 4 orientation, 5 vx, 6 vy, 7 vorientation
    r = {"id": 0, "x": 0.0, "y": 0.0, "orientation": 0.0}
    names = {2: "x", 3: "y", 4: "orientation"}
    for n, _, v in fields(buf):
        if n == 1:
            r["id"] = v
        elif n in names:
            r[names[n]] = v
    return r


def decode_environment(buf):
    # Environment: 1 uint32 step, 2 Frame frame, 3 Field field, 4 goals_blue, 5 goals_yellow
    # Frame: 1 Ball ball, 2 repeated Robot robots_yellow, 3 repeated Robot robots_blue
    env = {"step": 0, "ball": None, "yellow": [], "blue": []}
    frame = None
    for n, _, v in fields(buf):
        if n == 1:
            env["step"] = v
        elif n == 2:
            frame = v
    if frame is None:
        raise ValueError("no frame")
    for n, _, v in fields(frame):
        if n == 1:
            env["ball"] = decode_ball(v)
        elif n == 2:
            env["yellow"].append(decode_robot(v))
        elif n == 3:
            env["blue"].append(decode_robot(v))
    return env


def varint(value):
    out = bytearray()
    while True:
        b = value & 0x7F
        value >>= 7
        if value:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def key(number, wire):
    return varint((number << 3) | wire)


def length_delimited(number, payload):
    return key(number, 2) + varint(len(payload)) + payload


def encode_packet(yellow, wheels):
    """Packet {1 Commands {1 repeated Command {1 id, 2 yellowteam, 6 wheel_left,
    7 wheel_right}}}; wheels: list of (id, left rad/s, right rad/s)."""
    commands = b""
    for robot_id, left, right in wheels:
        c = key(1, 0) + varint(robot_id)
        if yellow:
            c += key(2, 0) + varint(1)
        c += key(6, 1) + struct.pack("<d", left) + key(7, 1) + struct.pack("<d", right)
        commands += length_delimited(1, c)
    return length_delimited(1, commands)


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
    last_hello = -1.0
    frames = 0
    malformed = 0
    with open(a.out, "w") as out:
        while time.monotonic() - start < a.max_wall:
            now = time.monotonic()
            if last_frame is None:
                if now - last_hello >= 3.0:
                    sock.sendto(encode_packet(yellow, [(0, 0.0, 0.0)]), to)
                    last_hello = now
            elif now - last_frame > a.idle:
                break
            sock.settimeout(0.05)
            try:
                data = sock.recv(65536)
            except socket.timeout:
                continue
            try:
                env = decode_environment(data)
            except ValueError:
                malformed += 1
                continue
            last_frame = time.monotonic()
            frames += 1
            mine = env["yellow"] if yellow else env["blue"]
            wheels = []
            if env["ball"] is not None:
                wheels = [(r["id"],) + chase(r, env["ball"]) for r in mine]
            sock.sendto(encode_packet(yellow, wheels or [(0, 0.0, 0.0)]), to)
            b = env["ball"] or {"x": 0.0, "y": 0.0}
            parts = [str(env["step"]), repr(b["x"]), repr(b["y"])]
            for colour in ("blue", "yellow"):
                for r in env[colour]:
                    parts += [colour, str(r["id"]), repr(r["x"]), repr(r["y"]),
                              repr(r["orientation"])]
            out.write(" ".join(parts) + "\n")
            if a.frames and frames >= a.frames:
                break
    print("frames %d malformed %d" % (frames, malformed), file=sys.stderr)
    return 0 if frames > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
