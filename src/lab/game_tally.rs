//! The figures of a whole game (issue 12), counted from the world's ground truth and the
//! brains' own states, the same way in the lab and in a match: per team goals, shots, passes
//! tried and completed, pushes tried and scored, possession, set pieces taken, role conflicts;
//! per robot the share of time in each role.

use std::collections::BTreeMap;

use dynpush_proto::Team;
use serde::Serialize;

use super::push_fate::{self, PushFate, PushFollower, PushTouch, Touch};
use super::push_reaction::ReactionWatch;
use crate::brain::Brain;
use crate::strategy::{BallSkill, RoleAgreement, TeamFrame, TeamRole};
use crate::world::{Event, EventKind, World};

/// Roles and conflicts are sampled this often (sim seconds).
pub const SAMPLE_S: f64 = 0.1;

#[derive(Debug, Clone, Default, Serialize, serde::Deserialize, PartialEq)]
pub struct TeamFigures {
    pub goals: u32,
    pub shots: u32,
    pub passes_tried: u32,
    pub passes_completed: u32,
    pub pushes_tried: u32,
    pub pushes_scored: u32,
    /// Pushes the passer declined (no clear depth pass in time), not counted as tried.
    pub pushes_declined: u32,
    /// What became of each push tried (`push_fate.rs`): intercepted, scored, saved, ...
    pub push_fates: BTreeMap<String, u32>,
    /// Every push made (its pass met by a teammate): the world at the touch and its fate.
    pub push_touches: Vec<PushTouch>,
    /// Seconds of running play with the ball held, or last held, by this team.
    pub possession_s: f64,
    pub possession_share: f64,
    pub set_pieces: u32,
    /// Times the team fell into a role conflict: two ball players, or none while the ball
    /// is free and play is on.
    pub role_conflicts: u32,
    /// Seconds spent in such a conflict (sampled every 100 ms): two or more ball players, and
    /// none while the ball was free.
    pub conflict_s: f64,
    pub double_ball_player_s: f64,
    pub no_ball_player_s: f64,
}

impl TeamFigures {
    /// Sums another game's counts and seconds into these (the shares are the caller's).
    pub fn add(&mut self, o: &TeamFigures) {
        self.goals += o.goals;
        self.shots += o.shots;
        self.passes_tried += o.passes_tried;
        self.passes_completed += o.passes_completed;
        self.pushes_tried += o.pushes_tried;
        self.pushes_scored += o.pushes_scored;
        self.pushes_declined += o.pushes_declined;
        for (k, n) in &o.push_fates {
            *self.push_fates.entry(k.clone()).or_insert(0) += n;
        }
        self.push_touches.extend_from_slice(&o.push_touches);
        self.possession_s += o.possession_s;
        self.set_pieces += o.set_pieces;
        self.role_conflicts += o.role_conflicts;
        self.conflict_s += o.conflict_s;
        self.double_ball_player_s += o.double_ball_player_s;
        self.no_ball_player_s += o.no_ball_player_s;
    }
}

#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq)]
pub struct RobotFigures {
    pub name: String,
    /// Share of running play in each role.
    pub roles: BTreeMap<String, f64>,
}

#[derive(Debug, Clone)]
pub struct GameTally {
    pub teams: [TeamFigures; 2],
    role_s: Vec<[f64; 6]>,
    names: Vec<String>,
    teams_of: Vec<Team>,
    last_holder: Option<usize>,
    last_possessor: Option<Team>,
    open_pass: Option<(Team, usize)>,
    push_follower: PushFollower,
    /// The touch of the push followed, until its fate is known.
    pending_touch: Option<PushTouch>,
    /// The defence's answer to that push, followed until its fate.
    reaction: Option<ReactionWatch>,
    agreement: [RoleAgreement; 2],
    pub running_s: f64,
}

/// Whether the brain's team play has it keep goal now.
fn plays_keeper(b: &Brain) -> bool {
    b.team_play().and_then(|tp| tp.role) == Some(TeamRole::Keeper)
}

