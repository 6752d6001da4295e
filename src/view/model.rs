//! What the live view shows, built from bus messages as JSON (`record::catalogue`): the same
//! model whether the messages come live off the bus or out of a recording, so a replay looks
//! exactly like the match did.

use crate::clock::elapsed_s;
use std::collections::BTreeMap;

use serde_json::{json, Value};

/// One robot as the view knows it: what the sim says it is (ground truth), what it believes
/// (its share), what it plans, and how its loop and bus are doing (its status).
#[derive(Debug, Clone, Default)]
struct RobotView {
    truth: Value,
    share: Value,
    plan: Value,
    status: Value,
}

#[derive(Debug, Clone, Default)]
pub struct ViewModel {
    field: Value,
    world_t_us: u64,
    first_world_t_us: Option<u64>,
    ball: Value,
    obstacles: Value,
    robots: BTreeMap<(String, u64), RobotView>,
    last_command: Value,
    commands: u64,
    score: [u64; 2],
    stage: &'static str,
    heard_a: bool,
    /// Log time of the newest message applied, nanoseconds.
    pub t_ns: u64,
    pub messages: u64,
}

fn team_index(t: &str) -> usize {
    usize::from(t == "B")
}

impl ViewModel {
    /// One message heard on `key` at `log_ns`.
    pub fn apply(&mut self, key: &str, log_ns: u64, msg: &Value) {
        use crate::record::catalogue::Kind;
        self.t_ns = self.t_ns.max(log_ns);
        self.messages += 1;
        let robot_key = || {
            dynpush_proto::keys::parse_robot(key).map(|(t, id)| (t.as_str().to_owned(), id as u64))
        };
        match Kind::of_key(key) {
            Some(Kind::World) => {
                let w = &msg["body"];
                self.world_t_us = w["t_us"].as_u64().unwrap_or(0);
                self.first_world_t_us.get_or_insert(self.world_t_us);
                self.ball = w["ball"].clone();
                self.obstacles = w["obstacles"].clone();
                // A robot the world no longer has (a real game's silent team) is not drawn.
                for r in self.robots.values_mut() {
                    r.truth = Value::Null;
                }
                for r in w["robots"].as_array().into_iter().flatten() {
                    let k = (
                        r["team"].as_str().unwrap_or("?").to_owned(),
                        r["id"].as_u64().unwrap_or(0),
                    );
                    self.robots.entry(k).or_default().truth = r.clone();
                }
            }
            Some(Kind::Referee) => self.referee(key, msg),
            Some(Kind::Share) => {
                if let Some(k) = robot_key() {
                    self.robots.entry(k).or_default().share = msg["body"].clone();
                }
            }
            Some(Kind::Plan) => {
                if let Some(k) = robot_key() {
                    self.robots.entry(k).or_default().plan = msg["plan"].clone();
                }
            }
            Some(Kind::Status)
                if key == dynpush_proto::keys::sim_status() && !msg["field"].is_null() =>
            {
                self.field = msg["field"].clone();
            }
            Some(Kind::Status) if key == dynpush_proto::keys::sim_status() => {}
            Some(Kind::Status) => {
                if let Some(k) = robot_key() {
                    self.robots.entry(k).or_default().status = json!({
                        "role": msg["brain"]["team"]["role"].as_str().or(msg["role"].as_str()),
                        "skill": msg["brain"]["team"]["skill"],
                        "phase": msg["brain"]["phase"],
                        "push_state": msg["push_state"],
                        "motion": {
                            "hz": msg["motion"]["hz"],
                            "late_p99_us": msg["motion"]["late_p99_us"],
                            "late_max_us": msg["motion"]["late_max_us"],
                            "work_p99_us": msg["motion"]["work_p99_us"],
                        },
                        "bus": {
                            "loss_rate": msg["bus"]["loss_rate"],
                            "latency_p50_ms": msg["bus"]["latency_p50_ms"],
                            "latency_p99_ms": msg["bus"]["latency_p99_ms"],
                            "rejected": msg["bus"]["rejected"],
                        },
                        "team_world": msg["team_world"],
                    });
                }
            }
            _ => {}
        }
    }

