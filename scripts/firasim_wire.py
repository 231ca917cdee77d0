"""FIRASim's wire format, protobuf encoded and decoded by hand (Python's standard library only,
no protobuf package, no soty code): the one codec of soty's Python peers, the measuring probe
(scripts/firasim_probe.py) and the tests' team client (tests/integration/firasim_client.py).

Only the documented protocol (docs/host.md, "Wire formats"):
  Environment {1 uint32 step, 2 Frame frame, 3 Field field, 4 goals_blue, 5 goals_yellow}
  Frame {1 Ball ball, 2 repeated Robot robots_yellow, 3 repeated Robot robots_blue}
  Ball {1 double x, 2 y, 3 z, 4 vx, 5 vy, 6 vz}
  Robot {1 uint32 robot_id, 2 double x, 3 y, 4 orientation, 5 vx, 6 vy, 7 vorientation}
  Packet {1 Commands cmd, 2 Replacement replace}
  Commands {1 repeated Command robot_commands}
  Command {1 uint32 id, 2 bool yellowteam, 6 double wheel_left, 7 wheel_right}
  Replacement {1 BallReplacement ball, 2 repeated RobotReplacement robots}
  BallReplacement {1 double x, 2 y, 3 vx, 4 vy}
  RobotReplacement {1 Robot position, 5 bool yellowteam, 6 bool turnon}
Fields at their default (0, false) are left out, as protobuf does.
"""
import struct


# ---- the wire format ------------------------------------------------------------------------

def varint(value):
    """A varint; negative values as their 64-bit two's complement, as protobuf does."""
    value &= (1 << 64) - 1
    out = bytearray()
    while True:
        b = value & 0x7F
        value >>= 7
        if value:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def read_varint(buf, i):
    """(value, index after it); ValueError if truncated or longer than 10 bytes."""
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


def key(number, wire):
    return varint((number << 3) | wire)


def f_varint(number, value):
    """A varint field, left out at 0 (false)."""
    return key(number, 0) + varint(int(value)) if value else b""


def f_double(number, value):
    """A double field, left out at 0.0."""
    return key(number, 1) + struct.pack("<d", float(value)) if value else b""


def f_msg(number, payload):
    """A length-delimited field (an embedded message), written even when empty."""
    return key(number, 2) + varint(len(payload)) + payload


def fields(buf):
    """Yields (field number, wire type, value) of one message; value is an int for varints,
    a float for 64-bit fields (all of the protocol's 64-bit fields are doubles) and for 32-bit
    ones, bytes for length-delimited ones. ValueError on a truncated or unknown encoding."""
    i = 0
    while i < len(buf):
        k, i = read_varint(buf, i)
        number, wire = k >> 3, k & 7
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
            if i + 4 > len(buf):
                raise ValueError("truncated float")
            value = struct.unpack_from("<f", buf, i)[0]
            i += 4
        else:
            raise ValueError("wire type %d" % wire)
        yield number, wire, value


# ---- Environment (what the simulator sends) -------------------------------------------------

def decode_ball(buf):
    ball = {"x": 0.0, "y": 0.0}
    for n, _, v in fields(buf):
        if n == 1:
            ball["x"] = v
        elif n == 2:
            ball["y"] = v
    return ball


def decode_robot(buf):
    r = {"id": 0, "x": 0.0, "y": 0.0, "orientation": 0.0}
    names = {2: "x", 3: "y", 4: "orientation"}
    for n, _, v in fields(buf):
        if n == 1:
            r["id"] = v
        elif n in names:
            r[names[n]] = v
    return r


def decode_environment(buf):
    """{"step", "ball": {"x", "y"} or None, "yellow": [robot], "blue": [robot]} with each robot
    {"id", "x", "y", "orientation"} (metres, radians); ValueError without a frame."""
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


# ---- Packet (what a team sends) ------------------------------------------------------------

def encode_packet(commands=(), ball=None, robots=()):
    """commands: (id, yellow, wheel_left, wheel_right) with the wheels in rad/s;
    ball: (x, y, vx, vy) in metres and m/s, or None; robots: (id, yellow, x, y, degrees, turnon)
    replacements (the orientation in degrees, as FIRASim takes it)."""
    body = b""
    if commands:
        cmds = b"".join(
            f_msg(1, f_varint(1, i) + f_varint(2, y) + f_double(6, left) + f_double(7, right))
            for i, y, left, right in commands)
        body += f_msg(1, cmds)
    if ball is not None or robots:
        rep = b""
        if ball is not None:
            rep += f_msg(1, b"".join(f_double(k + 1, v) for k, v in enumerate(ball)))
        for i, y, x, yy, deg, on in robots:
            position = f_varint(1, i) + f_double(2, x) + f_double(3, yy) + f_double(4, deg)
            rep += f_msg(2, f_msg(1, position) + f_varint(5, y) + f_varint(6, on))
        body += f_msg(2, rep)
    return body
