//! A game's flow from its event log: how long the ball was in play (from each START to the
//! command that next stops play, by the RefBox's own clock stamps), the restarts by kind and
//! team, the goals. A penalty shoot-out's kicks are timed apart: they are not open play, and its
//! goals are not in the log as goals.

use std::collections::BTreeMap;

use dynpush_proto::refbox::Command;
use dynpush_proto::Team;
use serde::Serialize;

use super::EventLog;

/// One restart kind's count per team (A, B).
pub type Restart = [u32; 2];

#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct GameFlow {
    /// Ball in play in the halves and extra time, s.
    pub in_play_s: f64,
    /// The same per phase (`1st Half`, `2nd Half`, `Overtime - 1st Half`, …).
    pub in_play_by_phase_s: BTreeMap<String, f64>,
    /// From each START to the next STOP in a penalty shoot-out, s.
    pub shootout_s: f64,
    /// From the first command to the last, s.
    pub span_s: f64,
    /// Restarts given (kick-off, free kick, goal kick, throw-in, corner, penalty, dropped
    /// ball) by kind, per team; a dropped ball counts for both.
    pub restarts: BTreeMap<&'static str, Restart>,
    /// Goals given less goals taken back, per team.
    pub goals: [i32; 2],
    /// Yellow, double yellow and red cards, per team.
    pub cards: [u32; 2],
    /// The stretches of play in the halves and extra time, RefBox ms since the epoch.
    #[serde(skip)]
    pub in_play_ms: Vec<(u64, u64)>,
}

impl GameFlow {
    pub fn of(log: &EventLog) -> GameFlow {
        let mut f = GameFlow::default();
        let (Some(first), Some(last)) = (log.events.first(), log.events.last()) else {
            return f;
        };
        f.span_s = last.epoch_ms.saturating_sub(first.epoch_ms) as f64 * 1e-3;
        let mut started: Option<(u64, &str)> = None;
        for e in &log.events {
            let Some(c) = e.command else {
                continue;
            };
            let side = e.team.map(Team::index);
            match c {
                Command::Start => {
                    started.get_or_insert((e.epoch_ms, e.phase.as_str()));
                }
                Command::Stop
                | Command::HalfTime
                | Command::EndGame
                | Command::GameOver
                | Command::Reset
                | Command::Park => {
                    if let Some((t0, phase)) = started.take() {
                        // Stamps can go back on a real machine: such a stretch counts nothing.
                        let s = e.epoch_ms.saturating_sub(t0) as f64 * 1e-3;
                        if is_shootout(phase) {
                            f.shootout_s += s;
                        } else {
                            f.in_play_s += s;
                            f.in_play_ms.push((t0, e.epoch_ms.max(t0)));
                            *f.in_play_by_phase_s.entry(phase.to_string()).or_default() += s;
                        }
                    }
                }
                Command::Goal | Command::Subgoal => {
                    if let Some(k) = side {
                        f.goals[k] += if c == Command::Goal { 1 } else { -1 };
                    }
                }
                Command::YellowCard | Command::RedCard | Command::DoubleYellow => {
                    if let Some(k) = side {
                        f.cards[k] += 1;
                    }
                }
                _ => {}
            }
            if let Some(kind) = restart_kind(c) {
                let r = f.restarts.entry(kind).or_default();
                match side {
                    Some(k) => r[k] += 1,
                    None => {
                        r[0] += 1;
                        r[1] += 1;
                    }
                }
            }
        }
        f
    }

    /// Restarts a minute of play, all kinds and both teams together.
    pub fn restarts_per_min(&self) -> f64 {
        let n: u32 = self.restarts.values().map(|r| r[0] + r[1]).sum();
        per_min(f64::from(n), self.in_play_s)
    }

    /// Goals (both teams) a minute of play.
    pub fn goals_per_min(&self) -> f64 {
        per_min(f64::from(self.goals[0] + self.goals[1]), self.in_play_s)
    }
}

fn per_min(n: f64, s: f64) -> f64 {
    if s > 0.0 {
        n * 60.0 / s
    } else {
        0.0
    }
}

fn is_shootout(phase: &str) -> bool {
    phase.starts_with("Penalties")
}

fn restart_kind(c: Command) -> Option<&'static str> {
    Some(match c {
        Command::Kickoff => "kickoff",
        Command::Freekick => "freekick",
        Command::Goalkick => "goalkick",
        Command::Throwin => "throwin",
        Command::Corner => "corner",
        Command::Penalty => "penalty",
        Command::DropBall => "dropped_ball",
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn play_runs_from_start_to_what_stops_it_and_the_shootout_apart() {
        let text = "1000000000000,00:00(00:00),Pre-Game,K,CYAN Kickoff\n\
            1000000001000,00:00(00:00),1st Half,s,START\n\
            1000000011000,00:10(00:10),1st Half - STOP,S,STOP\n\
            1000000012000,00:11(00:10),1st Half - STOP,a,MAGENTA Goal+\n\
            1000000013000,00:12(00:10),1st Half - STOP,N,Dropped Ball\n\
            1000000014000,00:13(00:10),1st Half,s,START\n\
            1000000020000,00:19(00:16),Halftime,h,Halftime\n\
            1000000030000,00:00(00:00),Penalties,s,START\n\
            1000000034000,00:04(00:00),Penalties/STOP,S,STOP\n\
            1000000035000,00:05(00:00),Penalties/STOP,D,CYAN Goal-\n";
        let f = GameFlow::of(&EventLog::parse(text.as_bytes()).unwrap());
        assert!((f.in_play_s - 16.0).abs() < 1e-9, "{f:?}");
        assert_eq!(
            f.in_play_ms,
            [
                (1_000_000_001_000, 1_000_000_011_000),
                (1_000_000_014_000, 1_000_000_020_000)
            ]
        );
        assert!((f.shootout_s - 4.0).abs() < 1e-9);
        assert!((f.span_s - 35.0).abs() < 1e-9);
        assert_eq!(f.goals, [-1, 1]);
        assert_eq!(f.restarts["kickoff"], [1, 0]);
        assert_eq!(f.restarts["dropped_ball"], [1, 1]);
        assert!((f.goals_per_min() - 0.0).abs() < 1e-9);
        assert!((f.restarts_per_min() - 3.0 * 60.0 / 16.0).abs() < 1e-9);
    }
}