    /// Team A's base station relays every command (B's the same ones): the score and stage
    /// come from A's channel alone so nothing counts twice; a drill without team A has none.
    fn referee(&mut self, key: &str, msg: &Value) {
        let team_a = key == dynpush_proto::keys::team_referee(dynpush_proto::Team::A);
        let b = &msg["body"];
        let command = b["command"].as_str().unwrap_or("?");
        let ours = b["for_us"].as_bool().unwrap_or(false);
        let receiver = if key.ends_with("/A/referee") {
            "A"
        } else {
            "B"
        };
        let for_team = match (ours, receiver) {
            (true, t) => t,
            (false, "A") => "B",
            _ => "A",
        };
        self.heard_a |= team_a;
        if !team_a && self.heard_a {
            return;
        }
        self.commands += 1;
        self.last_command = json!({"command": command, "team": for_team, "heard_on": receiver});
        match command {
            "GOAL" => self.score[team_index(for_team)] += 1,
            "FIRST_HALF" => self.stage = "first half",
            "HALF_TIME" => self.stage = "half time",
            "SECOND_HALF" => self.stage = "second half",
            "END_GAME" => self.stage = "end of game",
            _ => {}
        }
    }

    /// The frame the page draws. Only the `selected` robot (`A2`; `None`: every robot, for
    /// scripts) carries what it believes and plans: a page shows one robot's mind at a time,
    /// and all ten would make a frame ten times the size (76 kB, 1.9 MB/s at 25 Hz).
    pub fn frame(&self, selected: Option<&str>) -> Value {
        let robots: Vec<Value> = self
            .robots
            .iter()
            .map(|((team, id), r)| {
                let mind = selected.is_none_or(|s| s == format!("{team}{id}"));
                let mut status = r.status.clone();
                let mates = status
                    .as_object_mut()
                    .and_then(|o| o.remove("team_world"))
                    .unwrap_or(Value::Null);
                let mut v = json!({
                    "team": team,
                    "id": id,
                    "truth": r.truth,
                    "belief": {"role": r.share["role"]},
                    "status": status,
                });
                if mind {
                    v["belief"] = json!({
                        "pose": r.share["pose"],
                        "ball": r.share["ball"],
                        "obstacles": r.share["obstacles"],
                        "role": r.share["role"],
                        "push": r.share["push"],
                        "mates": mates,
                    });
                    v["plan"] = r.plan.clone();
                }
                v
            })
            .collect();
        json!({
            "t_ns": self.t_ns,
            "sim_t_us": self.world_t_us,
            // Seconds since the first ground truth this view saw.
            "clock_s": elapsed_s(self.world_t_us, self.first_world_t_us.unwrap_or(0)),
            "field": self.field,
            "ball": self.ball,
            "obstacles": self.obstacles,
            "robots": robots,
            "referee": {
                "last": self.last_command,
                "commands": self.commands,
                "stage": self.stage,
                "score": {"A": self.score[0], "B": self.score[1]},
            },
            "messages": self.messages,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::catalogue::Kind;
    use dynpush_proto::refbox::{Command, RefereeFrame};
    use dynpush_proto::{encode, keys, Envelope, Team};

    fn referee(m: &mut ViewModel, team: Team, command: Command, for_us: bool) {
        let frame = RefereeFrame {
            command,
            for_us,
            robot_id: None,
        };
        let bytes = encode(&Envelope::new(team, 0, 0, 5, frame));
        let key = keys::team_referee(team);
        m.apply(&key, 1, &Kind::Referee.to_json(&bytes).unwrap());
    }

    #[test]
    fn goals_count_once_for_the_team_that_scored() {
        let mut m = ViewModel::default();
        referee(&mut m, Team::A, Command::FirstHalf, false);
        // Both base stations relay the goal; B's copy must not count again.
        referee(&mut m, Team::A, Command::Goal, false);
        referee(&mut m, Team::B, Command::Goal, true);
        referee(&mut m, Team::A, Command::Goal, true);
        let f = m.frame(None);
        assert_eq!(f["referee"]["score"], json!({"A": 1, "B": 1}));
        assert_eq!(f["referee"]["stage"], "first half");
        assert_eq!(f["referee"]["last"]["command"], "GOAL");
    }
}
