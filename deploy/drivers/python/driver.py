#!/usr/bin/env python3
"""A robot's hardware, in Python: the reference driver of the hardware interface.

It stands where a team's own camera, wheel and kicker drivers would stand. It takes one robot's
vision and odometry frames from the sim server (`dynpush/sim/{team}/{id}/vision|odom`), decodes
them with its own codec (dynpush_wire.py), encodes them again and publishes them on the robot's
driver keys (`dynpush/hw/{team}/{id}/vision|odom`), where a daemon started with
`--hardware driver` reads them; the daemon's commands on `dynpush/hw/{team}/{id}/cmd` go back
to the sim the same way. Every byte the daemon sees from this robot's hardware has passed
through this file.

    python3 driver.py --team A --id 2 --connect tcp/127.0.0.1:7447 [--duration 30] [--json]

Frames it cannot decode are counted by kind and not relayed. On SIGTERM/SIGINT, or after
--duration, it prints what it relayed (one JSON line with --json) and exits 0.
"""

import argparse
import json
import signal
import sys
import threading
import time
from collections import Counter

import zenoh

import dynpush_wire as wire


class Relay:
    """One direction of one stream: decode, re-encode with the driver's own sequence number."""

    def __init__(self, name, decode, encode, publisher):
        self.name = name
        self.decode = decode
        self.encode = encode
        self.publisher = publisher
        self.seq = 0
        self.relayed = 0
        self.rejected = Counter()
        self.lock = threading.Lock()

    def __call__(self, sample):
        data = bytes(sample.payload.to_bytes())
        try:
            env, body = self.decode(data)
        except wire.WireError as e:
            with self.lock:
                self.rejected[e.kind] += 1
            return
        with self.lock:
            self.seq = (self.seq + 1) & 0xFFFFFFFF
            env.seq = self.seq
            self.relayed += 1
        # The hardware's own stamp: when it handed the frame on (the team clock, µs since the
        # epoch, as the daemon reads it). The capture time inside a vision frame is kept.
        env.stamp_us = time.time_ns() // 1000
        self.publisher.put(self.encode(env, body))

    def report(self):
        with self.lock:
            return {"relayed": self.relayed, "rejected": dict(self.rejected)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--team", choices=wire.TEAMS, required=True)
    ap.add_argument("--id", type=int, required=True)
    ap.add_argument("--connect", required=True, help="the sim server's zenoh endpoint")
    ap.add_argument("--zenoh", help="a zenoh config file (default: peer, 127.0.0.1, no scouting)")
    ap.add_argument("--duration", type=float, default=None, help="seconds, then exit")
    ap.add_argument("--json", action="store_true", help="print the report as one JSON line")
    a = ap.parse_args()
    if not 0 <= a.id <= 255:
        ap.error("--id must be 0..=255")

    conf = zenoh.Config.from_file(a.zenoh) if a.zenoh else zenoh.Config()
    conf.insert_json5("mode", '"peer"')
    conf.insert_json5("connect/endpoints", json.dumps([a.connect]))
    conf.insert_json5("listen/endpoints", '["tcp/127.0.0.1:0"]')
    conf.insert_json5("scouting/multicast/enabled", "false")
    session = zenoh.open(conf)

    # Latest value wins and nothing waits: a late frame is worth less than the next one, and the
    # 1 kHz commands must not sit in a batch.
    def publisher(key):
        return session.declare_publisher(key, congestion_control=zenoh.CongestionControl.DROP,
                                         express=True)

    sim = f"dynpush/sim/{a.team}/{a.id}"
    hw = f"dynpush/hw/{a.team}/{a.id}"
    relays = {
        "vision": Relay("vision", wire.decode_vision, wire.encode_vision,
                        publisher(f"{hw}/vision")),
        "odom": Relay("odom", wire.decode_odometry, wire.encode_odometry,
                      publisher(f"{hw}/odom")),
        "cmd": Relay("cmd", wire.decode_command, wire.encode_command,
                     publisher(f"{sim}/cmd")),
    }
    subs = [
        session.declare_subscriber(f"{sim}/vision", relays["vision"]),
        session.declare_subscriber(f"{sim}/odom", relays["odom"]),
        session.declare_subscriber(f"{hw}/cmd", relays["cmd"]),
    ]

    stop = threading.Event()
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, lambda *_: stop.set())
    print(f"driver {a.team}{a.id} ready: {sim} <-> {hw}", file=sys.stderr, flush=True)
    stop.wait(a.duration)

    for s in subs:
        s.undeclare()
    report = {"robot": f"{a.team}{a.id}", **{k: r.report() for k, r in relays.items()}}
    session.close()
    if a.json:
        print(json.dumps(report), flush=True)
    else:
        for k, r in report.items():
            print(f"{k}: {r}")


if __name__ == "__main__":
    main()
