//! Our restart as a set play: the depth pass + dynamic push prepared while the referee waits.
//!
//! In open play the lane of a chosen push closes before the pusher is ready (157 of 164 plans
//! dropped in 8 games lost their pass lane; README, *Five against five*). At our restart the
//! opponents keep 3 m off the ball until it moves, and the seconds between the set piece and
//! START are seconds the pusher can spend getting to where the pass will go. The assist runs
//! the passer's own spot search (the same mu-field, the same spots a push can turn into the
//! open goal, the same plan) from where it stands and waits at the waiting pose of the first
//! spot that has a plan; from there the passer's search at START finds a spot the pusher
//! reaches before the ball, so the pass goes at once (`Passer::pusher_in_time`).

use super::super::{SetPiece, TeamPlayInput, SLICES_PER_DECISION};
use crate::clock::Micros;
use crate::config::{BrainConfig, Planner};
use crate::field::GoalSide;
use crate::fusion::BallEstimate;
use crate::geom::{Circle, Pose2, Vec2};
use crate::mu::Peak;
use crate::play::{
    dynpush_plan, report_plan, PassRace, PlanGeometry, SlicedSpots, SpotQuery,
    GAME_CHECKS_PER_TICK, GAME_ROWS_PER_TICK, PASS_RUN_UP,
};

/// The waiting pose is searched again this often while the restart is prepared.
pub const SET_PLAY_PERIOD_US: Micros = 250_000;
/// Spots tried for a plan, as the passer's own search does.
const CANDIDATES: usize = 12;
/// The farthest waiting pose the assist is sent to: the referee starts a restart 2 s after
/// giving it once the distances are kept, and the passer declines a push not under way 3 s
/// after choosing it (a robot covers ≈ 3 m from rest in 2 s at this machine's limits).
const REACH_M: f64 = 3.0;

/// The restarts prepared as a push: those taken in the field. Not the kick-off (every robot
/// stays in its own half until START, and the push's spots are in theirs) nor the goal kick
/// (the ball deep in our half, where no push is chosen).
pub fn is_set_play(kind: SetPiece) -> bool {
    matches!(
        kind,
        SetPiece::FreeKick | SetPiece::ThrowIn | SetPiece::Corner
    )
}

/// The push a restart is prepared for: the spot the pass goes to and where the pusher waits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetPlay {
    pub spot: Vec2,
    pub wait: Pose2,
}

/// The set play for the depth pass from `ball` to the assist standing at `pusher`, whose field
/// spot is `anchor`, pushing at `attacked`'s goal past `obstacles`: the best spot with a plan
/// whose waiting pose is within `REACH_M`; `None` when there is none. The search starts from the
/// anchor, not from where the assist stands: from its waiting pose the mu-field (whose lane runs
/// from the pusher to the goal) would find another spot, and the assist would chase it. The
/// passer tries the shared spot first.
///
/// It runs beside the ticks: the spot search a few grid rows or checks a tick (`SlicedSpots`),
/// then its spots planned `PLANS_PER_TICK` a tick (planning all twelve took up to 0.3 ms in one
/// tick in a game, `dynpush bench`). It answers for the moment it began.
#[derive(Debug, Clone)]
pub struct SetPlaySearch {
    spots: SlicedSpots,
    /// The search's spots and the next one to plan, once it has them.
    found: Option<(Vec<Peak>, usize)>,
}

/// Spots planned a tick (each an aim at the open goal and a push plan, 10–30 µs).
const PLANS_PER_TICK: usize = 3;

impl SetPlaySearch {
    pub fn start(
        cfg: &BrainConfig,
        ball: &BallEstimate,
        anchor: Vec2,
        attacked: GoalSide,
        obstacles: &[Circle],
    ) -> Self {
        let q = set_play_query(cfg, ball, anchor, attacked, obstacles);
        let spots = if cfg.play.planner == Planner::Dynpush {
            SlicedSpots::start(&q, CANDIDATES, true)
        } else {
            SlicedSpots::start(&q, 5, false)
        };
        SetPlaySearch { spots, found: None }
    }

    /// One tick's share of the search (`rows` grid rows or `checks` candidate checks) or of
    /// the planning, for the assist at `pusher`; once done, `Some`: the set play, or `None`
    /// when no spot has one (exactly what `set_play` gives).
    pub fn step(
        &mut self,
        cfg: &BrainConfig,
        ball: &BallEstimate,
        pusher: Pose2,
        rows: usize,
        checks: usize,
    ) -> Option<Option<SetPlay>> {
        let (field, params) = (&cfg.field, &cfg.play.depth_pass);
        let Some((spots, next)) = &mut self.found else {
            self.found = self.spots.step(field, params, rows, checks).map(|f| (f, 0));
            return None;
        };
        let end = (*next + PLANS_PER_TICK).min(spots.len());
        let q = self.spots.query(field, params);
        let sp = set_play_of(cfg, ball, pusher, &q, &spots[*next..end]);
        *next = end;
        (sp.is_some() || end == spots.len()).then_some(sp)
    }
}

