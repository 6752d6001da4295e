//! A real game's logs as the live view's messages (`view::ViewModel` takes them as it takes a
//! recording's): each team's robots, balls and obstacles from its worldstate log, the referee's
//! commands and the score from the event log, on the RefBox's own clock.
//!
//! Each team's base station reports in its own frame, the one where it attacks +y: in the 2016
//! game both teams' robots stand at −y before every kick-off, each in its own half. The view
//! draws team A's frame, so team B's reports are turned half a turn (x, y → −x, −y; heading
//! + π), and A attacks +y, B −y, all game long.

use serde_json::{json, Value};

use dynpush_proto::refbox::RefereeFrame;
use dynpush_proto::{keys, Envelope, Team};

use super::{EventLog, WsFrame, WsLog};
use crate::field::Field;
use crate::geom::wrap_angle;

/// The view's world is built anew at most this often (the logs' worldstates come at ≈ 10 Hz a
/// team; the view draws at 25 Hz).
const WORLD_PERIOD_MS: u64 = 100;
/// A team whose base station has been silent this long is no longer drawn.
const SILENT_TEAM_MS: u64 = 2_000;
/// A ball not reported again within this long is no longer drawn.
const BALL_MS: u64 = 1_000;
/// MSL robots are at most 52 cm across; the logs give obstacles as points.
const OBSTACLE_RADIUS_M: f64 = 0.25;

/// A message for the view: its key, its time (ns on the RefBox's clock), its JSON.
pub type ViewMessage = (String, u64, Value);

/// The game's messages in time order, and the field they were drawn on.
pub fn view_feed(events: &EventLog, teams: &[(Team, &WsLog)]) -> (Vec<ViewMessage>, Field) {
    let field = field_of(teams);
    let mut out = Vec::new();
    for e in &events.events {
        let Some(command) = e.command else { continue };
        // One channel carries every command (A's), as a base station relays them: for_us says
        // whether team A is its target, so the score counts for the right team.
        let frame = RefereeFrame {
            command,
            for_us: e.team != Some(Team::B),
            robot_id: None,
        };
        let env = Envelope::new(Team::A, 0, e.line as u32, e.epoch_ms * 1000, frame);
        out.push((
            keys::team_referee(Team::A),
            e.epoch_ms * 1_000_000,
            serde_json::to_value(env).unwrap_or(Value::Null),
        ));
    }
    out.extend(worlds(teams));
    out.sort_by_key(|m| m.1);
    if let Some(first) = out.first().map(|m| m.1) {
        out.insert(
            0,
            (
                keys::sim_status(),
                first,
                json!({ "scenario": "RefBox logs", "field": field }),
            ),
        );
    }
    (out, field)
}

/// The smallest of the MSL's fields that holds the robots' reported positions (99 % of them
/// within its lines and run-off; the 2016 game needs the 22 × 14 m field).
fn field_of(teams: &[(Team, &WsLog)]) -> Field {
    let small = Field::MSL2014;
    let (hx, hy) = (
        small.half_width() + small.runoff_m,
        small.half_length() + small.runoff_m,
    );
    let (mut all, mut outside) = (0u64, 0u64);
    for (_, log) in teams {
        for r in log.frames.iter().flat_map(|f| &f.robots) {
            if let Some([x, y]) = r.pos {
                all += 1;
                outside += u64::from(x.abs() > hx || y.abs() > hy);
            }
        }
    }
    if outside * 100 > all {
        Field::MSL2023
    } else {
        small
    }
}

/// A point of `team`'s report in team A's frame.
fn to_a(team: Team, [x, y]: [f64; 2]) -> [f64; 2] {
    match team {
        Team::A => [x, y],
        Team::B => [-x, -y],
    }
}

fn worlds(teams: &[(Team, &WsLog)]) -> Vec<ViewMessage> {
    let mut frames: Vec<(u64, usize, &WsFrame)> = teams
        .iter()
        .enumerate()
        .flat_map(|(i, (_, log))| log.frames.iter().map(move |f| (f.t_ms, i, f)))
        .collect();
    // Stable: a team's frames whose stamps went back keep their order among equals.
    frames.sort_by_key(|(t, i, _)| (*t, *i));
    // Each team's newest frame so far.
    let mut latest: Vec<Option<&WsFrame>> = vec![None; teams.len()];
    let mut out = Vec::new();
    let world = |t_ms: u64, latest: &[Option<&WsFrame>]| {
        (
            keys::sim_world(),
            t_ms * 1_000_000,
            world_at(t_ms, teams, latest),
        )
    };
    // A world at most every period, and one more at the last instant before a new period opens
    // if frames came since (so a team's last frame before its base station fell silent is
    // shown); the frames of one instant are all taken before a world is made of it.
    let (mut next_ms, mut pending) = (0, None);
    for instant in frames.chunk_by(|a, b| a.0 == b.0) {
        let t_ms = instant[0].0;
        if t_ms >= next_ms {
            if let Some(t) = pending.take() {
                out.push(world(t, &latest));
            }
        }
        for (_, i, f) in instant {
            latest[*i] = Some(*f);
        }
        if t_ms >= next_ms {
            out.push(world(t_ms, &latest));
            next_ms = t_ms + WORLD_PERIOD_MS;
        } else {
            pending = Some(t_ms);
        }
    }
    if let Some(t) = pending {
        out.push(world(t, &latest));
    }
    out
}

