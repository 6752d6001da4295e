//! A whole refereed game in lockstep (issue 12): two teams of brains, the world, and the
//! automatic referee through the MSL game state machine, on one logical clock. The same
//! brains, referee and rules the processes of `dynpush match --format 5v5` run; headless, many
//! in parallel, deterministic per seed.

use std::time::Instant;

use dynpush_proto::refbox::{Command, RefereeFrame};
use dynpush_proto::Team;
use serde::Serialize;

use super::game_motion::GameMotion;
use super::game_tally::{GameTally, RobotFigures, TeamFigures, SAMPLE_S};
use crate::clock::micros_to_s;
use crate::config::TeamSetup;
use crate::msl_log::TeamMotion;
use crate::refbox::{apply, AutoRef, AutoRefStats, Change, GameState, Phase};
use crate::scenario::Scenario;
use crate::sim::{Lockstep, RunOptions};
use crate::world::DT_US;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GameOptions {
    pub half_s: f64,
    pub teams: [TeamSetup; 2],
    pub faults: crate::bus::Faults,
}

/// One referee command as sent, with its sim time.
#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq)]
pub struct Sent {
    pub t_s: f64,
    pub command: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub team: Option<Team>,
}

#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq)]
pub struct GameReport {
    pub seed: u64,
    pub teams: [TeamSetup; 2],
    /// Goals of A and B, as the referee counted them.
    pub score: [u32; 2],
    pub figures: [TeamFigures; 2],
    pub robots: Vec<RobotFigures>,
    pub referee: AutoRefStats,
    /// The referee's commands, in order.
    pub commands: Vec<Sent>,
    /// END_GAME was reached (a game that did not is stuck).
    pub ended: bool,
    pub sim_time_s: f64,
    pub running_s: f64,
    pub wall_time_s: f64,
    /// Commands the game state machine refused (a referee bug if ever non-zero).
    pub rejected: u32,
    /// Team A's and team B's motion in play, as their worldstate logs would show it (reports
    /// written before it was kept read as none).
    #[serde(default)]
    pub motion: Box<[TeamMotion; 2]>,
}

/// Plays the game to END_GAME (or to a hard cap of two halves plus ten minutes of stoppages).
pub fn play_game(scn: &Scenario, o: &GameOptions) -> GameReport {
    play_game_watched(scn, o, |_, _| {})
}

/// `play_game`, with `watch` called after every step (a trace, a viewer, a bench timing the
/// brains); a watcher only looks, or the game is no longer the one its seed plays.
pub fn play_game_watched(
    scn: &Scenario,
    o: &GameOptions,
    mut watch: impl FnMut(&mut Lockstep, &GameState),
) -> GameReport {
    let started = Instant::now();
    let mut ls = Lockstep::with_options(
        scn,
        &RunOptions {
            planner: o.teams[0].planner,
            faults: o.faults,
            teams: Some(o.teams),
            hardware: Vec::new(),
        },
    );
    for b in &mut ls.brains {
        b.wait_for_start();
    }
    let mut referee = AutoRef::for_game(scn.field, o.half_s);
    let mut game = GameState::default();
    let mut tally = GameTally::new(&ls.side.world);
    let mut commands = Vec::new();
    let mut rejected = 0;
    let mut motion = GameMotion::default();
    let cap_steps = ((2.0 * o.half_s + 600.0) * 1e6 / DT_US as f64) as u64;
    let sample_every = (SAMPLE_S * 1e6 / DT_US as f64).round() as u64;
    for step in 0..cap_steps {
        let events = ls.step().to_vec();
        let t_s = crate::clock::micros_to_s(ls.now_us());
        tally.on_step(&ls.side.world, &ls.brains, &events, t_s);
        if step % sample_every == 0 {
            let running = game.phase == Phase::Running;
            if running {
                tally.sample(&ls.side.world, &ls.brains, SAMPLE_S);
            }
            motion.sample(&ls, t_s, running);
        }
        watch(&mut ls, &game);
        if !ls.side.referee_looks() {
            continue;
        }
        let whistle = referee.look_at_world(t_s, &ls.side.referee_view());
        if let Some(p) = whistle.place_ball {
            ls.side.world.place_ball(p);
        }
        for change in &whistle.changes {
            let (next, outs) = match apply(&game, change) {
                Ok(x) => x,
                Err(_) => {
                    rejected += 1;
                    continue;
                }
            };
            game = next;
            if let Change::Command {
                command,
                team: Some(t),
                ..
            } = change
            {
                if crate::strategy::SetPiece::from_command(*command).is_some() {
                    tally.set_piece(*t);
                }
            }
            for out in outs {
                commands.push(Sent {
                    t_s,
                    command: out.command.wire(),
                    team: out.target,
                });
                ls.referee(|b| RefereeFrame {
                    command: out.command,
                    for_us: out.target.is_none_or(|t| t == b.config().team),
                    robot_id: out.robot,
                });
            }
        }
        if game.phase == Phase::EndGame {
            break;
        }
    }
    let robots = tally.finish();
    // The referee's count is the score (a goal the world saw as the ball left the field in a
    // stoppage does not count).
    for (k, f) in tally.teams.iter_mut().enumerate() {
        f.goals = game.score[k];
    }
    for b in &ls.brains {
        let k = b.config().team.index();
        tally.teams[k].pushes_declined += b.push_declines;
    }
    GameReport {
        seed: scn.seed,
        teams: o.teams,
        score: game.score,
        figures: tally.teams.clone(),
        robots,
        referee: referee.stats(),
        ended: game.phase == Phase::EndGame,
        sim_time_s: micros_to_s(ls.now_us()),
        running_s: tally.running_s,
        wall_time_s: started.elapsed().as_secs_f64(),
        rejected,
        commands,
        motion: Box::new(motion.teams),
    }
}

/// Whether a command of the referee's flow (the parts of the game) was sent.
pub fn flow(report: &GameReport) -> Vec<&str> {
    report
        .commands
        .iter()
        .map(|c| c.command.as_str())
        .filter(|c| {
            [
                Command::FirstHalf,
                Command::HalfTime,
                Command::SecondHalf,
                Command::EndGame,
            ]
            .iter()
            .any(|k| k.wire() == *c)
        })
        .collect()
}
