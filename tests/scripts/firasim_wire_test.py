#!/usr/bin/python3
"""scripts/firasim_wire.py, the hand-written codec of soty's Python FIRASim peers, against real
FIRASim datagrams (tests/net/data/, decoded field by field in the JSON beside each): every
Environment decodes to the JSON's ball and robots exactly, and the two Packets encode from
their JSON to FIRASim's bytes, byte for byte. Exits 1 naming the first mismatch."""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import firasim_wire as wire  # noqa: E402

DATA = os.path.join(ROOT, "tests", "net", "data")


def load(name):
    with open(os.path.join(DATA, name + ".bin"), "rb") as f:
        raw = f.read()
    with open(os.path.join(DATA, name + ".json")) as f:
        return raw, json.load(f)


def check(what, got, want):
    if got != want:
        print("%s: got %r, want %r" % (what, got, want), file=sys.stderr)
        sys.exit(1)


def main():
    checked = 0
    for name in ("env-3v3-start", "env-ball-rolling"):
        raw, j = load(name)
        env = wire.decode_environment(raw)
        check(name + " step", env["step"], j.get("step", 0))
        ball = j["frame"]["ball"]
        check(name + " ball", (env["ball"]["x"], env["ball"]["y"]),
              (ball.get("x", 0.0), ball.get("y", 0.0)))
        for team in ("yellow", "blue"):
            want = [(r.get("robot_id", 0), r.get("x", 0.0), r.get("y", 0.0),
                     r.get("orientation", 0.0)) for r in j["frame"].get("robots_" + team, [])]
            got = [(r["id"], r["x"], r["y"], r["orientation"]) for r in env[team]]
            check("%s robots_%s" % (name, team), got, want)
        checked += 1
    for bad in (b"\x80", b"\x12\x05ab", b"\x09\x00"):
        try:
            wire.decode_environment(bad)
        except ValueError:
            checked += 1
            continue
        check("truncated datagram %r" % bad, "decoded", "ValueError")

    raw, j = load("packet-commands")
    cmds = [(c.get("id", 0), c.get("yellowteam", False), c.get("wheel_left", 0.0),
             c.get("wheel_right", 0.0)) for c in j["cmd"]["robot_commands"]]
    check("packet-commands bytes", wire.encode_packet(commands=cmds), raw)
    raw, j = load("packet-replacement")
    b = j["replace"]["ball"]
    robots = [(r["position"].get("robot_id", 0), r.get("yellowteam", False),
               r["position"].get("x", 0.0), r["position"].get("y", 0.0),
               r["position"].get("orientation", 0.0), r.get("turnon", False))
              for r in j["replace"]["robots"]]
    got = wire.encode_packet(ball=(b.get("x", 0.0), b.get("y", 0.0), b.get("vx", 0.0),
                                   b.get("vy", 0.0)), robots=robots)
    check("packet-replacement bytes", got, raw)
    print("firasim_wire: %d datagrams and 2 packets as FIRASim's" % checked)
    return 0


if __name__ == "__main__":
    sys.exit(main())