impl GameTally {
    pub fn new(world: &World) -> Self {
        GameTally {
            teams: Default::default(),
            role_s: vec![[0.0; 6]; world.robots.len()],
            names: world.robots.iter().map(|r| r.name()).collect(),
            teams_of: world.robots.iter().map(|r| r.team).collect(),
            last_holder: None,
            last_possessor: None,
            open_pass: None,
            push_follower: PushFollower::default(),
            pending_touch: None,
            reaction: None,
            agreement: [RoleAgreement::default(); 2],
            running_s: 0.0,
        }
    }

    fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Counts a push's fate, with its touch when it was made.
    fn push_fate(&mut self, fate: Option<(Team, PushFate)>) {
        if let Some((team, f)) = fate {
            push_fate::count(&mut self.teams[team.index()].push_fates, f);
            if let Some(mut t) = self.pending_touch.take() {
                t.fate = Some(f);
                if let Some(w) = self.reaction.take() {
                    [t.keeper_reaction, t.defender_reaction] = w.reactions();
                }
                self.teams[team.index()].push_touches.push(t);
            }
        }
    }

    /// One call of the push follower: when the push's pass was met in it, the world then is
    /// the push's touch; a fate it ended is counted.
    fn follow(
        &mut self,
        world: &World,
        brains: &[Brain],
        t_s: f64,
        call: impl FnOnce(&mut PushFollower) -> Option<(Team, PushFate)>,
    ) {
        let before = self.push_follower.pushed();
        let ended = call(&mut self.push_follower);
        if before.is_none() {
            if let Some((team, kicked_s)) = self.push_follower.pushed() {
                let defending = (0..brains.len()).filter(|&i| self.teams_of[i] != team);
                let keeper = defending.clone().find(|&i| plays_keeper(&brains[i]));
                let defenders: Vec<usize> = defending.filter(|&i| Some(i) != keeper).collect();
                let line_y = world
                    .field
                    .goal_centre(TeamFrame::of(team).attacked_goal())
                    .y;
                self.reaction =
                    ReactionWatch::start(world, brains, t_s, world.ball.vel, keeper, &defenders);
                self.pending_touch = Some(PushTouch::at(
                    t_s,
                    t_s - kicked_s,
                    world.ball.pos,
                    world.ball.vel,
                    line_y,
                    keeper.map(|i| world.robots[i].pose.pos),
                ));
            }
        }
        self.push_fate(ended);
    }

    fn touch(&self, i: usize, brains: &[Brain]) -> Touch {
        Touch {
            robot: i,
            team: self.teams_of[i],
            keeper: plays_keeper(&brains[i]),
        }
    }

