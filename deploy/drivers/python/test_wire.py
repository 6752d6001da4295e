#!/usr/bin/env python3
"""The Python codec against the interface's golden frames (proto/tests/golden/).

    python3 test_wire.py            # from anywhere; exits non-zero on a failure

Each golden file must decode to the values frames.json gives and encode back to the same bytes;
damaged frames are refused by kind, as the daemon refuses them.
"""

import json
import pathlib
import sys
import unittest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import dynpush_wire as wire  # noqa: E402

GOLDEN = pathlib.Path(__file__).resolve().parents[3] / "proto" / "tests" / "golden"

CODECS = {
    "vision": (wire.decode_vision, wire.encode_vision),
    "odometry": (wire.decode_odometry, wire.encode_odometry),
    "command": (wire.decode_command, wire.encode_command),
}


def body_of(kind, b):
    if kind == "vision":
        pose = b["self_pose"] and wire.Pose(**b["self_pose"])
        ball = b["ball"] and wire.Ball(**b["ball"])
        return wire.VisionFrame(b["capture_us"], pose, ball, [wire.Obstacle(**o) for o in b["obstacles"]])
    if kind == "odometry":
        return wire.OdometryFrame(**b)
    return wire.RobotCommand(**b)


class Golden(unittest.TestCase):
    def cases(self):
        return json.loads((GOLDEN / "frames.json").read_text())

    def test_every_golden_frame_decodes_to_its_values_and_encodes_back(self):
        cases = self.cases()
        self.assertGreaterEqual(len(cases), 5)
        for case in cases:
            with self.subTest(case["file"]):
                data = (GOLDEN / case["file"]).read_bytes()
                decode, encode = CODECS[case["kind"]]
                env, body = decode(data)
                want_env = wire.Envelope(**case["envelope"])
                self.assertEqual(env, want_env)
                self.assertEqual(body, body_of(case["kind"], case["body"]))
                self.assertEqual(encode(want_env, body), data)

    def test_damaged_frames_are_refused_by_kind(self):
        good = (GOLDEN / "vision-seen.bin").read_bytes()

        def kind(data):
            with self.assertRaises(wire.WireError) as e:
                wire.decode_vision(data)
            return e.exception.kind

        self.assertEqual(kind(good[:-1]), "truncated")
        self.assertEqual(kind(good[:1]), "truncated")
        self.assertEqual(kind(good + b"\x00"), "trailing_bytes")
        self.assertEqual(kind(bytes([good[0] + 1]) + good[1:]), "wrong_version")
        self.assertEqual(kind(b"\x00" * (wire.MAX_FRAME_BYTES + 1)), "oversize")
        # The pose's option tag (after the 19-byte envelope and the 8-byte capture time).
        self.assertEqual(kind(good[:27] + b"\x02" + good[28:]), "malformed")
        # A count of obstacles no frame could hold.
        blind = (GOLDEN / "vision-blind.bin").read_bytes()
        self.assertEqual(kind(blind[:-8] + (10**9).to_bytes(8, "little")), "truncated")
        # A NaN where a position should be.
        nan = good[:28] + b"\x00\x00\x00\x00\x00\x00\xf8\x7f" + good[36:]
        self.assertEqual(kind(nan), "non_finite")


if __name__ == "__main__":
    unittest.main(verbosity=1)