/// The assist's preparation of our restart: the last search's set play (when it was searched)
/// and the search under way.
#[derive(Debug, Clone, Default)]
pub struct SetPlayPrep {
    last: Option<(Micros, Option<SetPlay>)>,
    job: Option<SetPlaySearch>,
}

impl SetPlayPrep {
    /// One tick of the preparation: the pose to wait at, once a search found a set play. The
    /// search spans ticks; till it ends the assist keeps to the last one's pose. Not
    /// `prepare`d (no restart of ours to prepare, the push off): nothing, and nothing kept.
    pub fn tick(
        &mut self,
        c: &TeamPlayInput,
        anchor: Vec2,
        attacked: GoalSide,
        prepare: bool,
    ) -> Option<Pose2> {
        if !prepare {
            *self = SetPlayPrep::default();
            return None;
        }
        let b = c.ball.as_ref()?;
        if self.job.is_none()
            && self
                .last
                .is_none_or(|(t, _)| c.now >= t + SET_PLAY_PERIOD_US)
        {
            self.job = Some(SetPlaySearch::start(
                c.cfg,
                b,
                anchor,
                attacked,
                c.obstacles,
            ));
        }
        for _ in 0..SLICES_PER_DECISION {
            let Some(job) = &mut self.job else {
                break;
            };
            if let Some(sp) = job.step(c.cfg, b, c.pose, GAME_ROWS_PER_TICK, GAME_CHECKS_PER_TICK) {
                self.last = Some((c.now, sp));
                self.job = None;
            }
        }
        self.spot().map(|sp| sp.wait)
    }

    /// The set play found last (what the assist proposes in its share).
    pub fn spot(&self) -> Option<SetPlay> {
        self.last.and_then(|(_, sp)| sp)
    }
}

fn set_play_query<'a>(
    cfg: &'a BrainConfig,
    ball: &BallEstimate,
    anchor: Vec2,
    attacked: GoalSide,
    obstacles: &'a [Circle],
) -> SpotQuery<'a> {
    SpotQuery {
        field: &cfg.field,
        params: &cfg.play.depth_pass,
        ball: ball.pos,
        pusher: anchor,
        push_target: cfg.field.goal_centre(attacked),
        aim_open_goal: true,
        obstacles,
        ball_radius_m: cfg.ball_radius_m,
        race: Some(PassRace::of(cfg)),
    }
}

