"""The robot hardware interface's frames, encoded and decoded in plain Python (`struct` only).

Written from the interface's description (docs/src/architecture/hardware.md), not from the Rust
code: every frame is a versioned envelope followed by its body, little-endian, fixed-width
integers, `f64` for every number, `u8` 0/1 for booleans and option tags, `u32` variant indices
for enums, `u64` lengths before lists. The decoder is strict like the daemon's: a frame that is
too short, too long, of another protocol version, with bytes left over or with a tag that is
neither 0 nor 1 is refused with `WireError` naming the kind.
"""

import math
import struct
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

PROTOCOL_VERSION = 5
MAX_FRAME_BYTES = 16 * 1024
TEAMS = ("A", "B")


class WireError(ValueError):
    """A frame refused; `kind` is the short name the daemon counts it under."""

    def __init__(self, kind: str, detail: str):
        super().__init__(f"{kind}: {detail}")
        self.kind = kind


@dataclass
class Envelope:
    team: str
    robot: int
    seq: int
    stamp_us: int
    version: int = PROTOCOL_VERSION


@dataclass
class Pose:
    x_m: float
    y_m: float
    heading_rad: float


@dataclass
class Ball:
    x_m: float
    y_m: float


@dataclass
class Obstacle:
    x_m: float
    y_m: float
    radius_m: float


@dataclass
class VisionFrame:
    capture_us: int
    self_pose: Optional[Pose]
    ball: Optional[Ball]
    obstacles: List[Obstacle] = field(default_factory=list)


@dataclass
class OdometryFrame:
    stamp_us: int
    vx_mps: float
    vy_mps: float
    omega_radps: float
    ball_held: bool


@dataclass
class RobotCommand:
    vx_mps: float
    vy_mps: float
    omega_radps: float
    kick_effort: float
    handler_on: bool


# The envelope's fixed part: version u16, team u32 (variant index), robot u8, seq u32, stamp u64.
_ENVELOPE = struct.Struct("<HIBIQ")
_F64 = struct.Struct("<d")
_U64 = struct.Struct("<Q")


class _Reader:
    def __init__(self, data: bytes):
        self.data = data
        self.at = 0

    def take(self, s: struct.Struct) -> tuple:
        if self.at + s.size > len(self.data):
            raise WireError("truncated", f"{len(self.data)} bytes, needed {self.at + s.size}")
        out = s.unpack_from(self.data, self.at)
        self.at += s.size
        return out

    def f64(self, name: str) -> float:
        (v,) = self.take(_F64)
        if not math.isfinite(v):
            raise WireError("non_finite", f"{name} is {v}")
        return v

    def u64(self) -> int:
        return self.take(_U64)[0]

    def flag(self, name: str) -> bool:
        (b,) = self.take(struct.Struct("<B"))
        if b > 1:
            raise WireError("malformed", f"{name} is {b}, not 0 or 1")
        return b == 1

    def end(self) -> None:
        if self.at != len(self.data):
            raise WireError("trailing_bytes", f"{len(self.data) - self.at} bytes after the body")


def _encode_envelope(env: Envelope) -> bytes:
    return _ENVELOPE.pack(env.version, TEAMS.index(env.team), env.robot, env.seq, env.stamp_us)


def _decode_envelope(data: bytes) -> Tuple[Envelope, _Reader]:
    if len(data) > MAX_FRAME_BYTES:
        raise WireError("oversize", f"{len(data)} bytes")
    if len(data) < 2:
        raise WireError("truncated", f"{len(data)} bytes")
    (version,) = struct.unpack_from("<H", data, 0)
    if version != PROTOCOL_VERSION:
        raise WireError("wrong_version", f"version {version}, this codec speaks {PROTOCOL_VERSION}")
    r = _Reader(data)
    version, team, robot, seq, stamp = r.take(_ENVELOPE)
    if team >= len(TEAMS):
        raise WireError("malformed", f"team index {team}")
    return Envelope(TEAMS[team], robot, seq, stamp, version), r


def _flag(v: bool) -> bytes:
    return b"\x01" if v else b"\x00"


def encode_vision(env: Envelope, f: VisionFrame) -> bytes:
    out = [_encode_envelope(env), _U64.pack(f.capture_us)]
    out.append(_flag(f.self_pose is not None))
    if f.self_pose is not None:
        out.append(struct.pack("<3d", f.self_pose.x_m, f.self_pose.y_m, f.self_pose.heading_rad))
    out.append(_flag(f.ball is not None))
    if f.ball is not None:
        out.append(struct.pack("<2d", f.ball.x_m, f.ball.y_m))
    out.append(_U64.pack(len(f.obstacles)))
    for o in f.obstacles:
        out.append(struct.pack("<3d", o.x_m, o.y_m, o.radius_m))
    return b"".join(out)


def decode_vision(data: bytes) -> Tuple[Envelope, VisionFrame]:
    env, r = _decode_envelope(data)
    capture = r.u64()
    pose = None
    if r.flag("self_pose tag"):
        pose = Pose(r.f64("self_pose.x_m"), r.f64("self_pose.y_m"), r.f64("self_pose.heading_rad"))
    ball = None
    if r.flag("ball tag"):
        ball = Ball(r.f64("ball.x_m"), r.f64("ball.y_m"))
    n = r.u64()
    # Each obstacle is 24 bytes: a count the frame cannot hold is refused before any allocation.
    if n * 24 > len(data) - r.at:
        raise WireError("truncated", f"{n} obstacles in {len(data) - r.at} bytes")
    obstacles = [Obstacle(r.f64("obstacle.x_m"), r.f64("obstacle.y_m"), r.f64("obstacle.radius_m"))
                 for _ in range(n)]
    r.end()
    return env, VisionFrame(capture, pose, ball, obstacles)


def encode_odometry(env: Envelope, f: OdometryFrame) -> bytes:
    return (_encode_envelope(env) + struct.pack("<Q3d", f.stamp_us, f.vx_mps, f.vy_mps, f.omega_radps)
            + _flag(f.ball_held))


def decode_odometry(data: bytes) -> Tuple[Envelope, OdometryFrame]:
    env, r = _decode_envelope(data)
    f = OdometryFrame(r.u64(), r.f64("vx_mps"), r.f64("vy_mps"), r.f64("omega_radps"),
                      r.flag("ball_held"))
    r.end()
    return env, f


def encode_command(env: Envelope, c: RobotCommand) -> bytes:
    return (_encode_envelope(env)
            + struct.pack("<4d", c.vx_mps, c.vy_mps, c.omega_radps, c.kick_effort)
            + _flag(c.handler_on))


def decode_command(data: bytes) -> Tuple[Envelope, RobotCommand]:
    env, r = _decode_envelope(data)
    c = RobotCommand(r.f64("vx_mps"), r.f64("vy_mps"), r.f64("omega_radps"),
                     r.f64("kick_effort"), r.flag("handler_on"))
    r.end()
    return env, c