fn world_at(t_ms: u64, teams: &[(Team, &WsLog)], latest: &[Option<&WsFrame>]) -> Value {
    let mut robots = Vec::new();
    let mut obstacles = Vec::new();
    let mut ball: Option<(u64, [f64; 2])> = None;
    for ((team, _), l) in teams.iter().zip(latest) {
        let Some(f) = l.filter(|f| t_ms.saturating_sub(f.t_ms) <= SILENT_TEAM_MS) else {
            continue;
        };
        for r in &f.robots {
            let Some(pos) = r.pos else { continue };
            let [x, y] = to_a(*team, pos);
            let [vx, vy] = to_a(*team, r.vel.unwrap_or([0.0, 0.0]));
            let turn = if *team == Team::B {
                std::f64::consts::PI
            } else {
                0.0
            };
            robots.push(json!({
                "team": team, "id": r.id, "x_m": x, "y_m": y,
                "heading_rad": wrap_angle(r.heading_rad.unwrap_or(0.0) + turn),
                "vx_mps": vx, "vy_mps": vy, "omega_radps": 0.0,
            }));
        }
        for o in &f.obstacles {
            let [x, y] = to_a(*team, *o);
            obstacles.push(json!({ "x_m": x, "y_m": y, "radius_m": OBSTACLE_RADIUS_M }));
        }
        if let Some(b) = f.balls.first() {
            let fresh = t_ms.saturating_sub(f.t_ms) <= BALL_MS;
            if fresh && ball.is_none_or(|(t, _)| f.t_ms > t) {
                ball = Some((f.t_ms, to_a(*team, *b)));
            }
        }
    }
    let ball = ball.map_or(
        Value::Null,
        |(_, [x, y])| json!({ "x_m": x, "y_m": y, "vx_mps": 0.0, "vy_mps": 0.0 }),
    );
    json!({ "body": {
        "t_us": t_ms * 1000, "ball": ball, "robots": robots, "obstacles": obstacles,
        "ball_holder": null, "last_touch": null,
    }})
}

#[cfg(test)]
mod tests {
    use super::*;

    // Stamps are ms since the epoch (at least ten digits, as the RefBox writes them).
    const T0: u64 = 1_467_553_000_000;
    const EVENTS: &str = "New BaseStation @ 10.0.0.1\n\
        1467553001000,00:00(00:00),Pre-Game,S,STOP\n\
        1467553002000,00:00(00:00),Pre-Game,1,1st half\n\
        1467553003000,00:01(00:00),1st Half - STOP,K,KickOff Cyan\n\
        1467553004000,00:02(00:00),1st Half - STOP,s,START\n\
        1467553005000,00:03(00:01),1st Half,a,Goal+ Magenta\n";

    fn ws(team: &str, frames: &[(u64, f64, f64)]) -> WsLog {
        let body: Vec<String> = frames
            .iter()
            .map(|(t, x, y)| {
                format!(
                    r#"{{"teamName": "{team}", "timestamp": {}, "gametimeMs": 0, "worldstate": {{
                    "robots": [{{"id": 3, "pose": [{x}, {y}, 0.5], "velocity": [1.0, 0.0, 0.0]}}],
                    "balls": [{{"position": [1.0, 2.0, 0.0], "confidence": 1.0}}],
                    "obstacles": [{{"position": [0.5, -0.5]}}]}}}}"#,
                    T0 + t
                )
            })
            .collect();
        WsLog::parse(format!("[{}]", body.join(",")).as_bytes()).unwrap()
    }

    #[test]
    fn team_b_is_drawn_in_team_a_s_frame_and_the_score_follows_the_goals() {
        let events = EventLog::parse(EVENTS.as_bytes()).unwrap();
        let a = ws("Cyan", &[(1500, -1.0, -2.0), (4500, -1.0, -1.0)]);
        let b = ws("Magenta", &[(1550, -1.0, -3.0)]);
        let (msgs, field) = view_feed(&events, &[(Team::A, &a), (Team::B, &b)]);
        assert_eq!(field, Field::MSL2014);
        assert_eq!(msgs[0].0, keys::sim_status());
        assert!(msgs.windows(2).all(|w| w[0].1 <= w[1].1), "in time order");
        let mut view = crate::view::ViewModel::default();
        for (k, t, v) in msgs.iter().filter(|m| m.1 <= (T0 + 4_600) * 1_000_000) {
            view.apply(k, *t, v);
        }
        let frame = view.frame(None);
        let robots = frame["robots"].as_array().unwrap();
        let drawn = |team: &str| {
            robots
                .iter()
                .find(|r| r["team"] == team && !r["truth"].is_null())
                .map(|r| (r["truth"]["x_m"].clone(), r["truth"]["y_m"].clone()))
        };
        assert_eq!(drawn("A"), Some((json!(-1.0), json!(-1.0))), "{frame}");
        // B's frame was 3 s old at 4.5 s: no longer drawn; before that, turned half a turn.
        assert_eq!(drawn("B"), None, "{frame}");
        let mut early = crate::view::ViewModel::default();
        for (k, t, v) in msgs.iter().filter(|m| m.1 <= (T0 + 1_600) * 1_000_000) {
            early.apply(k, *t, v);
        }
        let frame = early.frame(None);
        let b = frame["robots"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["team"] == "B")
            .cloned()
            .unwrap();
        assert_eq!(
            (b["truth"]["x_m"].clone(), b["truth"]["y_m"].clone()),
            (json!(1.0), json!(3.0))
        );
        assert_eq!(b["truth"]["vx_mps"], json!(-1.0));
        // The goal was Magenta's (team B).
        let mut all = crate::view::ViewModel::default();
        for (k, t, v) in &msgs {
            all.apply(k, *t, v);
        }
        assert_eq!(all.frame(None)["referee"]["score"], json!({"A": 0, "B": 1}));
    }
}
