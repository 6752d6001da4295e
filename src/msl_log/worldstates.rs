//! A team's worldstate log, `….A.msl` / `….B.msl`: a JSON array of `{teamName, timestamp,
//! gametimeMs, worldstate}`, `worldstate` the MSLWMD message (`MSLWMD-schema.json`) the team's
//! base station sent. Read a frame at a time (a log is tens of MB on one line), each field
//! taken if it is there and of its type: real teams write `"target pose"` with a space, `null`
//! for unknown numbers, velocities that are all zero, a dummy ball of confidence −100, and
//! several balls a frame.

use serde::de::{DeserializeSeed, SeqAccess, Visitor};
use serde::Deserializer;
use serde_json::Value;

use super::{LogError, Oddities};

/// One robot of a frame, field frame of its team's base station (m, rad, m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WsRobotPose {
    pub id: u32,
    pub pos: Option<[f64; 2]>,
    pub heading_rad: Option<f64>,
    pub vel: Option<[f64; 2]>,
    pub ball_engaged: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct WsFrame {
    /// The RefBox's clock when the frame came in, ms since the epoch (the event log's clock).
    pub t_ms: u64,
    pub robots: Vec<WsRobotPose>,
    /// Balls with a confidence of at least 0, their positions (m).
    pub balls: Vec<[f64; 2]>,
    /// Obstacles with a position (m); those with a `null` in them are counted and left out.
    pub obstacles: Vec<[f64; 2]>,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct WsLog {
    /// `teamName` of the frames (the first one seen).
    pub team_name: String,
    pub frames: Vec<WsFrame>,
    pub oddities: Oddities,
}

impl WsLog {
    /// Reads a worldstate log. A file cut off inside the array keeps the frames before the cut
    /// (counted as `truncated`); one that is not a JSON array of frames is an error with its
    /// line.
    pub fn parse(bytes: &[u8]) -> Result<WsLog, LogError> {
        let mut log = WsLog::default();
        let mut de = serde_json::Deserializer::from_slice(bytes);
        match de.deserialize_seq(Frames(&mut log)) {
            Ok(()) => {}
            Err(e) if e.is_eof() && !log.frames.is_empty() => log.oddities.note("truncated"),
            Err(e) if !log.frames.is_empty() => {
                log.oddities.note("damaged_after_frames");
                tracing::debug!(
                    "worldstate log damaged after {} frames: {e}",
                    log.frames.len()
                );
            }
            Err(e) => {
                return Err(LogError::NotAWorldstateLog {
                    line: e.line().max(1),
                    why: e.to_string(),
                })
            }
        }
        if log.frames.is_empty() {
            return Err(LogError::NotAWorldstateLog {
                line: 1,
                why: "an empty array: no frame in it".into(),
            });
        }
        log.note_zero_velocities();
        Ok(log)
    }

    /// A team whose every reported robot velocity is zero does not report velocities.
    fn note_zero_velocities(&mut self) {
        let vels = || {
            self.frames
                .iter()
                .flat_map(|f| f.robots.iter().filter_map(|r| r.vel))
        };
        if vels().next().is_some() && vels().all(|v| v == [0.0, 0.0]) {
            self.oddities.note("velocities_all_zero");
        }
    }

    fn take(&mut self, v: Value) {
        let Some(frame) = v.as_object() else {
            self.oddities.note("frame_not_an_object");
            return;
        };
        if self.team_name.is_empty() {
            if let Some(n) = frame.get("teamName").and_then(Value::as_str) {
                self.team_name = n.to_string();
            }
        }
        let Some(t_ms) = frame.get("timestamp").and_then(Value::as_f64) else {
            self.oddities.note("frame_without_timestamp");
            return;
        };
        let t_ms = t_ms.max(0.0) as u64;
        if self.frames.last().is_some_and(|p| p.t_ms > t_ms) {
            self.oddities.note("time_went_back");
        }
        let Some(ws) = frame.get("worldstate").and_then(Value::as_object) else {
            self.oddities.note("frame_without_worldstate");
            return;
        };
        let robots = array(ws.get("robots"))
            .iter()
            .filter_map(|r| self.robot(r))
            .collect();
        let mut balls = Vec::new();
        let all_balls = array(ws.get("balls"));
        if all_balls.len() > 1 {
            self.oddities.note("several_balls_a_frame");
        }
        for b in all_balls {
            let confidence = b.get("confidence").and_then(Value::as_f64).unwrap_or(0.0);
            if confidence < 0.0 {
                self.oddities.note("dummy_ball");
                continue;
            }
            if let Some(p) = xy(b.get("position")) {
                balls.push(p);
            }
        }
        let all_obstacles = array(ws.get("obstacles"));
        let nulls = all_obstacles.iter().filter(|o| has_null(o)).count();
        self.oddities.add("null_in_obstacle", nulls as u64);
        let obstacles = all_obstacles
            .iter()
            .filter(|o| !has_null(o))
            .filter_map(|o| xy(o.get("position")))
            .collect();
        self.frames.push(WsFrame {
            t_ms,
            robots,
            balls,
            obstacles,
        });
    }

    fn robot(&mut self, r: &Value) -> Option<WsRobotPose> {
        let Some(id) = r.get("id").and_then(Value::as_f64) else {
            self.oddities.note("robot_without_id");
            return None;
        };
        if r.get("target pose").is_some() {
            self.oddities.note("target_pose_with_a_space");
        }
        let pose = array(r.get("pose"));
        let pos = xy(r.get("pose"));
        if pos.is_none() {
            self.oddities.note("robot_without_position");
        }
        Some(WsRobotPose {
            id: id.max(0.0) as u32,
            pos,
            heading_rad: pose.get(2).and_then(Value::as_f64),
            vel: xy(r.get("velocity")),
            ball_engaged: r
                .get("ballEngaged")
                .and_then(Value::as_f64)
                .is_some_and(|e| e > 0.5),
        })
    }
}

fn array(v: Option<&Value>) -> &[Value] {
    v.and_then(Value::as_array).map_or(&[], Vec::as_slice)
}

/// The first two numbers of an array, when both are numbers.
fn xy(v: Option<&Value>) -> Option<[f64; 2]> {
    let a = array(v);
    Some([a.first()?.as_f64()?, a.get(1)?.as_f64()?])
}

fn has_null(v: &Value) -> bool {
    match v {
        Value::Null => true,
        Value::Array(a) => a.iter().any(has_null),
        Value::Object(o) => o.values().any(has_null),
        _ => false,
    }
}

/// The array's frames, one at a time into the log.
struct Frames<'a>(&'a mut WsLog);

