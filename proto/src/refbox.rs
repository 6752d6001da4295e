//! The MSL RefBox protocol (docs/src/architecture/referee.md, facts from the official RefBox): compact JSON objects, each
//! followed by one NUL byte, both directions over TCP port 28097. The RefBox sends commands; a
//! team's base station sends its worldstate (`MSLWMD-schema.json`) at ≥ 10 Hz.

use serde::{Deserialize, Serialize};

pub const DEFAULT_PORT: u16 = 28097;

/// Largest message accepted; a worldstate of a full team is a few kB. Past this without a NUL,
/// the sender is not speaking the protocol.
pub const MAX_MESSAGE_BYTES: usize = 64 * 1024;

/// Every command of the official RefBox, spelled as on the wire.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Command {
    Start,
    Stop,
    DropBall,
    Park,
    FirstHalf,
    SecondHalf,
    FirstHalfOvertime,
    SecondHalfOvertime,
    HalfTime,
    EndGame,
    /// The 2020 PDFs say GAME_OVER; the official code sends GAMEOVER.
    #[serde(rename = "GAMEOVER")]
    GameOver,
    Reset,
    Welcome,
    Kickoff,
    Freekick,
    Goalkick,
    Throwin,
    Corner,
    Penalty,
    Goal,
    Subgoal,
    YellowCard,
    RedCard,
    DoubleYellow,
    Repair,
    RepairEnd,
    Substitution,
    IsAlive,
}

impl Command {
    pub const ALL: [Command; 28] = [
        Command::Start,
        Command::Stop,
        Command::DropBall,
        Command::Park,
        Command::FirstHalf,
        Command::SecondHalf,
        Command::FirstHalfOvertime,
        Command::SecondHalfOvertime,
        Command::HalfTime,
        Command::EndGame,
        Command::GameOver,
        Command::Reset,
        Command::Welcome,
        Command::Kickoff,
        Command::Freekick,
        Command::Goalkick,
        Command::Throwin,
        Command::Corner,
        Command::Penalty,
        Command::Goal,
        Command::Subgoal,
        Command::YellowCard,
        Command::RedCard,
        Command::DoubleYellow,
        Command::Repair,
        Command::RepairEnd,
        Command::Substitution,
        Command::IsAlive,
    ];

    /// The wire spelling, e.g. `DROP_BALL`.
    pub fn wire(self) -> String {
        serde_json::to_value(self)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default()
    }

    pub fn parse(s: &str) -> Option<Command> {
        serde_json::from_value(serde_json::Value::String(s.to_ascii_uppercase())).ok()
    }

    /// Commands addressed to one team (the rest go to both, `targetTeam` = "").
    pub fn is_team_specific(self) -> bool {
        use Command::*;
        matches!(
            self,
            Kickoff
                | Freekick
                | Goalkick
                | Throwin
                | Corner
                | Penalty
                | Goal
                | Subgoal
                | YellowCard
                | RedCard
                | DoubleYellow
                | Repair
                | RepairEnd
                | Substitution
                | IsAlive
        )
    }

    /// Commands that carry a `robotID` on the wire (the official RefBox: these two only).
    pub fn has_robot(self) -> bool {
        matches!(self, Command::Substitution | Command::IsAlive)
    }
}

/// RefBox → team.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Message {
    pub command: Command,
    #[serde(rename = "targetTeam")]
    pub target_team: String,
    #[serde(rename = "robotID", default, skip_serializing_if = "Option::is_none")]
    pub robot_id: Option<u8>,
}

impl Message {
    /// The compact JSON and its NUL terminator.
    pub fn to_frame(&self) -> Vec<u8> {
        let mut v = serde_json::to_vec(self).unwrap_or_default();
        v.push(0);
        v
    }
}