/// The first of the search's `spots` (for query `q`) with a plan whose waiting pose the
/// assist at `pusher` reaches within `REACH_M`.
fn set_play_of(
    cfg: &BrainConfig,
    ball: &BallEstimate,
    pusher: Pose2,
    q: &SpotQuery,
    spots: &[Peak],
) -> Option<SetPlay> {
    let geometry = PlanGeometry::of(cfg, ball.decel_mps2, true);
    let dynpush = cfg.play.planner == Planner::Dynpush;
    spots.iter().find_map(|s| {
        let aim = q.aim_from(s.pos)?;
        let plan = if dynpush {
            dynpush_plan(
                &geometry,
                q.ball,
                s.pos,
                cfg.play.dynpush_arrival_mps,
                aim,
                pusher.heading_rad,
                PASS_RUN_UP,
            )
        } else {
            report_plan(
                q.ball,
                s.pos,
                aim,
                q.pusher,
                cfg.play.report_standoff_m,
                pusher.heading_rad,
            )
        };
        plan.filter(|p| p.wait_pose.pos.distance(pusher.pos) <= REACH_M)
            .map(|p| SetPlay {
                spot: s.pos,
                wait: p.wait_pose,
            })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Field;
    use crate::params::WorldParams;
    use crate::play::{push_spots, report_spots, PlayParams, MIN_DEFLECTION_RAD};
    use crate::push::depth_pass::{deflection_rad, lane_clear};
    use dynpush_proto::Team;

    fn cfg() -> BrainConfig {
        BrainConfig::on_hardware(
            Team::A,
            5,
            Field::MSL2014,
            &WorldParams::default(),
            PlayParams::default(),
        )
    }

    fn ball(x: f64, y: f64) -> BallEstimate {
        BallEstimate {
            pos: Vec2::new(x, y),
            vel: Vec2::ZERO,
            decel_mps2: 0.6,
            pos_sigma_m: 0.02,
            vel_sigma_mps: 0.02,
            t_us: 0,
        }
    }

    fn robot(x: f64, y: f64) -> Circle {
        Circle {
            centre: Vec2::new(x, y),
            radius_m: 0.26,
        }
    }

    // A throw-in on the right touch line level with the penalty area's top, team A attacking
    // +y, the assist at its throw-in anchor (2 m in, 1.2 m up) and a keeper on the line.
    const BALL: (f64, f64) = (5.75, 3.0);
    const ANCHOR: Vec2 = Vec2::new(3.75, 4.2);

    fn at(p: Vec2) -> Pose2 {
        Pose2 {
            pos: p,
            heading_rad: std::f64::consts::FRAC_PI_2,
        }
    }

    /// The search in one go (what `SetPlaySearch` finds over its ticks).
    fn set_play(
        cfg: &BrainConfig,
        ball: &BallEstimate,
        anchor: Vec2,
        pusher: Pose2,
        attacked: GoalSide,
        obstacles: &[Circle],
    ) -> Option<SetPlay> {
        let q = set_play_query(cfg, ball, anchor, attacked, obstacles);
        let (spots, _) = if cfg.play.planner == Planner::Dynpush {
            push_spots(&q, CANDIDATES)
        } else {
            report_spots(&q, 5)
        };
        set_play_of(cfg, ball, pusher, &q, &spots)
    }

    /// `set_play`, after checking that the search spread over ticks finds the same.
    fn set_play_both_ways(
        cfg: &BrainConfig,
        b: &BallEstimate,
        pusher: Pose2,
        obstacles: &[Circle],
    ) -> Option<SetPlay> {
        let one_go = set_play(cfg, b, ANCHOR, pusher, GoalSide::PlusY, obstacles);
        let mut job = SetPlaySearch::start(cfg, b, ANCHOR, GoalSide::PlusY, obstacles);
        let mut ticks = 1;
        let stepped = loop {
            if let Some(sp) = job.step(cfg, b, pusher, 4, 12) {
                break sp;
            }
            ticks += 1;
        };
        assert_eq!(stepped, one_go);
        assert!(ticks > 10, "{ticks} ticks");
        one_go
    }

    #[test]
    fn a_throw_in_is_prepared_as_a_push_the_assist_can_reach() {
        let cfg = cfg();
        let b = ball(BALL.0, BALL.1);
        let keeper = [robot(0.0, 8.7)];
        let sp = set_play_both_ways(&cfg, &b, at(ANCHOR), &keeper)
            .expect("an open throw-in has a set play");
        assert!(sp.spot.y > 0.0, "the spot is in their half: {:?}", sp.spot);
        assert!(sp.wait.pos.distance(ANCHOR) <= REACH_M, "{:?}", sp.wait);
        let aim = crate::lanes::shot_aim_past_keeper(
            &cfg.field,
            GoalSide::PlusY,
            sp.spot,
            &keeper,
            cfg.ball_radius_m,
        )
        .expect("the goal is open from the spot")
        .aim;
        assert!(deflection_rad(b.pos, sp.spot, aim) >= MIN_DEFLECTION_RAD);
        assert!(lane_clear(b.pos, sp.spot, &keeper, cfg.ball_radius_m));
    }

    #[test]
    fn no_set_play_when_the_ball_is_walled_in_or_the_assist_is_far() {
        let cfg = cfg();
        let b = ball(BALL.0, BALL.1);
        // Opponents ringing the ball's field side 0.8 m off: no lane into the field.
        let mut wall: Vec<Circle> = (0..=4)
            .map(|k| {
                let a = std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::FRAC_PI_4;
                robot(BALL.0 + 0.8 * a.cos(), BALL.1 + 0.8 * a.sin())
            })
            .collect();
        wall.push(robot(0.0, 8.7));
        assert_eq!(set_play_both_ways(&cfg, &b, at(ANCHOR), &wall), None);
        // The assist still in our half: the spots from its anchor are out of its reach.
        let far = at(Vec2::new(-3.0, -5.0));
        assert_eq!(set_play_both_ways(&cfg, &b, far, &wall[5..]), None);
    }

    #[test]
    fn only_restarts_taken_in_the_field_are_set_plays() {
        assert!(is_set_play(SetPiece::ThrowIn));
        assert!(is_set_play(SetPiece::FreeKick));
        assert!(is_set_play(SetPiece::Corner));
        assert!(!is_set_play(SetPiece::Kickoff));
        assert!(!is_set_play(SetPiece::GoalKick));
        assert!(!is_set_play(SetPiece::Penalty));
        assert!(!is_set_play(SetPiece::DropBall));
    }
}
