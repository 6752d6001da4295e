//! Replays a robot's recorded ticks into a fresh brain and compares what comes out with what
//! the robot did, tick for tick: the brain is a pure function of its inputs and its clock
//! (docs/src/architecture/overview.md), and this is where that claim is checked on a real run.

use serde::Serialize;

use super::trace::{BootSpec, TickRecord};
use crate::brain::Inbox;

#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "verdict", rename_all = "snake_case")]
pub enum Rerun {
    Identical {
        ticks: u64,
    },
    Differs {
        tick: u64,
        now_us: u64,
        /// The first differing field, as a JSON path (`cmd.vx_mps`, `share.ball.pos[0]`).
        field: String,
        recorded: String,
        rerun: String,
    },
}

#[derive(Debug, thiserror::Error)]
pub enum RerunError {
    #[error("the robot's brain cannot be built from its boot record: {0}")]
    Boot(#[from] crate::scenario::ScenarioError),
    #[error("the trace has no ticks")]
    Empty,
    #[error("the trace starts at tick {0}, not 0: the recording began after the robot did")]
    LateStart(u64),
    #[error("ticks {after} to {next} are missing from the trace (lost on the bus?)")]
    Gap { after: u64, next: u64 },
}

/// Feeds `ticks` (in order) to the brain `boot` describes, through the same `Inbox` the motion
/// loop uses.
pub fn rerun<'a>(
    boot: &BootSpec,
    ticks: impl IntoIterator<Item = &'a TickRecord>,
) -> Result<Rerun, RerunError> {
    let (_, mut brain) = boot.brain()?;
    let mut inbox = Inbox::default();
    let mut expected = 0u64;
    for t in ticks {
        if t.tick != expected {
            return Err(if expected == 0 {
                RerunError::LateStart(t.tick)
            } else {
                RerunError::Gap {
                    after: expected - 1,
                    next: t.tick,
                }
            });
        }
        expected += 1;
        for i in &t.inputs {
            inbox.push(i.clone());
        }
        let out = inbox.tick(&mut brain, t.now_us);
        let same = out.cmd == t.cmd && bits(&out.cmd) == bits(&t.cmd) && out.share == t.share;
        if !same {
            let recorded = serde_json::json!({"cmd": t.cmd, "share": t.share});
            let got = serde_json::json!({"cmd": out.cmd, "share": out.share});
            let (field, a, b) = first_difference(&recorded, &got, String::new())
                .unwrap_or_else(|| ("cmd (sign of a zero)".into(), recorded.clone(), got.clone()));
            return Ok(Rerun::Differs {
                tick: t.tick,
                now_us: t.now_us,
                field,
                recorded: a.to_string(),
                rerun: b.to_string(),
            });
        }
    }
    if expected == 0 {
        return Err(RerunError::Empty);
    }
    Ok(Rerun::Identical { ticks: expected })
}

fn bits(c: &dynpush_proto::robot_to_sim::RobotCommand) -> [u64; 4] {
    [
        c.vx_mps.to_bits(),
        c.vy_mps.to_bits(),
        c.omega_radps.to_bits(),
        c.kick_effort.to_bits(),
    ]
}

/// The path of the first leaf where `a` and `b` differ, with both values.
fn first_difference(
    a: &serde_json::Value,
    b: &serde_json::Value,
    path: String,
) -> Option<(String, serde_json::Value, serde_json::Value)> {
    use serde_json::Value::{Array, Object};
    match (a, b) {
        (Object(x), Object(y)) => {
            let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            keys.into_iter().find_map(|k| {
                let null = serde_json::Value::Null;
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                first_difference(x.get(k).unwrap_or(&null), y.get(k).unwrap_or(&null), p)
            })
        }
        (Array(x), Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (p, q))| first_difference(p, q, format!("{path}[{i}]"))),
        _ if a == b => None,
        _ => Some((path, a.clone(), b.clone())),
    }
}