    /// The events of one step, with the brains as they were when they decided it.
    pub fn on_step(&mut self, world: &World, brains: &[Brain], events: &[Event], t_s: f64) {
        for e in events {
            let who = e.robot.as_deref().and_then(|n| self.index_of(n));
            match e.kind {
                EventKind::Kick => {
                    let Some(i) = who else { continue };
                    let team = self.teams_of[i];
                    let b = &brains[i];
                    if b.push_side() == Some(TeamRole::AttackerMain) {
                        self.teams[team.index()].pushes_tried += 1;
                        self.open_pass = None;
                        self.follow(world, brains, t_s, |f| f.kicked(team, i, t_s));
                        continue;
                    }
                    let touch = self.touch(i, brains);
                    self.follow(world, brains, t_s, |f| f.touched(touch));
                    let skill = b
                        .team_play()
                        .and_then(|tp| tp.ball_play().last_kick)
                        .map(|(s, _)| s);
                    match skill {
                        Some(BallSkill::Pass) => {
                            self.teams[team.index()].passes_tried += 1;
                            self.open_pass = Some((team, i));
                        }
                        _ => {
                            self.teams[team.index()].shots += 1;
                            self.open_pass = None;
                        }
                    }
                }
                EventKind::Contact => {
                    if let Some(i) = who {
                        let touch = self.touch(i, brains);
                        self.follow(world, brains, t_s, |f| f.touched(touch));
                    }
                }
                EventKind::Goal => {
                    let Some(team) = e.team else { continue };
                    let mut push_goal = false;
                    self.follow(world, brains, t_s, |f| {
                        let (ended, counts) = f.goal(team, t_s);
                        push_goal = counts;
                        ended
                    });
                    self.teams[team.index()].goals += 1;
                    if push_goal {
                        self.teams[team.index()].pushes_scored += 1;
                    }
                    self.open_pass = None;
                }
                EventKind::Out => {
                    self.follow(world, brains, t_s, PushFollower::out);
                    self.open_pass = None;
                }
            }
        }
        if let Some(w) = &mut self.reaction {
            w.step(world, brains, t_s);
        }
        self.follow(world, brains, t_s, |f| f.tick(t_s, world.ball.in_play));
        let holder = world.ball.held_by;
        if holder != self.last_holder {
            if let Some(h) = holder {
                let touch = self.touch(h, brains);
                self.follow(world, brains, t_s, |f| f.touched(touch));
                let team = self.teams_of[h];
                self.last_possessor = Some(team);
                if let Some((pt, kicker)) = self.open_pass.take() {
                    if pt == team && kicker != h {
                        self.teams[team.index()].passes_completed += 1;
                    }
                }
            }
            self.last_holder = holder;
        }
    }

    /// A set piece given to `team`.
    pub fn set_piece(&mut self, team: Team) {
        self.teams[team.index()].set_pieces += 1;
    }

    /// One sample of running play, `dt_s` long: possession, roles, conflicts.
    pub fn sample(&mut self, world: &World, brains: &[Brain], dt_s: f64) {
        self.running_s += dt_s;
        if let Some(t) = self.last_possessor {
            self.teams[t.index()].possession_s += dt_s;
        }
        let mut ball_players = [0usize; 2];
        for (i, b) in brains.iter().enumerate() {
            let slot = match b.team_play().and_then(|tp| tp.role) {
                Some(r) => r.index(),
                None => 5,
            };
            self.role_s[i][slot] += dt_s;
            if b.team_play().and_then(|tp| tp.role) == Some(TeamRole::AttackerMain) {
                ball_players[self.teams_of[i].index()] += 1;
            }
        }
        let holder_team = world.ball.held_by.map(|h| self.teams_of[h]);
        for t in [Team::A, Team::B] {
            let k = t.index();
            let has_team = brains
                .iter()
                .zip(&self.teams_of)
                .any(|(b, bt)| *bt == t && b.team_play().is_some());
            let free = world.ball.in_play && holder_team.is_none_or(|h| h == t);
            let a = &mut self.agreement[k];
            if has_team {
                a.sample(ball_players[k], free, dt_s);
            } else {
                a.pause();
            }
            let f = &mut self.teams[k];
            f.role_conflicts = a.conflicts;
            f.conflict_s = a.conflict_s;
            f.double_ball_player_s = a.double_ball_player_s;
            f.no_ball_player_s = a.no_ball_player_s;
        }
    }

    pub fn finish(&mut self) -> Vec<RobotFigures> {
        let ended = self.push_follower.end();
        self.push_fate(ended);
        let total: f64 = self.teams.iter().map(|t| t.possession_s).sum();
        for t in &mut self.teams {
            t.possession_share = if total > 0.0 {
                t.possession_s / total
            } else {
                0.0
            };
        }
        self.names
            .iter()
            .zip(&self.role_s)
            .map(|(name, s)| {
                let all: f64 = s.iter().sum();
                let mut roles = BTreeMap::new();
                for (k, secs) in s.iter().enumerate() {
                    if *secs > 0.0 {
                        let n = TeamRole::ALL.get(k).map_or("-", |r| r.name());
                        roles.insert(n.to_string(), secs / all.max(1e-9));
                    }
                }
                RobotFigures {
                    name: name.clone(),
                    roles,
                }
            })
            .collect()
    }
}