/// Team → RefBox (`MSLWMD-schema.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Worldstate {
    #[serde(rename = "type")]
    pub kind: String,
    #[serde(rename = "teamName")]
    pub team_name: String,
    pub intention: String,
    pub robots: Vec<WsRobot>,
    pub balls: Vec<WsBall>,
    pub obstacles: Vec<WsObstacle>,
    #[serde(rename = "ageMs")]
    pub age_ms: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct WsRobot {
    pub id: u8,
    pub pose: [f64; 3],
    #[serde(rename = "targetPose")]
    pub target_pose: [f64; 3],
    pub velocity: [f64; 3],
    pub intention: String,
    #[serde(rename = "batteryLevel")]
    pub battery_level: f64,
    #[serde(rename = "ballEngaged")]
    pub ball_engaged: u8,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct WsBall {
    pub position: [f64; 3],
    pub velocity: [f64; 3],
    pub confidence: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct WsObstacle {
    pub position: [f64; 2],
    pub velocity: [f64; 2],
    pub radius: f64,
    pub confidence: f64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrameError {
    #[error("message of more than {max} bytes without a NUL terminator (dropped)")]
    TooLong { max: usize },
    #[error("message is not UTF-8")]
    NotUtf8,
    #[error("invalid JSON: {0}")]
    InvalidJson(String),
    #[error("JSON that is not an object")]
    NotAnObject,
}

/// Splits a TCP byte stream into NUL-terminated messages: glued messages come out one by one,
/// split ones once complete. A run past `MAX_MESSAGE_BYTES` without a NUL is dropped up to its
/// NUL (one `TooLong` error), so a garbage sender cannot grow the buffer without bound.
#[derive(Debug, Default)]
pub struct Framer {
    buf: Vec<u8>,
    discarding: bool,
}

impl Framer {
    /// Feeds bytes; returns every complete message (or error) they finish.
    pub fn push(&mut self, bytes: &[u8]) -> Vec<Result<serde_json::Value, FrameError>> {
        let mut out = Vec::new();
        for chunk in bytes.split_inclusive(|&b| b == 0) {
            let (body, ended) = match chunk.split_last() {
                Some((0, body)) => (body, true),
                _ => (chunk, false),
            };
            if !self.discarding {
                self.buf.extend_from_slice(body);
                if self.buf.len() > MAX_MESSAGE_BYTES {
                    self.buf.clear();
                    self.discarding = true;
                    out.push(Err(FrameError::TooLong {
                        max: MAX_MESSAGE_BYTES,
                    }));
                }
            }
            if ended {
                if self.discarding {
                    self.discarding = false;
                } else {
                    let msg = std::mem::take(&mut self.buf);
                    // Blank keep-alives (a bare NUL) are not messages.
                    if !msg.iter().all(u8::is_ascii_whitespace) {
                        out.push(parse(&msg));
                    }
                }
            }
        }
        out
    }
}

fn parse(msg: &[u8]) -> Result<serde_json::Value, FrameError> {
    let text = std::str::from_utf8(msg).map_err(|_| FrameError::NotUtf8)?;
    let v: serde_json::Value =
        serde_json::from_str(text).map_err(|e| FrameError::InvalidJson(e.to_string()))?;
    if !v.is_object() {
        return Err(FrameError::NotAnObject);
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_are_spelled_as_the_official_refbox_sends_them() {
        assert_eq!(Command::DropBall.wire(), "DROP_BALL");
        assert_eq!(Command::GameOver.wire(), "GAMEOVER");
        assert_eq!(Command::FirstHalfOvertime.wire(), "FIRST_HALF_OVERTIME");
        assert_eq!(Command::IsAlive.wire(), "IS_ALIVE");
        assert_eq!(Command::parse("start"), Some(Command::Start));
        assert_eq!(Command::parse("GAME_OVER"), None);
        for c in Command::ALL {
            assert_eq!(Command::parse(&c.wire()), Some(c));
        }
    }

    #[test]
    fn a_message_is_compact_json_and_one_nul() {
        let m = Message {
            command: Command::Kickoff,
            target_team: "224.16.32.127".into(),
            robot_id: None,
        };
        assert_eq!(
            m.to_frame(),
            b"{\"command\":\"KICKOFF\",\"targetTeam\":\"224.16.32.127\"}\0".to_vec()
        );
        let m = Message {
            command: Command::Substitution,
            target_team: String::new(),
            robot_id: Some(3),
        };
        assert_eq!(
            m.to_frame(),
            b"{\"command\":\"SUBSTITUTION\",\"targetTeam\":\"\",\"robotID\":3}\0".to_vec()
        );
    }

    #[test]
    fn glued_split_and_garbage_messages() {
        let mut f = Framer::default();
        let got = f.push(b"{\"a\":1}\0{\"b\":2}\0{\"c\"");
        assert_eq!(got.len(), 2);
        assert_eq!(got[1].as_ref().unwrap()["b"], 2);
        let got = f.push(b":3}\0");
        assert_eq!(got[0].as_ref().unwrap()["c"], 3);
        let got = f.push(b"not json\0[1,2]\0\xff\xfe\0\0");
        assert!(matches!(got[0], Err(FrameError::InvalidJson(_))));
        assert_eq!(got[1], Err(FrameError::NotAnObject));
        assert_eq!(got[2], Err(FrameError::NotUtf8));
        assert_eq!(got.len(), 3, "a bare NUL is not a message");
    }

    #[test]
    fn an_unterminated_megabyte_is_dropped_once_and_the_stream_recovers() {
        let mut f = Framer::default();
        let blob = vec![b'x'; 1 << 20];
        let mut errors = 0;
        for chunk in blob.chunks(4096) {
            errors += f.push(chunk).len();
        }
        assert_eq!(errors, 1);
        assert!(f.buf.len() <= MAX_MESSAGE_BYTES);
        let got = f.push(b"tail of the blob\0{\"ok\":true}\0");
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].as_ref().unwrap()["ok"], true);
    }
}

/// A RefBox command as the base station forwards it to its robots on
/// `dynpush/team/{team}/referee` (bincode in the envelope, like every team-bus frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RefereeFrame {
    pub command: Command,
    /// Whether the command is addressed to this team (`targetTeam` = "" or ours).
    pub for_us: bool,
    pub robot_id: Option<u8>,
}

impl crate::plausible::Plausible for RefereeFrame {
    /// Every field is an enum, a bool or a small integer: well-formed is plausible.
    fn check(&self, _stamp_us: u64) -> Result<(), crate::plausible::Implausible> {
        Ok(())
    }
}

/// A worldstate as received (the schema allows `null` for any coordinate): every number that is
/// there must be plausible, positions on the field, speeds in range, confidences in [0, 1].
pub fn check_worldstate(v: &serde_json::Value) -> Result<(), crate::plausible::Implausible> {
    use crate::plausible::{Implausible, MAX_POS_M, MAX_SPEED_MPS};
    let items = |key: &str| v[key].as_array().cloned().unwrap_or_default();
    /// The first `n` numbers of `item[key]`, each within ±`lim`, else refused as `kind`.
    fn check(
        item: &serde_json::Value,
        (key, n): (&str, usize),
        field: &'static str,
        (lim, kind): (f64, &'static str),
    ) -> Result<(), Implausible> {
        let bad = item[key].as_array().is_some_and(|a| {
            a.iter()
                .take(n)
                .filter_map(|x| x.as_f64())
                .any(|x| !(x.is_finite() && x.abs() <= lim))
        });
        if bad {
            Err(Implausible { kind, field })
        } else {
            Ok(())
        }
    }
    const POS: (f64, &str) = (MAX_POS_M, "off_field");
    const VEL: (f64, &str) = (MAX_SPEED_MPS, "out_of_range");
    for r in items("robots") {
        check(&r, ("pose", 2), "worldstate.robots.pose", POS)?;
        check(&r, ("targetPose", 2), "worldstate.robots.targetPose", POS)?;
        check(&r, ("velocity", 2), "worldstate.robots.velocity", VEL)?;
    }
    for b in items("balls") {
        check(&b, ("position", 3), "worldstate.balls.position", POS)?;
        check(&b, ("velocity", 3), "worldstate.balls.velocity", VEL)?;
        if let Some(c) = b["confidence"].as_f64() {
            crate::plausible::within("worldstate.balls.confidence", c, 0.0, 1.0)?;
        }
    }
    for o in items("obstacles") {
        check(&o, ("position", 2), "worldstate.obstacles.position", POS)?;
        check(&o, ("velocity", 2), "worldstate.obstacles.velocity", VEL)?;
    }
    Ok(())
}

#[cfg(test)]
mod worldstate_tests {
    use super::check_worldstate;
    use serde_json::json;

    #[test]
    fn worldstates_are_checked_number_by_number_and_nulls_pass() {
        let ok = json!({"type": "worldstate", "robots": [{"pose": [1.0, null, 0.3]}],
                        "balls": [{"position": [0.0, 2.0, 0.0], "confidence": 0.5}]});
        assert!(check_worldstate(&ok).is_ok());
        let far = json!({"robots": [{"pose": [1.0, 500.0, 0.0]}]});
        assert_eq!(check_worldstate(&far).unwrap_err().kind, "off_field");
        let fast = json!({"balls": [{"velocity": [0.0, 1e5, 0.0]}]});
        assert_eq!(check_worldstate(&fast).unwrap_err().kind, "out_of_range");
        let sure = json!({"balls": [{"confidence": 3.0}]});
        assert_eq!(
            check_worldstate(&sure).unwrap_err().field,
            "worldstate.balls.confidence"
        );
    }
}
