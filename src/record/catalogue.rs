//! Which message travels on which key (docs/src/architecture/keys.md), as JSON with a JSON schema: the one place
//! the recorder, the view and the replay turn a bus payload into something a person or a
//! standard tool (Foxglove, `mcap cat`) can read.

use dynpush_proto::refbox::RefereeFrame;
use dynpush_proto::robot_to_sim::RobotCommand;
use dynpush_proto::sim_to_robot::{OdometryFrame, VisionFrame};
use dynpush_proto::team::TeamShare;
use dynpush_proto::world::{BallPlacement, WorldSnapshot};
use dynpush_proto::{decode, DecodeError, Envelope, Expect, Plausible};
use serde::de::DeserializeOwned;
use serde::Serialize;

use super::trace::{BootSpec, TraceBatch};

/// A payload converted for a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Converted {
    pub json: Vec<u8>,
    /// The sender's clock when it was sent, µs (the envelope's; a status's `t_us`).
    pub stamp_us: Option<u64>,
    /// The envelope's per-sender, per-key counter: gaps are messages the recorder missed.
    pub seq: Option<u32>,
}

/// A key's message type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    Vision,
    Odometry,
    Command,
    World,
    Place,
    Share,
    Referee,
    Trace,
    Boot,
    /// JSON already on the wire: `status` answers, `plan`, a base station's worldstate.
    Status,
    Plan,
    Worldstate,
}

impl Kind {
    /// The kind a key carries, or `None` for a key this build does not know.
    pub fn of_key(key: &str) -> Option<Kind> {
        let parts: Vec<&str> = key.split('/').collect();
        match parts.as_slice() {
            ["dynpush", "sim", "world"] => Some(Kind::World),
            ["dynpush", "sim", "place"] => Some(Kind::Place),
            ["dynpush", "sim", "status"] => Some(Kind::Status),
            ["dynpush", "team", t, "referee"] if dynpush_proto::Team::parse(t).is_some() => {
                Some(Kind::Referee)
            }
            ["dynpush", "team", t, "worldstate"] if dynpush_proto::Team::parse(t).is_some() => {
                Some(Kind::Worldstate)
            }
            // A robot's driver frames (`--hardware driver`): the sim's three, on keys of their own.
            ["dynpush", "hw", _, _, last] => {
                dynpush_proto::keys::parse_robot(key)?;
                Some(match *last {
                    "vision" => Kind::Vision,
                    "odom" => Kind::Odometry,
                    "cmd" => Kind::Command,
                    _ => return None,
                })
            }
            ["dynpush", "sim", _, _, last] | ["dynpush", "team", _, _, last] => {
                dynpush_proto::keys::parse_robot(key)?;
                Some(match *last {
                    "vision" => Kind::Vision,
                    "odom" => Kind::Odometry,
                    "cmd" => Kind::Command,
                    "share" => Kind::Share,
                    "trace" => Kind::Trace,
                    "boot" => Kind::Boot,
                    "status" => Kind::Status,
                    "plan" => Kind::Plan,
                    _ => return None,
                })
            }
            _ => None,
        }
    }