impl<'de> Visitor<'de> for Frames<'_> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON array of worldstate frames")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        while let Some(v) = seq.next_element_seed(OneFrame)? {
            self.0.take(v);
        }
        Ok(())
    }
}

struct OneFrame;

impl<'de> DeserializeSeed<'de> for OneFrame {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        serde::Deserialize::deserialize(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TUE: &str = r#"[
{"teamName": "Tech Uni","timestamp": 1000,"gametimeMs": 1,"worldstate": { "type": "worldstate", "robots": [ { "id": 2, "pose": [ 1.0, 2.0, 1.5 ], "target pose": [ 1.0, 2.0, 1.5 ], "velocity": [ 0.5, 0.0, 0.0 ], "ballEngaged": 1.000000 } ], "balls": [ { "position": [ 9.0, 9.0, 0.0 ], "velocity": [0, 0, 0], "confidence": -100.0 } ], "obstacles": [] }},
{"teamName": "Tech Uni","timestamp": 900,"gametimeMs": 2,"worldstate": { "robots": [ { "id": 2, "pose": [ 1.1, 2.0, 1.5 ], "velocity": [ 0.5, 0.0, 0.0 ] } ], "balls": [ { "position": [ 0.5, 0.5 ], "confidence": 1.0 }, { "position": [ 0.5, 0.6 ], "confidence": 0.5 } ], "obstacles": [ { "position": [null, 1.0] }, { "position": [2.0, 1.0] } ] }},
17
]"#;

    #[test]
    fn a_real_teams_oddities_are_read_and_counted() {
        let log = WsLog::parse(TUE.as_bytes()).unwrap();
        assert_eq!(log.team_name, "Tech Uni");
        assert_eq!(log.frames.len(), 2);
        let r = log.frames[0].robots[0];
        assert_eq!(
            (r.id, r.pos, r.vel, r.ball_engaged),
            (2, Some([1.0, 2.0]), Some([0.5, 0.0]), true)
        );
        assert!(log.frames[0].balls.is_empty(), "the dummy ball is left out");
        assert_eq!(log.frames[1].balls.len(), 2);
        assert_eq!(log.frames[1].obstacles, [[2.0, 1.0]]);
        for (kind, n) in [
            ("target_pose_with_a_space", 1),
            ("dummy_ball", 1),
            ("time_went_back", 1),
            ("several_balls_a_frame", 1),
            ("null_in_obstacle", 1),
            ("frame_not_an_object", 1),
        ] {
            assert_eq!(log.oddities.get(kind), n, "{kind}: {:?}", log.oddities);
        }
        assert_eq!(log.oddities.get("velocities_all_zero"), 0);
    }

    #[test]
    fn a_cut_log_keeps_its_frames_and_garbage_is_refused_with_its_line() {
        let cut = &TUE[..TUE.find("17").unwrap() - 20];
        let log = WsLog::parse(cut.as_bytes()).unwrap();
        assert_eq!(log.frames.len(), 1);
        assert_eq!(log.oddities.get("truncated"), 1);
        let err = WsLog::parse(b"\n\n{\"not\": \"an array\"}").unwrap_err();
        assert!(
            matches!(err, LogError::NotAWorldstateLog { line: 3, .. }),
            "{err}"
        );
        assert!(WsLog::parse(b"[]").is_err());
        assert!(WsLog::parse(&[0xff, 0x00, 0x13]).is_err());
    }
}