    /// The schema's name in a recording.
    pub fn schema_name(self) -> &'static str {
        match self {
            Kind::Vision => "dynpush.VisionFrame",
            Kind::Odometry => "dynpush.OdometryFrame",
            Kind::Command => "dynpush.RobotCommand",
            Kind::World => "dynpush.WorldSnapshot",
            Kind::Place => "dynpush.BallPlacement",
            Kind::Share => "dynpush.TeamShare",
            Kind::Referee => "dynpush.RefereeFrame",
            Kind::Trace => "dynpush.TraceBatch",
            Kind::Boot => "dynpush.BootSpec",
            Kind::Status => "dynpush.Status",
            Kind::Plan => "dynpush.Plan",
            Kind::Worldstate => "MSLWMD",
        }
    }

    /// The JSON schema of the recorded message: the envelope around the body for the binary
    /// keys, an object for the JSON ones.
    pub fn json_schema(self) -> String {
        fn env<T: schemars::JsonSchema>() -> String {
            schemars::schema_for!(Envelope<T>).as_value().to_string()
        }
        match self {
            Kind::Vision => env::<VisionFrame>(),
            Kind::Odometry => env::<OdometryFrame>(),
            Kind::Command => env::<RobotCommand>(),
            Kind::World => env::<WorldSnapshot>(),
            Kind::Place => env::<BallPlacement>(),
            Kind::Share => env::<TeamShare>(),
            Kind::Referee => env::<RefereeFrame>(),
            Kind::Trace => env::<TraceBatch>(),
            Kind::Boot => env::<BootSpec>(),
            // The official RefBox's schema of what a base station sends it.
            Kind::Worldstate => include_str!("../../deploy/refbox/MSLWMD-schema.json").to_owned(),
            Kind::Status | Kind::Plan => serde_json::json!({
                "$schema": "https://json-schema.org/draft/2020-12/schema",
                "title": self.schema_name(),
                "type": "object"
            })
            .to_string(),
        }
    }

    /// A payload as JSON text with the envelope's stamp and sequence number, straight from the
    /// decoded message (no `Value` tree: the recorder converts every message of a match,
    /// ~15 000 a second).
    pub fn to_json_bytes(self, bytes: &[u8]) -> Result<Converted, DecodeError> {
        fn env<T: DeserializeOwned + Plausible + Serialize>(
            bytes: &[u8],
        ) -> Result<Converted, DecodeError> {
            let e = decode::<T>(bytes, Expect::default())?;
            let json = serde_json::to_vec(&e).map_err(|e| DecodeError::Malformed(e.to_string()))?;
            Ok(Converted {
                json,
                stamp_us: Some(e.stamp_us),
                seq: Some(e.seq),
            })
        }
        match self {
            Kind::Vision => env::<VisionFrame>(bytes),
            Kind::Odometry => env::<OdometryFrame>(bytes),
            Kind::Command => env::<RobotCommand>(bytes),
            Kind::World => env::<WorldSnapshot>(bytes),
            Kind::Place => env::<BallPlacement>(bytes),
            Kind::Share => env::<TeamShare>(bytes),
            Kind::Referee => env::<RefereeFrame>(bytes),
            Kind::Trace => env::<TraceBatch>(bytes),
            Kind::Boot => env::<BootSpec>(bytes),
            Kind::Status | Kind::Plan | Kind::Worldstate => {
                let v = parse_json(bytes)?;
                Ok(Converted {
                    json: bytes.to_vec(),
                    stamp_us: v.get("t_us").and_then(serde_json::Value::as_u64),
                    seq: None,
                })
            }
        }
    }

    /// A payload as JSON: binary frames decoded strictly (`proto::decode`, version and
    /// plausibility checked, no clock), JSON ones parsed. The view's way in (a few hundred
    /// messages a second): the recorder's conversion, parsed.
    pub fn to_json(self, bytes: &[u8]) -> Result<serde_json::Value, DecodeError> {
        match self {
            Kind::Status | Kind::Plan | Kind::Worldstate => parse_json(bytes),
            _ => parse_json(&self.to_json_bytes(bytes)?.json),
        }
    }
}

fn parse_json(bytes: &[u8]) -> Result<serde_json::Value, DecodeError> {
    serde_json::from_slice(bytes).map_err(|e| DecodeError::Malformed(format!("not JSON: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynpush_proto::{encode, keys, Team};

    #[test]
    fn every_key_of_the_design_table_has_its_kind_and_a_schema() {
        let cases = [
            (keys::sim_vision(Team::A, 2), Kind::Vision),
            (keys::sim_odom(Team::B, 3), Kind::Odometry),
            (keys::sim_cmd(Team::A, 1), Kind::Command),
            (keys::hw_vision(Team::A, 2), Kind::Vision),
            (keys::hw_odom(Team::B, 3), Kind::Odometry),
            (keys::hw_cmd(Team::A, 1), Kind::Command),
            (keys::sim_world(), Kind::World),
            (keys::sim_place(), Kind::Place),
            (keys::sim_status(), Kind::Status),
            (keys::team_share(Team::A, 4), Kind::Share),
            (keys::team_referee(Team::B), Kind::Referee),
            (keys::robot_status(Team::A, 5), Kind::Status),
            (keys::robot_trace(Team::A, 5), Kind::Trace),
            (keys::robot_boot(Team::A, 5), Kind::Boot),
            (keys::robot_plan(Team::B, 5), Kind::Plan),
            (keys::team_worldstate(Team::B), Kind::Worldstate),
        ];
        for (k, kind) in cases {
            assert_eq!(Kind::of_key(&k), Some(kind), "{k}");
            let schema: serde_json::Value = serde_json::from_str(&kind.json_schema()).unwrap();
            assert!(schema.is_object(), "{k}");
        }
        for k in [
            "dynpush/team/A/1/alive",
            "dynpush/team/C/1/share",
            "other/x",
            "dynpush",
        ] {
            assert_eq!(Kind::of_key(k), None, "{k}");
        }
    }

    #[test]
    fn a_frame_becomes_its_envelope_as_json_and_garbage_is_an_error() {
        let cmd = RobotCommand {
            vx_mps: 1.5,
            ..RobotCommand::HALT
        };
        let bytes = encode(&Envelope::new(Team::A, 2, 7, 1000, cmd));
        let v = Kind::Command.to_json(&bytes).unwrap();
        assert_eq!(v["seq"], 7);
        assert_eq!(v["body"]["vx_mps"], 1.5);
        assert!(Kind::Command.to_json(b"\x03\x00garbage").is_err());
        assert!(Kind::Status.to_json(b"{not json").is_err());
    }
}
